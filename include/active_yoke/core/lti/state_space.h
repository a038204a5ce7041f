// Linear time-invariant systems in state-space form, continuous or discrete.
#pragma once

#include <complex>
#include <string>

#include <Eigen/Dense>

namespace active_yoke {

// x' = A x + B u, y = C x + D u (continuous, sample_time == 0) or
// x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] (discrete, sample_time > 0 [s]).
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  double sample_time = 0.0;

  StateSpace() = default;
  StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d, double ts = 0.0);

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  bool isDiscrete() const { return sample_time > 0.0; }

  // Throws std::invalid_argument naming `what` when shapes disagree, an entry is non-finite or the
  // sample time is negative / non-finite.
  void validate(const std::string& what = "system") const;

  // G(s) evaluated at a complex point: C (pI - A)^-1 B + D, with p = s (continuous) or z (discrete).
  Eigen::MatrixXcd evaluate(std::complex<double> p) const;
  // Frequency response at omega [rad/s]: p = j omega, or p = exp(j omega T) for a discrete system.
  Eigen::MatrixXcd frequencyResponse(double omega_rad_s) const;
};

}  // namespace active_yoke
