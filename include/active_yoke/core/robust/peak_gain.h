// The peak gain of a system over frequency by sampling (a log grid refined around each local maximum): cheap and
// robust for the synthesis' inner loop, where hinf_norm.h's exact bisection would be too slow.
#pragma once

#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

struct PeakGain {
  double gamma = 0.0;   // sup over omega of sigma_max [-]
  double omega = 0.0;   // [rad/s]
};
// sup sigma_max(G(jw)) over [omega_min, omega_max] and w = 0: log grid of `points` + golden-section refinement
// around each local maximum. For systems with 1 input (sigma_max is the vector 2-norm) or any other.
PeakGain peakGain(const StateSpace& G, double omega_min = 1e-3, double omega_max = 1e6, int points = 3000);

}  // namespace active_yoke
