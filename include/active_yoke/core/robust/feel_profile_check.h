// The safety of a nonlinear feel (issue 20): a profile is accepted only if the linear analysis of the loop
// (SafeImpedanceCheck: Ja >= margin_factor * Ja_min(Da, Ka) for every pilot of the envelope) holds at every
// local stiffness and damping its force law can present (forceLawRange(): gradient segments x schedule
// extremes, the breakout's centre, engaged soft stops, detents, regularized friction at rest, the autopilot's
// servo spring), and if no cue can be mistaken for an instability by the oscillation detector (or mask one):
// the yoke-rate RMS a cue produces through the admittance must stay below cue_fraction of the detector's
// threshold. A refusal names the reason and the nearest safe value (the smallest safe inertia, the largest
// safe cue amplitude, the largest detent force the gradient can hold).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "active_yoke/core/control/admittance_limits.h"
#include "active_yoke/core/feel/feel_profile.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/config/yoke_config.h"  // OscillationDetectorConfig (safety.oscillation)

namespace active_yoke {

struct FeelSafetyOptions {
  double cue_fraction = 0.25;  // a cue's yoke-rate RMS at most this share of the detector's threshold [-]
  int grid = 3;                // (damping, stiffness) points per axis of the range, corners included [-], >= 2
};

struct FeelSafetyReport {
  bool safe = false;
  std::vector<std::string> reasons;   // why not (empty when safe)
  ForceLawRange range;                // what was analysed
  double smallest_safe_inertia = 0.0; // max over the range of margin_factor * Ja_min [kg.m^2]
  double shaker_rate_rms = 0.0;       // [rad/s]
  double buffet_rate_rms = 0.0;       // [rad/s]
  double ground_roll_rate_rms = 0.0;  // [rad/s]
  double cue_rate_limit = 0.0;        // cue_fraction x the detector's threshold [rad/s]
  std::string summary() const;        // "safe" or the reasons joined by "; "
};

// The yoke-rate amplitude per N.m of cue torque at f_hz through the admittance Ja s^2 + D s + K, the largest
// over the corners of the range [rad/s per N.m].
double cueRateGain(double Ja, const ForceLawRange& r, double f_hz);

FeelSafetyReport checkFeelProfileSafety(const FeelProfile& profile, const SafeImpedanceCheck& impedance,
                                        const AdmittanceLimits& limits, const OscillationDetectorConfig& detector,
                                        const FeelSafetyOptions& options = {});

}  // namespace active_yoke
