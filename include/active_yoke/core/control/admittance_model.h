// The reference admittance Yref(s) = 1 / (Ja s^2 + Da s + Ka) of the outer loop.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "active_yoke/core/control/admittance_force.h"

namespace active_yoke {

struct AdmittanceParams {
  double Ja = 1.0;   // apparent inertia [kg.m^2], > 0
  double Da = 0.44;  // apparent damping [N.m.s/rad], >= 0
  double Ka = 1.0;   // apparent stiffness [N.m/rad], >= 0 (0: pure inertia and damping)
};

// Why a parameter set is not physical (non-finite, Ja <= 0, Da < 0, Ka < 0), naming the parameter, its value
// and the allowed range; std::nullopt when it is valid.
std::optional<std::string> checkAdmittance(const AdmittanceParams& p);

enum class AdmittanceMode {
  kNormal,   // theta_ref = Yref * torque
  kMinimal,  // Yref = 0: theta_ref held where it was when the mode was entered, omega_ref = 0
};

// Tustin (trapezoidal) discretization of the state-space form x = (theta_ref, omega_ref),
// x' = [[0, 1], [-Ka/Ja, -Da/Ja]] x + [0, 1/Ja] u, which is exactly the Tustin transform of Yref(s) while
// keeping the state in physical coordinates. Changing Ja, Da or Ka therefore leaves theta_ref and omega_ref
// continuous (bumpless). All storage is fixed-size: every call is allocation-free and real-time safe.
class AdmittanceModel {
 public:
  // sample_time [s] > 0; throws std::invalid_argument on a bad period or parameters.
  explicit AdmittanceModel(double sample_time, const AdmittanceParams& params = {});

  // Bumpless change of parameters. Returns false and keeps the old ones when checkAdmittance() fails.
  bool setParams(const AdmittanceParams& params);
  const AdmittanceParams& params() const { return params_; }

  // Entering kMinimal zeroes omega_ref and holds theta_ref; the input is still remembered, so leaving it
  // resumes the trapezoid from (held theta_ref, 0) without a jump.
  void setMode(AdmittanceMode mode);
  AdmittanceMode mode() const { return mode_; }

  // Restarts at (theta [rad], omega [rad/s]) with the previous input taken as `torque` [N.m]. Non-finite
  // values count as 0; omega is forced to 0 in kMinimal mode.
  void reset(double theta = 0.0, double omega = 0.0, double torque = 0.0);

  // Advances one sample with input torque u[k] [N.m] and returns theta_ref[k] [rad].
  // A non-finite input is treated as 0 (the caller should flag it).
  double step(double torque);

  // Renders a force law in place of Da omega + Ka theta (Ja stays the model's): Ja theta'' = u - F(theta, omega),
  // Tustin around F's local linearization at the state of each step (its positive stiffness and damping in the
  // matrices, the rest as input), so a linear F = Da omega + Ka theta gives this model's own output to
  // round-off. nullptr (the default) restores the linear model exactly. Not owned; must outlive its use.
  void setForceLaw(const AdmittanceForce* law);
  const AdmittanceForce* forceLaw() const { return law_; }

  double theta() const { return x_(0); }
  double omega() const { return x_(1); }
  double sampleTime() const { return T_; }

 private:
  void recompute();
  // The residual input u - (F - k theta - d omega) at the state, and the local (k, d) >= 0 it leaves in Phi.
  double residualInput(double torque, double* k, double* d) const;

  double T_;
  AdmittanceParams params_;
  AdmittanceMode mode_ = AdmittanceMode::kNormal;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d Phi_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d Gamma_ = Eigen::Vector2d::Zero();
  double u_prev_ = 0.0;  // previous input; with a force law the previous residual input
  const AdmittanceForce* law_ = nullptr;
};

}  // namespace active_yoke
