// yoke_identify: the robustness re-checks on an identified plant and its uncertainty box, and the verdict text.
//
// The box is the 95 % box of (k, f, Jm, Jy) of the identification; every check is evaluated on the identified
// (nominal) plant and on the 16 corners of the box, the worst taken (identifiedBoxPlants). Why the corners: each
// check's answer moves monotonically with each parameter over intervals this narrow (a few % wide: the loop's
// poles move smoothly and no check's limit has an interior extremum at this scale); test_identify_verdict checks
// it against a brute-force 3^4 grid of the box (corners, edge midpoints, faces, centre) on the shipped controllers.
#pragma once

#include <string>
#include <vector>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/coupling/coupling_law.h"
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
  // configured and on the identified plant, and the smallest over the box's corners [-] (inf: no destabilizing
  // box; 0: nominally unstable).
  double mu_margin_configured = 0, mu_margin_identified = 0, mu_margin_worst = 0;
  // The clench modes (instability_modes.h, the detector-band set of test_detector_band) against the monitor's band:
  // the lowest and highest unstable frequencies over the identified plant and the box's corners [Hz], 0 when none.
  double clench_low_hz = 0, clench_high_hz = 0;
  bool band_covers = true;
};

// The coupled pilot/copilot pair (coupled_pair_stability.h) with the identified yoke on one side (the pilot's; the
// pair is symmetric in the check: priority mode is checked in both directions) and the configured plant on the
// other, both running VerdictOptions::pair_controller at the yoke config's start-up impedance.
struct CouplingVerdict {
  std::string mode;  // rigid | spring | priority
  std::string gain;  // the gain the guard bounds: sync_stiffness | Kc | follow_stiffness
  double value = 0;  // the gain the coupling node starts with (VerdictOptions::coupling_gains) [N.m/rad]
  // The largest safe gain the coupling guard computes on the configured plant (what it lets through), and the
  // smallest of the largest safe gains over the identified plant and the box's corners [N.m/rad]; -1 when even 0
  // is unsafe.
  double largest_configured = 0, largest_worst = 0;
  bool value_safe = true;   // `value` is safe on the whole box
  bool limit_holds = true;  // largest_worst >= largest_configured / 1.02: what the guard accepts is safe here
};

struct RobustnessVerdict {
  std::vector<ControllerVerdict> controllers;
  std::vector<CouplingVerdict> couplings;
  double felt_inertia_error_low = 0, felt_inertia_error_high = 0;  // Jy_true - Jy_configured over the interval [kg.m^2]
  std::vector<std::string> lines;  // the verdict, one finding per line; the first says whether all holds
  bool all_hold = true;
  double seconds = 0;      // wall time of checkIdentifiedPlant [s]
  double cpu_seconds = 0;  // its CPU time (the process's) [s]; of it, the per-controller checks (safe Ja, mu, clench):
  double cpu_seconds_controllers = 0;
};

struct VerdictOptions {
  // The identification's plant.yaml, as the re-synthesis command names it.
  std::string plant_file = "plant.yaml";
  // The coupled pair: the gains the coupling node starts with (cfg/Coupling.cfg's defaults) and the controller
  // both yokes run (empty: the one named "pd" among the controllers checked, else the pair is not checked).
  bool check_pair = true;
  CouplingGains coupling_gains;
  std::string pair_controller_file;
  // The coupling delays accepted (CoupledPairSpec::max_coupling_delay): 3 = real time (a bench), 1 = lockstep.
  int max_coupling_delay = 3;
  double pair_rate_filter_hz = 100.0;  // the hardware's ~rate_filter_hz [Hz]
  // The coupled pair's checks on a second thread while the per-controller checks run (the same results; the wall
  // time about the larger of the two instead of their sum on two free cores).
  bool parallel = true;
};

// The identified plant and the 16 corners of its 95 % box of (k, f, Jm, Jy) (clipped to physical values), or with
// `levels` > 2 the full levels^4 grid of the box (the brute-force reference of the tests); the other plant fields
// are `base`'s.
std::vector<YokePlantParams> identifiedBoxPlants(const YokePlantParams& base, const IdentifiedPlant& identified,
                                                 int levels = 2);

// The command that re-synthesizes a controller on the identified plant (yoke_analysis synth, felt objective, with
// the identification loaded as the plant overlay, hinf.yaml's margin target and the given Ja-limit target
// [kg.m^2]), writing `out`.
std::string resynthesisCommand(const std::string& plant_file, const std::string& out, double ja_limit_target);

// `configured` is the yoke config the suite runs (its compensation uses the configured Jy and f/k); the loop is
// analysed with the identified plant (and each corner of its box) in place of the configured one.
RobustnessVerdict checkIdentifiedPlant(const YokeConfig& configured, const IdentifiedPlant& identified,
                                       const std::vector<std::pair<std::string, ControllerConfig>>& controllers,
                                       const VerdictOptions& options = {});

}  // namespace active_yoke
