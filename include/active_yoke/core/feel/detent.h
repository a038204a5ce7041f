// A detent: a small notch the yoke clicks into at a set position (e.g. a neutral gate). Within +-width of its
// position it pulls toward it, F = A sin(pi (theta - p) / width), zero and continuous at the edges; the outer
// halves present a negative stiffness (the "click"), which the safety check counts.
#pragma once

#include <cmath>

namespace active_yoke {

struct Detent {
  double position = 0.0;  // absolute position [rad]
  double force = 0.0;     // peak restoring force A [N.m], >= 0
  double width = 0.02;    // half-width of the notch [rad], > 0

  void evaluate(double theta, double* f, double* k) const {
    const double x = theta - position;
    if (force <= 0.0 || std::abs(x) >= width) {
      *f = 0.0;
      *k = 0.0;
      return;
    }
    const double a = M_PI * x / width;
    *f = force * std::sin(a);
    *k = force * M_PI / width * std::cos(a);
  }
  double maxStiffness() const { return force * M_PI / width; }  // |dF/dtheta| at most, at the centre [N.m/rad]
};

}  // namespace active_yoke
