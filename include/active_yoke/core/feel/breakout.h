// Breakout: the force the pilot must exceed before the yoke leaves its neutral. Rendered as a smooth, steep spring
// that saturates at the breakout force, F = B tanh(theta / w): a function of position only, so it cannot chatter
// at rest the way a sign(omega) threshold does, and the admittance integrates its steep centre implicitly.
#pragma once

#include <cmath>

namespace active_yoke {

struct Breakout {
  double force_positive = 0.0;  // breakout force for theta > neutral [N.m], >= 0
  double force_negative = 0.0;  // breakout force for theta < neutral [N.m], >= 0 (magnitude)
  double width = 0.005;         // deflection over which the breakout builds up (tanh scale) [rad], > 0

  // Force [N.m] and its slope [N.m/rad] at deflection x = theta - neutral [rad].
  void evaluate(double x, double* force, double* stiffness) const {
    const double B = x >= 0.0 ? force_positive : force_negative;
    const double t = std::tanh(x / width);
    *force = B * t;
    *stiffness = B * (1.0 - t * t) / width;
  }
};

}  // namespace active_yoke
