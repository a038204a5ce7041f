#include "active_yoke/core/lti/state_space.h"

#include <cmath>
#include <stdexcept>

namespace active_yoke {

StateSpace::StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d, double ts)
    : A(std::move(a)), B(std::move(b)), C(std::move(c)), D(std::move(d)), sample_time(ts) {}

void StateSpace::validate(const std::string& what) const {
  auto fail = [&](const std::string& msg) { throw std::invalid_argument(what + ": " + msg); };
  if (A.rows() != A.cols()) {
    fail("A must be square, got " + std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
  }
  const auto n = A.rows();
  if (B.rows() != n) fail("B must have " + std::to_string(n) + " rows (as A), got " + std::to_string(B.rows()));
  if (C.cols() != n) fail("C must have " + std::to_string(n) + " columns (as A), got " + std::to_string(C.cols()));
  if (D.rows() != C.rows() || D.cols() != B.cols()) {
    fail("D must be " + std::to_string(C.rows()) + "x" + std::to_string(B.cols()) + " (outputs x inputs), got " +
         std::to_string(D.rows()) + "x" + std::to_string(D.cols()));
  }
  if (!A.allFinite() || !B.allFinite() || !C.allFinite() || !D.allFinite()) fail("matrices must be finite");
  if (!std::isfinite(sample_time) || sample_time < 0.0) {
    fail("sample_time = " + std::to_string(sample_time) + ": must be 0 (continuous) or a finite period > 0 [s]");
  }
}

Eigen::MatrixXcd StateSpace::evaluate(std::complex<double> p) const {
  const auto n = A.rows();
  Eigen::MatrixXcd M = p * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>();
  Eigen::MatrixXcd G = D.cast<std::complex<double>>();
  if (n > 0) G += C.cast<std::complex<double>>() * M.partialPivLu().solve(B.cast<std::complex<double>>());
  return G;
}

Eigen::MatrixXcd StateSpace::frequencyResponse(double omega_rad_s) const {
  const std::complex<double> jw(0.0, omega_rad_s);
  return evaluate(isDiscrete() ? std::exp(jw * sample_time) : jw);
}

}  // namespace active_yoke
