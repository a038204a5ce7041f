// The bridge's view of its FlightGear peer: a slow, jittery sender (8-20 Hz, gaps of seconds measured on these
// machines) feeding a 1 kHz force feel. It
//   - filters what the feel schedules on (q, airspeed, the autopilot's target, the trim neutral) with a first-order
//     lag, so that a datagram at 8 Hz never steps the feel;
//   - says when the link is not live (never seen, FlightGear paused, or no valid datagram for stale_time): the
//     bridge then publishes no flight inputs, so that the feel's own staleness check fades it to its safe profile
//     and no cue stays on after a crash or a quit;
//   - decides whether the yoke's elevator is sent: not while the autopilot owns the pitch axis (a generic input
//     writes its property on every datagram and would fight the autopilot), except after a pilot override, when
//     the autopilot's pitch lock is sent off and the pilot's elevator goes out again: for override_release_time at
//     least, and then until FlightGear has reported the lock off for override_hold_time without a break. The KAP140
//     re-asserts its own lock by its Nasal logic once nobody writes it (seen in the flight of docs/flightgear.md:
//     0.5 s after a 0.5 s release, for 0.3 s); a lock reported again within the hold is released again and never
//     offered to the feel as an engagement, so the feel does not back-drive the yoke the pilot has just taken.
// Time is the caller's [s] (monotonic or sim time); no allocation, no clock of its own.
#pragma once

#include <cstdint>
#include <string>

#include "active_yoke/core/flightgear/flight_state.h"
#include "active_yoke/core/flightgear/yoke_axis.h"

namespace active_yoke {
namespace flightgear {

struct FlightLinkConfig {
  double stale_time = 1.0;             // [s] no valid datagram for this long: the link is stale
  double smoothing_time = 0.3;         // [s] time constant of the filters on q, airspeed, targets (0 = none)
  double override_release_time = 0.5;  // [s] how long the autopilot's pitch lock is sent off after an override
  double override_hold_time = 2.0;     // [s] after that, how long FlightGear must report it off before it may engage
  YokeAxis axis;
};

// "" when valid, else the message naming the key, the value and the allowed range.
std::string validateFlightLinkConfig(const FlightLinkConfig& c);

enum class LinkStatus { kNeverSeen, kLive, kPaused, kStale };
const char* linkStatusName(LinkStatus s);

// What the bridge publishes on the force-feel inputs while the link is live.
struct FeelInputs {
  LinkStatus status = LinkStatus::kNeverSeen;
  double airspeed = 0.0;       // indicated, filtered [m/s]
  double q = 0.0;              // dynamic pressure, filtered [Pa]
  double stall_warning = 0.0;  // [0, 1], not filtered (a cue's gate)
  bool on_ground = false;
  bool ap_pitch = false;       // the autopilot owns the pitch axis
  double ap_theta = 0.0;       // [rad] the yoke angle the autopilot asks, filtered (meaningful with ap_pitch)
  double trim_theta = 0.0;     // [rad] the neutral FlightGear's elevator trim asks, filtered
};

struct LinkCounters {
  std::uint64_t states = 0;     // valid datagrams taken
  std::uint64_t stale_events = 0;
  std::uint64_t overrides = 0;
  std::uint64_t reassertions = 0;  // the lock reported engaged again while an override held it off
};

class FlightLink {
 public:
  explicit FlightLink(const FlightLinkConfig& config);  // throws std::invalid_argument when invalid

  // A decoded, valid datagram received at t.
  void onState(double t, const FlightState& s);

  // Advances the filters to t and says what to publish.
  FeelInputs update(double t);

  // The elevator to send for the yoke at theta; false = send none now.
  bool elevatorToSend(double t, double theta, double* elevator) const;

  // The feel disengaged the autopilot on the pilot's force at t.
  void onPilotOverride(double t);
  // Whether the autopilot's pitch lock is to be sent off at t (an override is holding the axis for the pilot).
  bool sendAutopilotRelease(double t) const;

  LinkStatus status(double t) const;
  const LinkCounters& counters() const { return counters_; }
  const FlightState& last() const { return last_; }

 private:
  FlightLinkConfig c_;
  FlightState last_;
  bool seen_ = false;
  double last_rx_ = 0.0;
  bool was_live_ = false;
  // Filters.
  bool filters_started_ = false;
  bool ap_filter_started_ = false;
  double t_filter_ = 0.0;
  double airspeed_f_ = 0.0, q_f_ = 0.0, ap_theta_f_ = 0.0, trim_theta_f_ = 0.0;
  // The pilot's override: active from onPilotOverride until the release time has passed and FlightGear has then
  // reported the lock off for override_hold_time.
  bool overriding_ = false;
  double override_until_ = -1.0;
  double ap_off_since_ = -1.0;  // [s] first datagram of the current unbroken run with the lock off; < 0: none
  bool overrideOver(double t) const;
  LinkCounters counters_;
};

}  // namespace flightgear
}  // namespace active_yoke
