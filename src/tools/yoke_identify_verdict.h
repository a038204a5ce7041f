// yoke_identify: the robustness re-checks on an identified plant and its uncertainty box, and the verdict text.
#pragma once

#include <string>
#include <vector>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/identify/identification.h"

namespace active_yoke {

struct ControllerVerdict {
  std::string controller;       // its name
  std::string file;             // the YAML it was loaded from
  double safe_Ja_configured = 0;  // margin_factor * Ja_min on the CONFIGURED plant (what the live check uses) [kg.m^2]
  double safe_Ja_nominal = 0;   // margin_factor * Ja_min on the identified plant at the start-up Da, Ka [kg.m^2]
  double safe_Ja_worst = 0;     // the largest over the corners of the 95 % box of (k, f, Jm, Jy) [kg.m^2]
  bool start_up_safe = false;   // the configured start-up Ja is at or above safe_Ja_worst
  // The check's refusals still protect this yoke: safe_Ja_worst <= safe_Ja_configured (2 % allowed: the search's
  // own tolerance is 1 %).
  bool limit_holds = false;
  // The robust stability margin (mu, (dJp, dJa) box, margin.h's continuousMargin) at the start-up impedance, on the
  // configured and on the identified plant [-] (inf: no destabilizing box; 0: nominally unstable).
  double mu_margin_configured = 0, mu_margin_identified = 0;
  // The clench modes on the identified plant (instability_modes.h, the detector-band set of test_detector_band)
  // against the monitor's band: the lowest and highest unstable frequencies [Hz], 0 when none.
  double clench_low_hz = 0, clench_high_hz = 0;
  bool band_covers = true;
};

struct RobustnessVerdict {
  std::vector<ControllerVerdict> controllers;
  double felt_inertia_error_low = 0, felt_inertia_error_high = 0;  // Jy_true - Jy_configured over the interval [kg.m^2]
  std::vector<std::string> lines;  // the verdict, one finding per line; the first says whether all holds
  bool all_hold = true;
};

// `configured` is the yoke config the suite runs (its compensation uses the configured Jy and f/k); the loop is
// analysed with the identified plant (and each corner of its box) in place of the configured one.
RobustnessVerdict checkIdentifiedPlant(const YokeConfig& configured, const IdentifiedPlant& identified,
                                       const std::vector<std::pair<std::string, ControllerConfig>>& controllers);

}  // namespace active_yoke
