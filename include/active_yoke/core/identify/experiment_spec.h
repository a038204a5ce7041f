// What an identification experiment runs (issue 19): the multisine, how many realizations and periods per
// set-up, the free yoke's position hold, the blocked yoke's ramp and the limits that stop it. Shared by the
// experiment on the core simulator (sim_experiment.h) and the one the identify node runs through the suite
// (experiment.h).
#pragma once

#include "active_yoke/core/identify/excitation.h"

namespace active_yoke {

struct IdentExperimentSpec {
  MultisineSpec multisine;        // its seed is the first realization's; realization i uses seed + i
  // 10 x 3 periods of 1 s = 30 s per set-up: nine realizations give each line's variance 16 degrees of freedom
  // (so the fit's weights are not noisy), the tenth is the validation data.
  int realizations = 10;          // per set-up, the last one held out for validation [-]
  int periods = 3;                // per realization, the first one a transient [-]
  // The hold: with the free yoke's Jm + Jy ~ 0.2 kg.m^2 a mode at ~10 rad/s, damping ratio ~0.7, so its
  // transient has decayed (e^-6) within the first period of a realization.
  double hold_kp = 20.0;          // free yoke: position hold on theta_y [N.m/rad]
  double hold_kv = 3.0;           // free yoke: damping on the motor rate [N.m.s/rad]
  double ramp_amplitude = 8.0;    // blocked: the ramp's peak commanded torque [N.m]
  // blocked: 0 to the peak in this time [s]. 8 N.m/s moves the motor at ~0.013 rad/s on the sensor's spring:
  // slow next to the motor mode sqrt(k / Jm) ~ 60 rad/s, so a reversal rings little and briefly; 3 cycles give
  // the intervals 2 degrees of freedom of scatter plus Student's t.
  double ramp_time = 1.0;
  int ramp_cycles = 3;            // [-]
  double torque_limit = 20.0;     // clamp on every command [N.m]
  double theta_max = 1.6;         // stop when |theta_y| exceeds it (the monitor's travel limit) [rad]
  double omega_max = 10.0;        // stop when |w_y| or |w_m| exceed it (the monitor's speed limit) [rad/s]
};

}  // namespace active_yoke
