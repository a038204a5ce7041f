// The identification of one yoke from its two experiments (issue 19): free yoke and blocked yoke, each a set of
// multisine realizations; the blocked one also a slow torque ramp. Frequency responses (frf.h), the two-mass fit
// (two_mass_fit.h), the static terms (static_fit.h) and the validation on a held-out realization (validation.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "active_yoke/core/identify/frf.h"
#include "active_yoke/core/identify/static_fit.h"
#include "active_yoke/core/identify/two_mass_fit.h"

namespace active_yoke {

// One set-up's recording. Free: y = (theta_y, theta_m, C_mes); blocked: y = (theta_m, C_mes).
struct SetupRecording {
  IdentSetup setup = IdentSetup::kFree;
  std::vector<PeriodicRecord> realizations;  // each `periods` whole periods of samples_per_period
  std::vector<int> bins;                     // the excited lines (the same in every realization)
  int samples_per_period = 0;
  // The ramp (blocked only; empty otherwise): commanded torque, C_mes, theta_m, sample by sample.
  std::vector<double> ramp_u, ramp_c_mes, ramp_theta_m;
};

struct IdentificationOptions {
  double rate_hz = 1000.0;       // [Hz]
  int delay = 1;                 // command delay [samples]
  int skip_periods = 1;          // transient periods dropped per realization
  int validation_realizations = 1;  // the last ones of each set-up, kept out of the estimate
  double configured_motor_kt = 0.1;  // the kt the drive assumes [N.m/A], motor side
  double ramp_settle_time = 0.5;     // [s]
  int ramp_cycles = 3;               // cycles of the recorded ramp (its intervals come from their scatter) [-]
};

// A value with its 95 % interval.
struct Estimate {
  double value = 0.0;
  double low = 0.0, high = 0.0;
};

struct SetupResult {
  IdentSetup setup = IdentSetup::kFree;
  FrfEstimate frf;                               // over the estimation realizations
  std::vector<IdentOutput> outputs;              // channel c of frf is outputs[c]
  std::vector<double> fit_percent, vaf;          // per channel, on the held-out realization(s) [%]
  // The held-out period averages and the model's prediction, per channel (for the report).
  std::vector<std::vector<double>> validation_measured, validation_predicted;
  std::vector<double> validation_u;
};

struct IdentifiedPlant {
  Estimate k, f, Jm, Jy;       // [N.m/rad], [N.m.s/rad], [kg.m^2], [kg.m^2]
  Estimate coulomb_friction;   // [N.m]
  Estimate torque_offset;      // [N.m]
  Estimate motor_kt;           // [N.m/A], motor side
  TwoMassFit dynamic;          // the full fit (gain, nuisance dampings, chi2)
  StaticFit statics;           // the ramp regression
  std::vector<SetupResult> setups;
};

// Needs at least one set-up; k, Jm, gain from either, f and Jy need the free yoke, the static terms the blocked
// yoke's ramp (without it they are reported as 0 with an empty interval and motor_kt from the dynamic gain).
// `initial` starts the fit (the configured plant). Throws std::invalid_argument on inconsistent recordings.
IdentifiedPlant identifyPlant(const std::vector<SetupRecording>& recordings, const TwoMassParams& initial,
                              const IdentificationOptions& options);

}  // namespace active_yoke
