#include "active_yoke/core/control/state_space_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {
StateSpace discreteFor(const StateSpaceControllerSpec& spec, double T) {
  const std::string what = "StateSpaceController '" + spec.name + "'";
  if (!(std::isfinite(T) && T > 0.0)) {
    std::ostringstream os;
    os << what << ": sample_time = " << T << ": must be a finite period > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  spec.system.validate(what);
  if (spec.system.inputs() != 3 || spec.system.outputs() != 1) {
    throw std::invalid_argument(what + ": the system must have 3 inputs (error, theta_m, C_mes) and 1 output, got " +
                                std::to_string(spec.system.inputs()) + " inputs and " +
                                std::to_string(spec.system.outputs()) + " outputs");
  }
  if (!spec.input_scale.allFinite()) throw std::invalid_argument(what + ": input_scale must be finite");
  if (!std::isfinite(spec.output_scale)) throw std::invalid_argument(what + ": output_scale must be finite");
  if (!spec.system.isDiscrete()) return discretizeTustin(spec.system, T, spec.prewarp_rad_s);
  if (std::abs(spec.system.sample_time - T) > 1e-9 * T) {
    std::ostringstream os;
    os << what << ": discrete system sample_time = " << spec.system.sample_time << " s differs from the loop period "
       << T << " s (allowed: equal within 1e-9 relative)";
    throw std::invalid_argument(os.str());
  }
  return spec.system;
}
}  // namespace

StateSpaceController::StateSpaceController(const StateSpaceControllerSpec& spec, double sample_time)
    : spec_(spec), T_(sample_time), lti_(discreteFor(spec, sample_time)), u_(Eigen::VectorXd::Zero(3)) {}

double StateSpaceController::update(const PositionControllerInput& in) {
  if (!(std::isfinite(in.tracking_error) && std::isfinite(in.theta_m) && std::isfinite(in.torque_measured))) {
    return 0.0;  // state untouched
  }
  u_(0) = spec_.input_scale(0) * in.tracking_error;
  u_(1) = spec_.input_scale(1) * in.theta_m;
  u_(2) = spec_.input_scale(2) * in.torque_measured;
  return spec_.output_scale * lti_.step(u_)(0);
}

void StateSpaceController::reset() { lti_.reset(); }

void StateSpaceController::seed(const PositionControllerInput& in) {
  if (!(std::isfinite(in.tracking_error) && std::isfinite(in.theta_m) && std::isfinite(in.torque_measured))) {
    reset();
    return;
  }
  u_(0) = spec_.input_scale(0) * in.tracking_error;
  u_(1) = spec_.input_scale(1) * in.theta_m;
  u_(2) = spec_.input_scale(2) * in.torque_measured;
  if (!lti_.seedSteadyState(u_)) reset();  // an integrator: no equilibrium, start from rest instead
}

std::unique_ptr<PositionController> StateSpaceController::clone() const {
  return std::make_unique<StateSpaceController>(*this);
}

LowFrequencyGains StateSpaceController::lowFrequencyGains() const {
  const StateSpace& d = lti_.system();
  LowFrequencyGains g;
  const int n = d.states();
  Eigen::RowVector3d k0 = d.D.row(0), k1 = Eigen::RowVector3d::Zero();
  if (n > 0) {
    // K(z) = C (zI - A)^-1 B + D: K(1) = C (I - A)^-1 B + D, dK/dz(1) = -C (I - A)^-2 B, dK/ds = T dK/dz.
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - d.A);
    const Eigen::MatrixXd X1 = lu.solve(d.B), X2 = lu.solve(X1);
    k0 += (d.C * X1).row(0);
    k1 = -T_ * (d.C * X2).row(0);
  }
  for (int j = 0; j < 3; ++j) {
    g.k0[j] = spec_.output_scale * k0(j) * spec_.input_scale(j);
    g.k1[j] = spec_.output_scale * k1(j) * spec_.input_scale(j);
  }
  return g;
}

}  // namespace active_yoke
