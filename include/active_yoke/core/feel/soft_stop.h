// Soft stops: a progressive stiffness over the last part of the travel, before the monitor's hard limit. Over
// `width` beyond `start` the local stiffness rises linearly from 0 to `stiffness`, then stays there:
// F = K d^2 / (2 w) for d < w, K (d - w/2) beyond (d = penetration): continuous in force and stiffness, so the
// stop is felt as a firm, smooth wall without a knock. Positions are absolute (trim does not move the stops).
#pragma once

#include <cmath>

namespace active_yoke {

struct SoftStops {
  double start_positive = 1.0;   // where the positive stop begins [rad], > start_negative
  double start_negative = -1.0;  // where the negative stop begins [rad]
  double stiffness = 0.0;        // final stiffness [N.m/rad], >= 0 (0: no stops)
  double width = 0.1;            // length of the progressive part [rad], > 0

  void evaluate(double theta, double* force, double* k) const {
    *force = 0.0;
    *k = 0.0;
    if (stiffness <= 0.0) return;
    const double d = theta > start_positive ? theta - start_positive
                                            : (theta < start_negative ? start_negative - theta : 0.0);
    if (d <= 0.0) return;
    const double f = d < width ? stiffness * d * d / (2.0 * width) : stiffness * (d - 0.5 * width);
    *k = d < width ? stiffness * d / width : stiffness;
    *force = theta > start_positive ? f : -f;
  }
};

}  // namespace active_yoke
