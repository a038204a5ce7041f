#include "active_yoke/core/robust/controller_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {
void requireGains(const PdGains& g) {
  auto bad = [](const char* f, double v, const char* allowed) {
    std::ostringstream os;
    os << f << " = " << v << ": must be " << allowed;
    throw std::invalid_argument(os.str());
  };
  if (!std::isfinite(g.Kp) || g.Kp < 0) bad("pd.Kp", g.Kp, "a finite number >= 0 [N.m/rad]");
  if (!std::isfinite(g.Kv) || g.Kv < 0) bad("pd.Kv", g.Kv, "a finite number >= 0 [N.m.s/rad]");
  if (!std::isfinite(g.tau_v) || g.tau_v <= 0) bad("pd.tau_v", g.tau_v, "a finite number > 0 [s]");
}

// The runtime multiplies the inputs by input_scale and the output by output_scale around K.
StateSpace applyScales(StateSpace s, const StateSpaceControllerSpec& spec) {
  const Eigen::Matrix3d S = spec.input_scale.asDiagonal();
  s.B = s.B * S;
  s.D = spec.output_scale * s.D * S;
  s.C = spec.output_scale * s.C;
  return s;
}

void requireShape(const StateSpaceControllerSpec& spec) {
  spec.system.validate("state_space controller");
  if (spec.system.inputs() != 3 || spec.system.outputs() != 1) {
    std::ostringstream os;
    os << "state_space controller '" << spec.name << "': has " << spec.system.inputs() << " inputs and "
       << spec.system.outputs() << " outputs, must have 3 inputs (error, theta_m, C_mes) and 1 output";
    throw std::invalid_argument(os.str());
  }
}
}  // namespace

StateSpace pdControllerContinuous(const PdGains& g) {
  requireGains(g);
  Eigen::MatrixXd A(1, 1), B(1, 3), C(1, 1), D(1, 3);
  A << -1.0 / g.tau_v;
  B << 0.0, 1.0 / g.tau_v, 0.0;
  C << g.Kv / g.tau_v;
  D << g.Kp, -g.Kv / g.tau_v, 0.0;
  return StateSpace(A, B, C, D);
}

StateSpace inverseTustin(const StateSpace& d) {
  d.validate("inverseTustin system");
  if (!d.isDiscrete()) throw std::invalid_argument("inverseTustin: the system must be discrete (sample_time > 0)");
  const int n = d.states();
  const double beta = 2.0 / d.sample_time;
  if (n == 0) return StateSpace(d.A, d.B, d.C, d.D, 0.0);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(d.A + I);
  if (std::abs(lu.determinant()) < 1e-12)
    throw std::invalid_argument("inverseTustin: A_d has an eigenvalue at z = -1 (no continuous equivalent)");
  // Inverse of AB04MD with alpha = 1: A = beta (Ad + I)^-1 (Ad - I), B = sqrt(2 beta) (Ad + I)^-1 Bd,
  // C = sqrt(2 beta) Cd (Ad + I)^-1, D = Dd - Cd (Ad + I)^-1 Bd.
  const Eigen::MatrixXd inv = lu.inverse();
  const double g = std::sqrt(2.0 * beta);
  return StateSpace(beta * inv * (d.A - I), g * inv * d.B, g * d.C * inv, d.D - d.C * inv * d.B, 0.0);
}

StateSpace controllerContinuous(const InnerControllerModel& c) {
  if (c.type == InnerControllerModel::Type::kPd) return pdControllerContinuous(c.pd);
  requireShape(c.state_space);
  const StateSpace& s = c.state_space.system;
  return applyScales(s.isDiscrete() ? inverseTustin(s) : s, c.state_space);
}

StateSpace controllerDiscrete(const InnerControllerModel& c, double T) {
  if (!(std::isfinite(T) && T > 0)) {
    std::ostringstream os;
    os << "sample_time = " << T << ": must be a finite number > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  if (c.type == InnerControllerModel::Type::kPd) return discretizeTustin(pdControllerContinuous(c.pd), T);
  requireShape(c.state_space);
  const StateSpace& s = c.state_space.system;
  if (s.isDiscrete()) {
    if (std::abs(s.sample_time - T) > 1e-9 * T) {
      std::ostringstream os;
      os << "state_space controller '" << c.state_space.name << "': sample_time = " << s.sample_time
         << " s differs from the loop period " << T << " s";
      throw std::invalid_argument(os.str());
    }
    return applyScales(s, c.state_space);
  }
  return applyScales(discretizeTustin(s, T, c.state_space.prewarp_rad_s), c.state_space);
}

}  // namespace active_yoke
