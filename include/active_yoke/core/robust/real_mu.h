// Exact real structured singular value for two real parameters (robust.md sec. 1.3, quartic method).
#pragma once

#include <Eigen/Dense>

namespace active_yoke {

struct RealMuResult {
  double mu = 0.0;     // 1 / min{ max(|d1|, |d2|) : det(I - M Delta) = 0 }, 0 if no real solution [-]
  double d1 = 0.0;     // worst-case (smallest) destabilizing d1 [-] (0 when mu == 0)
  double d2 = 0.0;     // worst-case d2 [-]
  int real_roots = 0;  // number of real roots of the quartic q(x) = Im(a(x) conj(b(x))) used (-1: degenerate q == 0)
  double near_real = 0.0;  // min over non-real quartic roots of |Im x| / (1 + |x|): a band-approach indicator [-]
};

// Delta = diag(d1 I2, d2) on a 3x3 M (indices 0,1 share d1).
RealMuResult realMuRepeated(const Eigen::Matrix3cd& M);
// Delta = diag(d1, d2) on a 2x2 M.
RealMuResult realMu2(const Eigen::Matrix2cd& M);
// General form: det(I - M Delta) = a(d1) + d2 b(d1), a, b quadratics (coefficients ascending, complex).
RealMuResult realMuFromPolys(const Eigen::Vector3cd& a, const Eigen::Vector3cd& b);

// Rank-one M = a b^T with n distinct real scalars (Delta = diag(d_i)): det(I - M Delta) = 1 - sum z_i d_i,
// z_i = a_i b_i, and by LP duality mu = min_x sum |Re z_i + x Im z_i| (real z: sum |z_i|). Group
// repeated scalars by summing their z_i first.
double realMuRankOne(const Eigen::VectorXcd& z);

}  // namespace active_yoke
