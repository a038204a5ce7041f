#include "active_yoke/core/robust/eigen_balance.h"

#include <cmath>

namespace active_yoke {

void balanceForEigenvalues(Eigen::Ref<Eigen::MatrixXd> A, Eigen::VectorXd* scale) {
  const Eigen::Index n = A.rows();
  if (scale) scale->setOnes(n);
  constexpr double kRadix = 2.0, kSq = kRadix * kRadix;
  // Each sweep scales row i by 1/f and column i by f when that lowers c + r by at least 5 %; a bounded number
  // of sweeps (each rescale strictly lowers the sum of the off-diagonal norms, so this ends far earlier).
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(A(j, i));
        r += std::abs(A(i, j));
      }
      if (c == 0.0 || r == 0.0 || !std::isfinite(c) || !std::isfinite(r)) continue;
      const double s = c + r;
      double f = 1.0, g = r / kRadix;
      while (c < g) {
        f *= kRadix;
        c *= kSq;
      }
      g = r * kRadix;
      while (c > g) {
        f /= kRadix;
        c /= kSq;
      }
      if ((c + r) / f < 0.95 * s) {
        done = false;
        A.row(i) /= f;
        A.col(i) *= f;
        if (scale) (*scale)(i) *= f;
      }
    }
    if (done) break;
  }
}

Eigen::VectorXcd balancedEigenvalues(const Eigen::MatrixXd& A) {
  Eigen::MatrixXd B = A;
  balanceForEigenvalues(B);
  return Eigen::EigenSolver<Eigen::MatrixXd>(B, false).eigenvalues();
}

}  // namespace active_yoke
