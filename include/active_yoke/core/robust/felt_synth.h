// Synthesis on the paper's trade-off itself (issue 12): a structured 2nd-order inner controller (inputs
// theta_ref - theta_y, theta_m, C_mes; output C_m) tuned against the SAMPLED loop as the nodes run it (plant ZOH,
// controller Tustin, command delay, Yref and the yoke compensation of the spec), minimizing the worst felt-
// admittance error max_k |felt/ref - 1| over a band, subject to
//   - robust stability on the (dJp, dJa) box of radius margin_target at each Ja0 of margin_Ja0 (box boundary
//     sampled: vertices and edge points),
//   - stability at Ja = ja_limit_target for every pilot of a grid over the envelope (the Ja limit),
//   - controller poles stable and below pole_fraction * pi / T (well inside Nyquist, where Tustin is faithful),
//   - high-frequency roll-off: |K_i(jw -> inf)| = |D_i| (Tustin: the gain at Nyquist) bounded per input.
// Solved by NLopt LN_SBPLX (Subplex, derivative-free) on error + penalty * max(0, violation) from the start
// controller and seeded random perturbations of it, the best feasible point ever evaluated kept (so the answer
// meets the sampled constraints whenever any evaluated point did). Stability constraints are decay rates
// (ln|lambda| / T), so the slow Yref and pilot modes near z = 1 count as much as the fast ones. The sampled constraints are a proxy: verifyFeltDesign() then checks the
// result with the full tools (margins in both domains, jaLimit on the whole envelope box).
#pragma once

#include <cstdint>
#include <vector>

#include "active_yoke/core/robust/ja_limit.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/yoke_loop.h"
#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

struct FeltSynthOptions {
  std::uint32_t seed = 1;          // std::mt19937 seed of the random starts [-]
  int starts = 4;                  // random starts besides the start controller [-], >= 0
  int max_evals = 600;             // objective evaluations per local run [-], >= 20
  double start_spread = 0.3;       // log-normal spread of the random starts [-], > 0
  AdmittanceParams target{0.1, 0.44, 1.0};  // the admittance whose felt error is minimized (Ja as the spec) [SI]
  double omega_min = 0.1;          // error band [omega_min, omega_max] [rad/s]
  double omega_max = 20.0;
  int band_points = 24;            // log grid of the error [-], >= 4
  std::vector<double> margin_Ja0{1.0, 0.1};  // Ja0 at which the box margin is required [kg.m^2]
  double margin_target = 0.9;      // required robust margin r at each of them [-], in (0, 0.999)
  int edge_points = 5;             // box boundary samples per edge, vertices included [-], >= 2
  PilotEnvelopeBox envelope;       // pilots of the Ja-limit constraint
  double ja_limit_target = 0.09;   // the loop must be stable at this Ja for every grid pilot [kg.m^2]
  int envelope_points = 3;         // grid points per ranged envelope axis [-], >= 2
  double pole_fraction = 1.0 / 3.0;  // controller poles |lambda| <= pole_fraction * pi / T [-]
  double hf_gain_max[3] = {150.0, 4800.0, 1.0};  // |D_i| bounds (error [N.m/rad], theta_m [N.m/rad], C_mes [-])
  double stability_guard = 0.01;   // sampled constraints require decay rate -ln(spectral radius) / T >= this [1/s]
  double penalty = 10.0;           // weight of the constraint violation added to the error [-]
  // After the multistart, the result is checked by the full tools (discreteMargin() at each margin_Ja0, jaLimit()
  // on the envelope box); each destabilizing point they find joins the sampled constraints as a witness and
  // the best design is re-optimized, at most this many times [-], >= 0.
  int verify_rounds = 4;
};
// Throws std::invalid_argument naming the field, value and allowed range.
void validate(const FeltSynthOptions& o);

struct FeltSynthResult {
  StateSpace controller;           // continuous, observable canonical form, 2 states
  double error = 0.0;              // max |felt/ref - 1| over the band grid, at the optimum [-]
  double error_start = 0.0;        // same for the start controller [-]
  double constraint_violation = 0.0;  // max over the sampled constraints (<= 0: all met) [-]
  std::vector<double> start_errors;  // best error of each start (start controller first); +inf if infeasible
  int best_start = 0;
  int evaluations = 0;
  bool feasible = false;            // the sampled constraints (with the witnesses) are met
  bool verified = false;            // ... and the full discrete tools agree (margins, Ja limit)
  int witnesses = 0;                // destabilizing points added by the verification rounds [-]
  std::vector<double> discrete_margins;  // discreteMargin() at each margin_Ja0, final design [-]
  double ja_limit = 0.0;            // jaLimit() Ja_min over the envelope box, final design [kg.m^2]
};

// The canonical 2-state form of `start` must exist (2 states and a0, a1 > 0, or a PD turned into one by
// pdCanonicalController()). `spec` gives plant, period, delay and compensation; its admittance and controller
// are replaced. Deterministic for a given seed.
FeltSynthResult synthesizeFelt(const YokeLoopSpec& spec, const StateSpace& start, const FeltSynthOptions& o);

// The objective and the sampled constraints of a controller, as the synthesis sees them.
struct FeltDesignScore {
  double error = 0.0;      // max |felt/ref - 1| over the band grid [-] (+inf if the nominal loop is unstable)
  double violation = 0.0;  // max over the constraints, <= 0 when all are met [-] (stability: decay rate / 10 1/s)
  // Each constraint: pole radius, |D_i| (3), nominal stability, box at each margin_Ja0, envelope at the Ja limit.
  std::vector<double> constraints;
};
FeltDesignScore scoreFeltDesign(const YokeLoopSpec& spec, const StateSpace& K, const FeltSynthOptions& o);

}  // namespace active_yoke
