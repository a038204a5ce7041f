#include "active_yoke/core/feel/autopilot_backdrive.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace active_yoke {

std::optional<std::string> checkAutopilot(const AutopilotConfig& c) {
  const struct { const char* key; double v; const char* unit; bool strict; } items[] = {
      {"max_rate", c.max_rate, "rad/s", true},          {"smoothing_time", c.smoothing_time, "s", true},
      {"engage_time", c.engage_time, "s", true},        {"override_force", c.override_force, "N.m", true},
      {"override_time", c.override_time, "s", true},    {"force_filter_time", c.force_filter_time, "s", true},
      {"servo_stiffness", c.servo_stiffness, "N.m/rad", false}, {"servo_damping", c.servo_damping, "N.m.s/rad", false}};
  for (const auto& i : items) {
    if (std::isfinite(i.v) && (i.strict ? i.v > 0.0 : i.v >= 0.0)) continue;
    std::ostringstream os;
    os << "autopilot." << i.key << " = " << i.v << ": must be a finite number " << (i.strict ? "> 0" : ">= 0")
       << " [" << i.unit << "]";
    return os.str();
  }
  return std::nullopt;
}

const char* autopilotStateText(AutopilotState s) {
  switch (s) {
    case AutopilotState::kOff: return "off";
    case AutopilotState::kEngaged: return "engaged";
    case AutopilotState::kOverridden: return "overridden";
  }
  return "?";
}

void AutopilotBackdrive::reset() {
  state_ = AutopilotState::kOff;
  weight_ = 0.0;
  force_ = 0.0;
  over_for_ = 0.0;
}

void AutopilotBackdrive::update(double dt, bool engaged, double command, double pilot_force, double theta) {
  const double f = std::isfinite(pilot_force) ? pilot_force : 0.0;
  force_ += (1.0 - std::exp(-dt / c_.force_filter_time)) * (f - force_);
  if (!engaged) {
    state_ = AutopilotState::kOff;  // the engage input dropped: the next engagement is a new one
    over_for_ = 0.0;
  } else if (state_ == AutopilotState::kOff) {
    state_ = AutopilotState::kEngaged;
    if (weight_ == 0.0 && std::isfinite(theta)) limited_ = position_ = theta;  // follow from where the yoke is
    over_for_ = 0.0;
  }
  if (state_ == AutopilotState::kEngaged) {
    over_for_ = std::abs(force_) > c_.override_force ? over_for_ + dt : 0.0;
    if (over_for_ >= c_.override_time) state_ = AutopilotState::kOverridden;  // latched until re-engaged
  }
  const bool following = state_ == AutopilotState::kEngaged;
  if (following && std::isfinite(command)) {
    const double step = c_.max_rate * dt;
    limited_ += std::max(-step, std::min(step, command - limited_));
  }
  position_ += (1.0 - std::exp(-dt / c_.smoothing_time)) * (limited_ - position_);
  const double dw = dt / c_.engage_time;
  weight_ = following ? std::min(1.0, weight_ + dw) : std::max(0.0, weight_ - dw);
}

}  // namespace active_yoke
