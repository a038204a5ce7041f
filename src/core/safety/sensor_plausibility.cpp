#include "active_yoke/core/safety/sensor_plausibility.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace {

void check(const char* field, double v, double lo, double hi, bool lo_open, const char* unit) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (ok) return;
  std::ostringstream os;
  os << "SensorPlausibilityConfig." << field << " = " << v << ": must be in " << (lo_open ? "(" : "[") << lo << ", "
     << hi << "] [" << unit << "]";
  throw std::invalid_argument(os.str());
}

}  // namespace

void validate(const SensorPlausibilityConfig& c) {
  check("stiffness", c.stiffness, 0.0, 1e7, true, "N.m/rad");
  check("sample_time", c.sample_time, 0.0, 1.0, true, "s");
  check("torque_tolerance", c.torque_tolerance, 0.0, 40.0, true, "N.m");
  check("relative_tolerance", c.relative_tolerance, 0.0, 1.0, false, "-");
  check("sample_skew", c.sample_skew, 0.0, 0.01, false, "s");
  check("time", c.time, 0.0, 1.0, true, "s");
  check("frozen_time", c.frozen_time, 0.0, 1.0, true, "s");
  check("frozen_travel", c.frozen_travel, 0.0, 1.0, true, "rad");
}

SensorPlausibility::SensorPlausibility(const SensorPlausibilityConfig& config) : config_(config) { validate(config_); }

SensorPlausibility::Verdict SensorPlausibility::update(double theta_y, double theta_m, double c_mes, double omega_y,
                                                       unsigned long periods) {
  if (!config_.enabled) return Verdict::kPlausible;
  if (!std::isfinite(theta_y) || !std::isfinite(theta_m) || !std::isfinite(c_mes) || !std::isfinite(omega_y)) {
    out_time_ = 0.0;
    has_last_ = false;
    frozen_time_ = 0.0;
    return Verdict::kPlausible;
  }
  const double dt = static_cast<double>(std::max<unsigned long>(periods, 1)) * config_.sample_time;
  const double k = config_.stiffness;
  const double r = c_mes - k * (theta_y - theta_m);
  if (!has_baseline_) {
    has_baseline_ = true;
    r0_ = r;
  }
  deviation_ = std::fabs(r - r0_);
  allowance_ = config_.torque_tolerance + config_.relative_tolerance * std::fabs(c_mes) +
               k * std::fabs(omega_y) * config_.sample_skew;
  out_time_ = deviation_ > allowance_ ? out_time_ + dt : 0.0;

  if (has_last_ && theta_y == last_theta_y_) {
    frozen_time_ += dt;
    theta_m_min_ = std::min(theta_m_min_, theta_m);
    theta_m_max_ = std::max(theta_m_max_, theta_m);
  } else {
    frozen_time_ = 0.0;
    theta_m_min_ = theta_m_max_ = theta_m;
  }
  has_last_ = true;
  last_theta_y_ = theta_y;

  // (1e-9 s: dt sums k T in floating point; "20 ms" must mean 20 cycles at 1 kHz.)
  if (out_time_ > config_.time - 1e-9) return Verdict::kInconsistent;
  if (frozen_time_ >= config_.frozen_time - 1e-9 && theta_m_max_ - theta_m_min_ > config_.frozen_travel)
    return Verdict::kFrozenThetaY;
  return Verdict::kPlausible;
}

}  // namespace active_yoke
