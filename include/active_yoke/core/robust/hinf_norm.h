// H-infinity (L-infinity) norm by the Bruinsma-Steinbuch / SLICOT AB13DD Hamiltonian iteration.
#pragma once

#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

struct HinfNormOptions {
  double tol = 1e-9;  // relative accuracy of the norm [-]
  int max_iter = 30;  // Hamiltonian iterations (SLICOT MAXIT)
};

struct HinfNormResult {
  double norm = 0.0;            // sup_w sigma_max(G(jw)) (or G(e^{jwT})) [-]; +inf if a pole is on the axis/circle
  double peak_frequency = 0.0;  // [rad/s]; for a discrete system in [0, pi/T]
  bool stable = false;          // all poles in the open left half plane (unit disc): the norm is then H-infinity
  int iterations = 0;
};

// Continuous systems with any D; discrete ones through the bilinear map (alpha = beta = 1, norm-preserving),
// the peak frequency mapped back to [rad/s]. For an unstable system without poles on the stability
// boundary the L-infinity norm is returned (check `stable`). Throws std::invalid_argument on an invalid system.
HinfNormResult hinfNorm(const StateSpace& sys, const HinfNormOptions& options = {});

}  // namespace active_yoke
