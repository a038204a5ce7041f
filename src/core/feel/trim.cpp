#include "active_yoke/core/feel/trim.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace active_yoke {

std::optional<std::string> checkTrim(const TrimConfig& c) {
  std::ostringstream os;
  auto positive = [&](const char* k, double v, const char* unit) {
    if (std::isfinite(v) && v > 0.0) return false;
    os << "trim." << k << " = " << v << ": must be a finite number > 0 [" << unit << "]";
    return true;
  };
  if (positive("rate", c.rate, "rad/s") || positive("jump_rate", c.jump_rate, "rad/s") ||
      positive("release_time", c.release_time, "s"))
    return os.str();
  if (!std::isfinite(c.neutral_min)) {
    os << "trim.neutral_min = " << c.neutral_min << ": must be a finite number [rad]";
    return os.str();
  }
  if (!(std::isfinite(c.neutral_max) && c.neutral_max > c.neutral_min)) {
    os << "trim.neutral_max = " << c.neutral_max << ": must be a finite number > trim.neutral_min = "
       << c.neutral_min << " [rad]";
    return os.str();
  }
  return std::nullopt;
}

void Trim::update(double dt, const TrimInput& in, double theta) {
  if (neutral_ != clamp(neutral_)) {  // after a new range: back into it at jump_rate, nothing else meanwhile
    const double goal = clamp(neutral_), step = c_.jump_rate * dt;
    neutral_ = std::abs(goal - neutral_) <= step ? goal : neutral_ + (goal > neutral_ ? step : -step);
    return;
  }
  if (in.release) {
    target_active_ = false;
    const double a = 1.0 - std::exp(-dt / c_.release_time);
    if (std::isfinite(theta)) neutral_ = clamp(neutral_ + a * (theta - neutral_));
    return;
  }
  if (in.command != TrimCommand::kNone) {  // a trim switch overrides a pending position command
    target_active_ = false;
    neutral_ = clamp(neutral_ + static_cast<double>(static_cast<int>(in.command)) * c_.rate * dt);
    return;
  }
  if (in.has_target && std::isfinite(in.target)) {
    target_active_ = true;
    target_ = clamp(in.target);
  }
  if (target_active_) {
    const double step = c_.jump_rate * dt;
    const double e = target_ - neutral_;
    neutral_ = std::abs(e) <= step ? target_ : neutral_ + (e > 0.0 ? step : -step);
    if (neutral_ == target_) target_active_ = false;
  }
}

}  // namespace active_yoke
