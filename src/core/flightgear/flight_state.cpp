#include "active_yoke/core/flightgear/flight_state.h"

#include <algorithm>
#include <stdexcept>

namespace active_yoke {
namespace flightgear {

namespace {

int find(const GenericProtocol& p, const std::string& path, const char* what, bool required) {
  if (path.empty()) {
    if (required) throw std::runtime_error(std::string("FlightGear properties: ") + what + " must name a property");
    return -1;
  }
  const int i = p.indexOf(path);
  if (i < 0) {
    throw std::runtime_error(std::string("FlightGear properties: ") + what + " = '" + path + "' is not a <node> of " +
                             p.origin + " (add the chunk to the protocol file, or set the property to '' if the "
                             "aircraft has none)");
  }
  return i;
}

void requireBool(const GenericProtocol& p, int i, const char* what) {
  if (i >= 0 && p.chunks[static_cast<std::size_t>(i)].type != ChunkType::kBool) {
    throw std::runtime_error(std::string("FlightGear properties: ") + what + " ('" +
                             p.chunks[static_cast<std::size_t>(i)].node + "') must be a <type>bool</type> chunk in " +
                             p.origin);
  }
}

// Plausible ranges of what FlightGear sends. Outside them the datagram is refused, not clamped: a wrong factor
// or a property of another unit would otherwise look like flight data.
struct Range { double lo, hi; };
constexpr Range kAirspeedKt{-50.0, 1000.0};  // slightly negative at rest or sliding backwards
constexpr Range kQbarPsf{-50.0, 3000.0};
constexpr Range kUnit{0.0, 1.0};
constexpr Range kNorm{-1.001, 1.001};
constexpr Range kPitchDeg{-90.001, 90.001};
constexpr Range kRollDeg{-180.001, 180.001};
constexpr double kDegree = 3.14159265358979323846 / 180.0;

bool inRange(double v, Range r) { return v >= r.lo && v <= r.hi; }

}  // namespace

FlightStateDecoder::FlightStateDecoder(const GenericProtocol& output_protocol, const FlightProperties& props)
    : p_(output_protocol) {
  if (p_.direction != Direction::kOutput) {
    throw std::runtime_error("FlightGear protocol " + p_.origin + ": the flight state is read from an <output> block");
  }
  if (p_.chunks.size() > kMaxChunks) {
    throw std::runtime_error("FlightGear protocol " + p_.origin + ": " + std::to_string(p_.chunks.size()) +
                             " chunks, at most " + std::to_string(kMaxChunks));
  }
  airspeed_ = find(p_, props.airspeed_kt, "airspeed_kt", true);
  qbar_ = find(p_, props.qbar_psf, "qbar_psf", false);
  stall_ = find(p_, props.stall_warning, "stall_warning", false);
  ap_pitch_ = find(p_, props.ap_pitch_engaged, "ap_pitch_engaged", false);
  ap_roll_ = find(p_, props.ap_roll_engaged, "ap_roll_engaged", false);
  elevator_ = find(p_, props.elevator, "elevator", false);
  aileron_ = find(p_, props.aileron, "aileron", false);
  trim_ = find(p_, props.elevator_trim, "elevator_trim", false);
  ground_ = find(p_, props.on_ground, "on_ground", false);
  paused_ = find(p_, props.paused, "paused", false);
  pitch_ = find(p_, props.pitch_deg, "pitch_deg", false);
  roll_ = find(p_, props.roll_deg, "roll_deg", false);
  requireBool(p_, ap_pitch_, "ap_pitch_engaged");
  requireBool(p_, ap_roll_, "ap_roll_engaged");
  requireBool(p_, ground_, "on_ground");
  requireBool(p_, paused_, "paused");
}

DecodeResult FlightStateDecoder::decode(const char* data, std::size_t length, FlightState* out) {
  DecodeResult r;
  const ReadResult read = readDatagram(p_, data, length, values_, kMaxChunks);
  if (!read.ok()) {
    r.error = StateError::kMalformed;
    r.datagram = read.error;
    return r;
  }
  auto check = [&](int i, Range range, const char* name) {
    if (i < 0 || inRange(values_[i], range)) return true;
    r.error = StateError::kOutOfRange;
    r.field = name;
    r.value = values_[i];
    return false;
  };
  if (!check(airspeed_, kAirspeedKt, "airspeed_kt") || !check(qbar_, kQbarPsf, "qbar_psf") ||
      !check(stall_, kUnit, "stall_warning") || !check(elevator_, kNorm, "elevator") ||
      !check(aileron_, kNorm, "aileron") || !check(trim_, kNorm, "elevator_trim") ||
      !check(pitch_, kPitchDeg, "pitch_deg") || !check(roll_, kRollDeg, "roll_deg")) {
    return r;
  }
  FlightState s;
  s.airspeed = std::max(0.0, values_[airspeed_]) * kKnot;
  if (qbar_ >= 0) {
    s.q = std::max(0.0, values_[qbar_]) * kPoundPerSquareFoot;
    s.q_from_fdm = true;
  } else {
    s.q = 0.5 * kSeaLevelDensity * s.airspeed * s.airspeed;  // what an indicated airspeed means
  }
  if (stall_ >= 0) s.stall_warning = values_[stall_];
  if (ap_pitch_ >= 0) s.ap_pitch = values_[ap_pitch_] != 0.0;
  if (ap_roll_ >= 0) s.ap_roll = values_[ap_roll_] != 0.0;
  auto norm = [](double v) { return std::min(1.0, std::max(-1.0, v)); };
  if (elevator_ >= 0) { s.elevator = norm(values_[elevator_]); s.has_elevator = true; }
  if (aileron_ >= 0) { s.aileron = norm(values_[aileron_]); s.has_aileron = true; }
  if (trim_ >= 0) { s.elevator_trim = norm(values_[trim_]); s.has_trim = true; }
  if (ground_ >= 0) s.on_ground = values_[ground_] != 0.0;
  if (paused_ >= 0) s.paused = values_[paused_] != 0.0;
  if (pitch_ >= 0 && roll_ >= 0) {
    s.pitch = values_[pitch_] * kDegree;
    s.roll = values_[roll_] * kDegree;
    s.has_attitude = true;
  }
  *out = s;
  return r;
}

}  // namespace flightgear
}  // namespace active_yoke
