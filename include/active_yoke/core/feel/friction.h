// Coulomb friction, regularized: F = Fc tanh(omega / omega_s). An ideal sign(omega) friction sticks and then
// breaks free in a limit cycle at low speed (the notchy feel users complain of) and chatters around zero speed;
// the tanh is a steep viscous law below omega_s, which the admittance integrates implicitly (the slope Fc/omega_s
// goes into its Tustin matrices), so it neither chatters nor sticks.
#pragma once

#include <cmath>

namespace active_yoke {

struct CoulombFriction {
  double force = 0.0;     // Coulomb friction level Fc [N.m], >= 0
  double velocity = 0.05;  // regularization speed omega_s: the friction reaches 76 % of Fc at omega_s [rad/s], > 0

  void evaluate(double omega, double* f, double* damping) const {
    const double t = std::tanh(omega / velocity);
    *f = force * t;
    *damping = force * (1.0 - t * t) / velocity;
  }
  double maxDamping() const { return force / velocity; }  // the slope at omega = 0 [N.m.s/rad]
};

}  // namespace active_yoke
