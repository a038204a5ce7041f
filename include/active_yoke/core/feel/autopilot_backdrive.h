// Autopilot back-drive: while the autopilot is engaged the neutral is its position command, followed smoothly
// (rate-limited, then first-order) and blended in from the trim over engage_time, so the yoke moves by itself
// through the same admittance, never by a step. A pilot force above override_force held for override_time
// disengages it: the disengagement is reported and latched until the autopilot's engage input drops and comes
// back (a re-engagement). Allocation-free.
#pragma once

#include <optional>
#include <string>

namespace active_yoke {

struct AutopilotConfig {
  double max_rate = 0.3;          // fastest the followed command moves [rad/s], > 0
  double smoothing_time = 0.1;    // first-order time constant after the rate limit [s], > 0
  double engage_time = 0.5;       // blend trim -> autopilot position on engagement and back on release [s], > 0
  double override_force = 3.0;    // pilot force that overrides [N.m], > 0
  double override_time = 0.3;     // for this long [s], > 0
  double force_filter_time = 0.05;  // low-pass of the pilot force before the threshold (rejects cues) [s], > 0
  double servo_stiffness = 0.0;   // extra spring toward the autopilot position while engaged [N.m/rad], >= 0
  double servo_damping = 0.0;     // extra damping while engaged [N.m.s/rad], >= 0
};
std::optional<std::string> checkAutopilot(const AutopilotConfig& c);

enum class AutopilotState { kOff, kEngaged, kOverridden };
const char* autopilotStateText(AutopilotState s);

class AutopilotBackdrive {
 public:
  explicit AutopilotBackdrive(const AutopilotConfig& c = {}) : c_(c) {}
  void configure(const AutopilotConfig& c) { c_ = c; }
  // One period dt [s]: engage input, position command [rad], the pilot's force [N.m], the yoke at theta [rad]
  // (the followed command starts there on engagement).
  void update(double dt, bool engaged, double command, double pilot_force, double theta);
  // Neutral blended between the trim's and the followed command [rad].
  double neutral(double trim_neutral) const { return trim_neutral + weight_ * (position_ - trim_neutral); }
  double weight() const { return weight_; }          // 0 (trim) .. 1 (autopilot) [-]
  double position() const { return position_; }      // followed command [rad]
  AutopilotState state() const { return state_; }
  bool overridden() const { return state_ == AutopilotState::kOverridden; }
  double filteredForce() const { return force_; }    // [N.m]
  const AutopilotConfig& config() const { return c_; }
  void reset();

 private:
  AutopilotConfig c_;
  AutopilotState state_ = AutopilotState::kOff;
  double weight_ = 0.0;
  double limited_ = 0.0;   // rate-limited command [rad]
  double position_ = 0.0;  // after the first-order smoothing [rad]
  double force_ = 0.0;
  double over_for_ = 0.0;  // time the force has been above the threshold [s]
};

}  // namespace active_yoke
