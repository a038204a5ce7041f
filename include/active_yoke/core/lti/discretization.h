// Continuous-to-discrete conversion of (A, B, C, D).
#pragma once

#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

// Zero-order hold, exact for piecewise-constant inputs: [[Ad, Bd], [0, I]] = exp([[A, B], [0, 0]] T)
// (Eigen's MatrixFunctions). C and D are unchanged. Requires a continuous system and T > 0 [s].
StateSpace discretizeZoh(const StateSpace& continuous, double sample_time);

// General bilinear map s = beta (z - 1)/(z + 1) in the SLICOT AB04MD convention (alpha scales z):
//   Ad = alpha (beta I - A)^-1 (beta I + A),  Bd = sqrt(2 alpha beta) (beta I - A)^-1 B,
//   Cd = sqrt(2 alpha beta) C (beta I - A)^-1,  Dd = D + C (beta I - A)^-1 B.
// The returned sample time is `sample_time` (0 keeps it marked continuous, as for the AB04MD example).
StateSpace bilinear(const StateSpace& continuous, double alpha, double beta, double sample_time = 0.0);

// Tustin at period T [s]: bilinear with alpha = 1, beta = 2/T; with prewarp_rad_s > 0 the map is exact at
// that frequency: beta = w / tan(w T / 2). Throws std::invalid_argument if (beta I - A) is singular, if the
// prewarp frequency is at or beyond Nyquist, or on a non-positive period.
StateSpace discretizeTustin(const StateSpace& continuous, double sample_time, double prewarp_rad_s = 0.0);

}  // namespace active_yoke
