// The flight state the bench needs, decoded from FlightGear's output datagram into SI units and range-checked.
// Which property carries what depends on the aircraft (the autopilot's lock properties differ), so the mapping is
// configuration (config/flightgear/<aircraft>.yaml); the decoder finds each property's chunk in the protocol file
// once, at construction, and decodes each datagram without allocating.
#pragma once

#include <cstddef>
#include <string>

#include "active_yoke/core/flightgear/generic_codec.h"
#include "active_yoke/core/flightgear/generic_protocol.h"

namespace active_yoke {
namespace flightgear {

constexpr double kKnot = 1852.0 / 3600.0;        // [m/s]
constexpr double kPoundPerSquareFoot = 47.88025898;  // [Pa]
constexpr double kSeaLevelDensity = 1.225;       // [kg/m^3] ISA

// Property paths; an empty path means "not used". Only the airspeed is required.
struct FlightProperties {
  std::string airspeed_kt = "/velocities/airspeed-kt";
  std::string qbar_psf = "/fdm/jsbsim/aero/qbar-psf";  // JSBSim only; without it q = 1/2 rho0 V_ias^2
  std::string stall_warning = "/sim/alarms/stall-warning";
  std::string ap_pitch_engaged = "/autopilot/KAP140/locks/pitch-axis";
  std::string ap_roll_engaged = "/autopilot/KAP140/locks/roll-axis";
  std::string elevator = "/controls/flight/elevator";  // the autopilot's command while it owns the pitch axis
  std::string aileron = "/controls/flight/aileron";
  std::string elevator_trim = "/controls/flight/elevator-trim";
  std::string on_ground = "/gear/gear[0]/wow";
  std::string paused = "/sim/freeze/master";
  std::string pitch_deg = "/orientation/pitch-deg";  // attitude, for the record (the feel does not use it)
  std::string roll_deg = "/orientation/roll-deg";
};

struct FlightState {
  double airspeed = 0.0;       // indicated [m/s], >= 0
  double q = 0.0;              // dynamic pressure [Pa], >= 0
  bool q_from_fdm = false;     // false: 1/2 rho0 V_ias^2
  double stall_warning = 0.0;  // [0, 1]
  bool ap_pitch = false;
  bool ap_roll = false;
  double elevator = 0.0;       // [-1, 1], negative = nose up (FlightGear's sign)
  double aileron = 0.0;        // [-1, 1]
  double elevator_trim = 0.0;  // [-1, 1]
  bool on_ground = false;
  bool paused = false;
  double pitch = 0.0;          // [rad], nose up > 0
  double roll = 0.0;           // [rad], right wing down > 0
  bool has_elevator = false, has_aileron = false, has_trim = false, has_attitude = false;
};

enum class StateError { kNone, kMalformed, kOutOfRange };

struct DecodeResult {
  StateError error = StateError::kNone;
  DatagramError datagram = DatagramError::kNone;  // with kMalformed
  const char* field = "";                         // with kOutOfRange: which quantity
  double value = 0.0;                             // with kOutOfRange: the value as sent
  bool ok() const { return error == StateError::kNone; }
};

class FlightStateDecoder {
 public:
  static constexpr std::size_t kMaxChunks = 64;

  // Throws std::runtime_error naming the property when a used one is not in the protocol, the required airspeed
  // is missing, a boolean quantity is not a bool chunk, or the protocol has more than kMaxChunks chunks.
  FlightStateDecoder(const GenericProtocol& output_protocol, const FlightProperties& properties);

  // The state of one datagram; *out is written only when ok().
  DecodeResult decode(const char* data, std::size_t length, FlightState* out);

  const GenericProtocol& protocol() const { return p_; }

 private:
  GenericProtocol p_;
  int airspeed_ = -1, qbar_ = -1, stall_ = -1, ap_pitch_ = -1, ap_roll_ = -1, elevator_ = -1, aileron_ = -1,
      trim_ = -1, ground_ = -1, paused_ = -1, pitch_ = -1, roll_ = -1;
  double values_[kMaxChunks] = {};
};

}  // namespace flightgear
}  // namespace active_yoke
