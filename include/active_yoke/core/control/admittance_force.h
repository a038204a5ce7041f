// The force law an admittance can render in place of its linear Da omega + Ka theta (issue 20, core/feel builds
// them): Ja theta'' = u - F(theta, omega). The admittance integrates it by Tustin around the law's local
// linearization at the current state (stiffness dF/dtheta, damping dF/domega; negative parts stay explicit), so
// a stiff soft stop or a steep regularized friction is integrated implicitly and a linear law reproduces the
// linear model to round-off.
#pragma once

namespace active_yoke {

struct AdmittanceForceValue {
  double force = 0.0;      // F(theta, omega) opposing the motion [N.m]
  double stiffness = 0.0;  // dF/dtheta at (theta, omega) [N.m/rad]
  double damping = 0.0;    // dF/domega at (theta, omega) [N.m.s/rad]
};

// Evaluated once per admittance step from the real-time path: must be allocation-free, lock-free, noexcept in
// practice, and return finite values for finite arguments (a non-finite value makes the step fall back to the
// model's linear Da, Ka for that sample).
class AdmittanceForce {
 public:
  virtual ~AdmittanceForce() = default;
  // theta [rad] and omega [rad/s] are the admittance's own state (theta_ref before the compensation lead).
  virtual AdmittanceForceValue evaluate(double theta, double omega) const = 0;
};

}  // namespace active_yoke
