// Smallest apparent inertia Ja for which the loop is stable for every pilot in an envelope.
#pragma once

#include "active_yoke/core/robust/yoke_loop.h"

namespace active_yoke {

struct PilotEnvelopeBox {
  double Jp_max = 0.06;  // pilot inertia range [0, Jp_max] [kg.m^2]
  double Kp_max = 0.0;   // pilot stiffness range [0, Kp_max] [N.m/rad]
  double Dp_min = 0.0;   // pilot damping range [Dp_min, Dp_max] [N.m.s/rad]
  double Dp_max = 0.0;
};

struct JaLimitOptions {
  LoopDomain domain = LoopDomain::kDiscrete;
  double Ja_lo = 1e-3;     // search range [kg.m^2]
  double Ja_hi = 10.0;
  double rel_tol = 1e-3;   // relative accuracy on Ja [-]
  int directions_per_side = 4;  // envelope box ray grid of the verifying search (see BoxSearchOptions)
  int grid_points_per_axis = 5;  // initial witness grid over the envelope (vertices included), >= 2 [-]
  // Envelopes with at most this many ranged parameters (where a box search is cheap) are also box-checked at
  // Ja = (1 + 8 rel_tol 4^k) Ja_min, k = 0, 1, ..., and at Ja_hi: this catches instability bands above the
  // answer where stability is not monotone in Ja (the continuous Pade model of the H-inf loop) [-]
  int ladder_max_params = 1;
};

struct JaLimitResult {
  bool found = false;        // false: unstable even at Ja_hi, or stable down to Ja_lo (Ja_min = Ja_lo)
  double Ja_min = 0.0;       // smallest robustly stable Ja [kg.m^2] (an upper bound within rel_tol)
  double worst_Jp = 0.0, worst_Kp = 0.0, worst_Dp = 0.0;  // destabilizing pilot just below Ja_min [SI]
  int evaluations = 0;       // loop eigenvalue evaluations [-]
};

// Ja_min = max over the envelope of the per-pilot smallest stable Ja (Da, Ka from spec.admittance), stability
// assumed monotone in Ja. Bisection on a small witness set of pilots (a grid, sharpened by local search), whose
// answer is then confirmed by one robust-stability check of the envelope box (stable at its center and no
// instability within it: box margin >= 1 in normalized coordinates); a pilot that check finds unstable becomes
// a witness and the bisection is redone (everything below the Ja where it was found then counts as unstable).
// Usually one or two box searches in all (plus the ladder of ladder_max_params).
JaLimitResult jaLimit(const YokeLoopSpec& spec, const PilotEnvelopeBox& envelope, const JaLimitOptions& options = {});

// Stability growth (max Re lambda, or spectral radius - 1) at one pilot (Jp, Kp, Dp) and Ja [SI].
double pilotGrowth(const YokeLoopSpec& spec, LoopDomain domain, double Ja, double Jp, double Kp, double Dp);

}  // namespace active_yoke
