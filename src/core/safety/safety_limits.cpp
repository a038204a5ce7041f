#include "active_yoke/core/safety/safety_limits.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/safety/safety_monitor.h"

namespace active_yoke {

SafetyMonitorConfig makeSafetyMonitorConfig(const SafetyLimits& limits, double sample_time) {
  if (!std::isfinite(sample_time) || sample_time <= 0.0) {
    std::ostringstream os;
    os << "makeSafetyMonitorConfig: sample_time = " << sample_time << ": must be finite and > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  SafetyMonitorConfig c;
  c.sample_time = sample_time;
  c.current.sample_time = sample_time;
  c.current.peak_current = limits.peak_current;
  c.current.peak_tolerance_time = limits.peak_tolerance_time;
  c.current.continuous_current = limits.continuous_current;
  c.current.i2t_time_constant = limits.i2t_time_constant;
  c.oscillation = limits.oscillation;
  c.oscillation.sample_time = sample_time;
  c.plausibility = limits.plausibility;
  c.plausibility.sample_time = sample_time;
  c.torque_sensor_max = limits.torque_sensor_max;
  c.theta_max = limits.theta_max;
  c.omega_max = limits.omega_max;
  c.state_timeout = limits.state_timeout;
  c.deadline_miss_cycles = limits.deadline_miss_cycles;
  c.sensor_fault_time = limits.sensor_fault_time;
  return c;
}

}  // namespace active_yoke
