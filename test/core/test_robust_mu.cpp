// Exact real mu (quartic method) against analytic rank-one values and a brute-force oracle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "active_yoke/core/robust/real_mu.h"

using namespace active_yoke;
using cd = std::complex<double>;

namespace {
// Brute force: a(x) = det(I - M diag(x, x, 0)) and b(x) = det(I - M diag(x, x, 1)) - a(x) from direct
// determinants; scan x finely for sign changes of Im(a conj b) (where d2 = -a/b is real) and take
// min max(|x|, |d2|). For real M (degenerate) minimize over the whole curve instead.
double bruteMu(const Eigen::Matrix3cd& M, double R, int n) {
  auto ab = [&](double x, cd* a, cd* b) {
    Eigen::Matrix3cd I = Eigen::Matrix3cd::Identity();
    const Eigen::Vector3cd d0(x, x, 0.0), d1(x, x, 1.0);
    *a = (I - M * d0.asDiagonal()).determinant();
    *b = (I - M * d1.asDiagonal()).determinant() - *a;
  };
  const bool real = M.imag().cwiseAbs().maxCoeff() == 0.0;
  double best = std::numeric_limits<double>::infinity();
  double prev_x = -R, prev_q = 0.0, best_x = 0.0;
  auto curveR = [&](double x) {
    cd a, b;
    ab(x, &a, &b);
    return std::max(std::abs(x), std::abs((a * std::conj(b)).real() / std::norm(b)));
  };
  for (int i = 0; i <= n; ++i) {
    const double x = -R + 2.0 * R * i / n;
    cd a, b;
    ab(x, &a, &b);
    const double d2 = -(a * std::conj(b)).real() / std::norm(b);
    if (real) {
      if (std::max(std::abs(x), std::abs(d2)) < best) {
        best = std::max(std::abs(x), std::abs(d2));
        best_x = x;
      }
      continue;
    }
    const double q = (a * std::conj(b)).imag();
    if (i > 0 && (q == 0.0 || (q > 0) != (prev_q > 0))) {
      double lo = prev_x, hi = x, qlo = prev_q;  // refine the sign change by bisection
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        cd am, bm;
        ab(mid, &am, &bm);
        const double qm = (am * std::conj(bm)).imag();
        if ((qm > 0) == (qlo > 0)) {
          lo = mid;
          qlo = qm;
        } else {
          hi = mid;
        }
      }
      cd ar, br;
      ab(0.5 * (lo + hi), &ar, &br);
      const double d2r = -(ar * std::conj(br)).real() / std::norm(br);
      best = std::min(best, std::max(std::abs(0.5 * (lo + hi)), std::abs(d2r)));
    }
    prev_x = x;
    prev_q = q;
  }
  if (real) {  // ternary refinement of the best grid point (max(|x|, |g|) is unimodal there)
    double lo = best_x - 2 * R / n, hi = best_x + 2 * R / n;
    for (int k = 0; k < 100; ++k) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      (curveR(m1) < curveR(m2) ? hi : lo) = (curveR(m1) < curveR(m2) ? m2 : m1);
    }
    best = std::min(best, curveR(0.5 * (lo + hi)));
  }
  return std::isfinite(best) ? 1.0 / best : 0.0;
}
}  // namespace

TEST(RealMu, RankOneRealMatchesAnalytic) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d a(N(rng), N(rng), N(rng)), b(N(rng), N(rng), N(rng));
    const Eigen::Matrix3cd M = (a * b.transpose()).cast<cd>();
    const double expected = std::abs(a(0) * b(0) + a(1) * b(1)) + std::abs(a(2) * b(2));
    const RealMuResult r = realMuRepeated(M);
    EXPECT_NEAR(r.mu, expected, 1e-8 * expected) << k;
    // The worst case is destabilizing: det(I - M Delta) = 0.
    const Eigen::Vector3cd d(r.d1, r.d1, r.d2);
    EXPECT_LT(std::abs((Eigen::Matrix3cd::Identity() - M * d.asDiagonal()).determinant()), 1e-8) << k;
    // Distinct reals: sum |a_i b_i|.
    const Eigen::Vector3cd z = (a.array() * b.array()).matrix().cast<cd>();
    EXPECT_NEAR(realMuRankOne(z), a.cwiseProduct(b).cwiseAbs().sum(), 1e-12);
    Eigen::Vector2cd zg(z(0) + z(1), z(2));
    EXPECT_NEAR(realMuRankOne(zg), expected, 1e-12);
  }
}

TEST(RealMu, RankOneComplexDistinctRealsMatchesLpByScan) {
  // det = 1 - sum z_i d_i: min ||d||_inf s.t. sum Re z_i d_i = 1, sum Im z_i d_i = 0, by scanning the
  // direction of the 2-vector solution set (n = 2 gives a unique solution).
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2cd z(cd(N(rng), N(rng)), cd(N(rng), N(rng)));
    Eigen::Matrix2d A;
    A << z(0).real(), z(1).real(), z(0).imag(), z(1).imag();
    const Eigen::Vector2d d = A.colPivHouseholderQr().solve(Eigen::Vector2d(1.0, 0.0));
    EXPECT_NEAR(realMuRankOne(z), 1.0 / d.cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

TEST(RealMu, RandomComplexMatchesBruteForce) {
  std::mt19937 rng(1);
  std::normal_distribution<double> N(0.0, 1.0);
  int nonzero = 0;
  for (int k = 0; k < 40; ++k) {
    Eigen::Matrix3cd M;
    for (int i = 0; i < 9; ++i) M.data()[i] = cd(N(rng), 0.3 * N(rng));
    const RealMuResult r = realMuRepeated(M);
    const double bf = bruteMu(M, 20.0, 200000);
    if (bf > 0.0) ++nonzero;
    EXPECT_NEAR(r.mu, bf, 1e-6 * std::max(1.0, bf)) << k;
    if (r.mu > 0.0) {
      const Eigen::Vector3cd d(r.d1, r.d1, r.d2);
      EXPECT_LT(std::abs((Eigen::Matrix3cd::Identity() - M * d.asDiagonal()).determinant()), 1e-7) << k;
      EXPECT_NEAR(std::max(std::abs(r.d1), std::abs(r.d2)), 1.0 / r.mu, 1e-12);
    }
  }
  EXPECT_GT(nonzero, 10);  // the oracle exercised real solutions, not only mu = 0
}

TEST(RealMu, RealMatrixUsesDegenerateBranch) {
  std::mt19937 rng(9);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    Eigen::Matrix3cd M;
    for (int i = 0; i < 9; ++i) M.data()[i] = cd(N(rng), 0.0);
    const RealMuResult r = realMuRepeated(M);
    EXPECT_EQ(r.real_roots, -1);
    const double bf = bruteMu(M, 50.0, 400000);
    EXPECT_NEAR(r.mu, bf, 1e-7 * std::max(1.0, bf)) << k;
  }
}
