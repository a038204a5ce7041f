// The yoke's pitch angle against FlightGear's elevator. The yoke's calibrated travel (the angle at full
// deflection) maps to -1...1; FlightGear's sign is negative = nose up (pull). FlightGear's elevator and its
// elevator trim add in the flight model (JSBSim: elevator-cmd + pitch-trim-cmd), and the bench owns the neutral:
// so the elevator sent is the yoke's deflection less the trim FlightGear already adds, and the autopilot's
// command maps back to the yoke angle at which the two sum to what the autopilot asks.
#pragma once

#include <algorithm>

namespace active_yoke {
namespace flightgear {

struct YokeAxis {
  double travel = 0.5;     // [rad] |theta_y| at full elevator, > 0
  double pull_sign = 1.0;  // +1: theta_y > 0 is a pull (nose up); -1 the other way

  // Pull as a fraction of full travel, in [-1, 1] (> 0 = pull).
  double pull(double theta) const { return std::min(1.0, std::max(-1.0, pull_sign * theta / travel)); }

  // What to send as /controls/flight/elevator for the yoke at theta, FlightGear's trim being `trim`.
  double elevatorFor(double theta, double trim) const {
    return std::min(1.0, std::max(-1.0, -pull(theta) - trim));
  }

  // The yoke angle that shows FlightGear's total elevator (elevator + trim): the autopilot's back-drive target.
  double thetaFor(double elevator, double trim) const {
    const double total = std::min(1.0, std::max(-1.0, elevator + trim));
    return -total * travel / pull_sign;
  }
};

}  // namespace flightgear
}  // namespace active_yoke
