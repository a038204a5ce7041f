// The limits of config/yoke.yaml `safety`, as the monitor and the hardware side enforce them.
#pragma once

#include "active_yoke/core/safety/oscillation_detector.h"
#include "active_yoke/core/safety/sensor_plausibility.h"

namespace active_yoke {

struct SafetyMonitorConfig;

// Limits enforced by the monitor and the hardware side.
struct SafetyLimits {
  double peak_current = 12.0;          // [A]
  double peak_tolerance_time = 0.02;   // time |i| may stay above peak_current [s]
  double continuous_current = 5.0;     // I2t model threshold [A]
  double i2t_time_constant = 2.0;      // [s]: (i^2 - Ic^2) integrated, trips at (Ipeak^2 - Ic^2) * this
  double torque_sensor_max = 40.0;     // torque-sensor overload [N.m]
  double theta_max = 1.0;              // |theta_y| limit [rad]
  double omega_max = 10.0;             // |omega_y| limit [rad/s]
  double state_timeout = 0.02;         // hardware state older than this is stale [s]
  int deadline_miss_cycles = 10;       // consecutive cycles without a command before a trip [-]
  int watchdog_cycles = 5;             // hardware side: cycles without a fresh command -> zero torque [-]
  double hard_torque_clamp = 25.0;     // hardware-side clamp on any command [N.m]
  double sensor_fault_time = 0.01;     // a flagged sensor fault (FAULT_SENSOR) lasting longer trips [s]
  double verdict_timeout = 0.02;       // hardware/controller: a monitor verdict older than this disables the drive [s]
  // The instability detector (safety.oscillation): band, window, threshold and growth criterion; its
  // sample_time is the loop period (set by makeSafetyMonitorConfig). The band must cover the modes the
  // analysis finds unstable (yoke_analysis modes, test_detector_band).
  OscillationDetectorConfig oscillation;
  // safety.plausibility: theta_y, theta_m, C_mes against each other; its stiffness is plant.k (set by the
  // config reader), its sample_time the loop period.
  SensorPlausibilityConfig plausibility;
};

// SafetyLimits -> the monitor's config at `sample_time` [s] (throws std::invalid_argument on a bad period).
SafetyMonitorConfig makeSafetyMonitorConfig(const SafetyLimits& limits, double sample_time);

}  // namespace active_yoke
