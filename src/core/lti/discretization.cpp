#include "active_yoke/core/lti/discretization.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace active_yoke {

StateSpace discretizeZoh(const StateSpace& c, double T) {
  c.validate("discretizeZoh");
  if (c.isDiscrete()) throw std::invalid_argument("discretizeZoh: the system is already discrete");
  if (!(std::isfinite(T) && T > 0.0)) {
    throw std::invalid_argument("discretizeZoh: sample time " + std::to_string(T) + " must be > 0 [s]");
  }
  const int n = c.states(), m = c.inputs();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = c.A * T;
  aug.topRightCorner(n, m) = c.B * T;
  const Eigen::MatrixXd e = aug.exp();
  return StateSpace(e.topLeftCorner(n, n), e.topRightCorner(n, m), c.C, c.D, T);
}

StateSpace bilinear(const StateSpace& c, double alpha, double beta, double sample_time) {
  c.validate("bilinear");
  if (!(std::isfinite(alpha) && alpha > 0.0 && std::isfinite(beta) && beta > 0.0)) {
    throw std::invalid_argument("bilinear: alpha and beta must be finite and > 0");
  }
  const int n = c.states();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(beta * I - c.A);
  if (n > 0 && !lu.isInvertible()) {
    throw std::invalid_argument("bilinear: (beta I - A) is singular: A has an eigenvalue at s = beta = " +
                                std::to_string(beta));
  }
  const double g = std::sqrt(2.0 * alpha * beta);
  StateSpace d;
  d.A = alpha * lu.solve(beta * I + c.A);
  const Eigen::MatrixXd invB = lu.solve(c.B);
  d.B = g * invB;
  // C (beta I - A)^-1 = ((beta I - A)^-T C^T)^T
  d.C = g * (beta * I - c.A).transpose().fullPivLu().solve(c.C.transpose()).transpose();
  d.D = c.D + c.C * invB;
  d.sample_time = sample_time;
  return d;
}

StateSpace discretizeTustin(const StateSpace& c, double T, double prewarp_rad_s) {
  if (!(std::isfinite(T) && T > 0.0)) {
    throw std::invalid_argument("discretizeTustin: sample time " + std::to_string(T) + " must be > 0 [s]");
  }
  if (c.isDiscrete()) throw std::invalid_argument("discretizeTustin: the system is already discrete");
  double beta = 2.0 / T;
  if (prewarp_rad_s != 0.0) {
    if (!(std::isfinite(prewarp_rad_s) && prewarp_rad_s > 0.0 && prewarp_rad_s * T < M_PI)) {
      throw std::invalid_argument("discretizeTustin: prewarp frequency " + std::to_string(prewarp_rad_s) +
                                  " rad/s must be in (0, pi/T = " + std::to_string(M_PI / T) + ")");
    }
    beta = prewarp_rad_s / std::tan(prewarp_rad_s * T / 2.0);
  }
  // With alpha = 1 the AB04MD map gives Cd = sqrt(2 beta) C(...)^-1 and Bd = sqrt(2 beta)(...)^-1 B: a balanced
  // split of the usual (T) B / (1) C factors, with the same transfer function.
  return bilinear(c, 1.0, beta, T);
}

}  // namespace active_yoke
