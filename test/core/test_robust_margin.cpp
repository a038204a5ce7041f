// Stability margins on published reference problems (robust.md sec. 4, cases A and B).
#include <gtest/gtest.h>

#include <cmath>

#include "active_yoke/core/robust/box_margin.h"
#include "active_yoke/core/robust/margin.h"

using namespace active_yoke;

namespace {
// Roots of sum c_i s^i via the companion matrix.
Eigen::VectorXcd roots(const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) C(i, n - 1) = -c(i) / c(n);
  return C.eigenvalues();
}
Eigen::VectorXd polymul(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
  for (int i = 0; i < a.size(); ++i)
    for (int j = 0; j < b.size(); ++j) r(i + j) += a(i) * b(j);
  return r;
}

// Case A (MathWorks two-mass-spring): (0.001s+1)^3 s^2 (m1 m2 s^2 + k (m1+m2)) + 100 k (s+1)^3,
// m1, m2, k = 1 + 0.2 delta.
Eigen::VectorXd caseAPoly(const Eigen::VectorXd& d) {
  const double m1 = 1 + 0.2 * d(0), m2 = 1 + 0.2 * d(1), k = 1 + 0.2 * d(2);
  Eigen::VectorXd f(2), p1(3), s2(3), q(4);
  f << 1, 0.001;
  Eigen::VectorXd f3 = polymul(polymul(f, f), f);
  s2 << 0, 0, 1;
  p1 << k * (m1 + m2), 0, m1 * m2;
  Eigen::VectorXd lhs = polymul(polymul(f3, s2), p1);
  q << 1, 3, 3, 1;
  lhs.head(4) += 100 * k * q;
  return lhs;
}

// Case B: closed-loop characteristic polynomial s^3 + a2 s^2 + a1 s + a0 (robust.md), q1 = 1.4 + 1.1 d1,
// q2 = 0.85 + 0.85 d2.
constexpr double c1 = 1.4, r1 = 1.1, c2 = 0.85, r2 = 0.85;
Eigen::Matrix3d caseBA(double q1, double q2) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 1) = A(1, 2) = 1;
  A(2, 0) = -(6 * q1 + 6 * q2 + 2 * q1 * q2 + 1.01);
  A(2, 1) = -(q1 + q2 + 3);
  A(2, 2) = -(q1 + q2 + 1);
  return A;
}
// LFT of case B with Delta = diag(d2, d2, d1) (the bilinear q1 q2 term needs d2 twice):
// w_a = d2 x1, w_b = d2 (f + 2 c1 x1), w_c = d1 (f + 2 c2 x1 + 2 r2 w_a), f = 6x1 + x2 + x3,
// x3' += -r2 w_b - r1 w_c. M(s) = Dzw + Cz (sI - A0)^-1 Bw.
Eigen::Matrix3cd caseBM(std::complex<double> s) {
  const Eigen::Matrix3d A0 = caseBA(c1, c2);
  Eigen::Matrix3d Bw = Eigen::Matrix3d::Zero(), Cz, Dzw = Eigen::Matrix3d::Zero();
  Bw(2, 1) = -r2;
  Bw(2, 2) = -r1;
  Cz << 1, 0, 0, 6 + 2 * c1, 1, 1, 6 + 2 * c2, 1, 1;
  Dzw(2, 0) = 2 * r2;
  const Eigen::Matrix3cd X = (s * Eigen::Matrix3cd::Identity() - A0.cast<std::complex<double>>()).inverse();
  return Dzw.cast<std::complex<double>>() + Cz.cast<std::complex<double>>() * X * Bw.cast<std::complex<double>>();
}
RealMuResult caseBMu(double w) { return realMuRepeated(caseBM(std::complex<double>(0.0, w))); }
}  // namespace

TEST(BoxMargin, CaseATwoMassSpringThreeParametersAtVertex) {
  auto growth = [](const Eigen::VectorXd& d) { return roots(caseAPoly(d)).real().maxCoeff(); };
  BoxSearchOptions o;
  o.r_max = 4.5;
  o.directions_per_side = 6;
  o.tol = 1e-6;
  const BoxMarginResult r = boxStabilityMargin(growth, 3, o);
  ASSERT_TRUE(r.nominal_stable);
  EXPECT_NEAR(r.margin, 2.88636, 2e-5);
  // The worst case is the vertex (m1, m2, k) = (0.42273, 0.42273, 1.57727).
  EXPECT_NEAR(1 + 0.2 * r.worst(0), 0.42273, 1e-4);
  EXPECT_NEAR(1 + 0.2 * r.worst(1), 0.42273, 1e-4);
  EXPECT_NEAR(1 + 0.2 * r.worst(2), 1.57727, 1e-4);
  const Eigen::VectorXcd p = roots(caseAPoly(r.worst));
  double best = 1e9;
  for (int i = 0; i < p.size(); ++i) best = std::min(best, std::abs(p(i) - std::complex<double>(0, 575.0339)));
  EXPECT_LT(best, 0.05);
}

TEST(BoxMargin, CaseBUnstableIslandByRaySearch) {
  auto growth = [](const Eigen::VectorXd& d) {
    return caseBA(c1 + r1 * d(0), c2 + r2 * d(1)).eigenvalues().real().maxCoeff();
  };
  BoxSearchOptions o;
  o.r_max = 2.0;
  o.tol = 1e-7;
  const BoxMarginResult r = boxStabilityMargin(growth, 2, o);
  ASSERT_TRUE(r.nominal_stable);
  EXPECT_NEAR(r.margin, 3.0 / 11.0, 1e-5);
  EXPECT_NEAR(c1 + r1 * r.worst(0), 1.1, 1e-4);
  EXPECT_NEAR(c2 + r2 * r.worst(1), 1.0, 2e-3);  // the disk touches the box side: flat in q2
}

TEST(MuSweep, CaseBNarrowPeakFoundByRefinementMissedByCoarseGrid) {
  MuSweepOptions coarse;
  coarse.points = 201;  // log spacing 7 %: no grid point falls in the 2.9 %-wide band
  coarse.refine = false;
  std::vector<MuPoint> curve;
  const MuPeak c = sweepMu(caseBMu, coarse, &curve);
  // No coarse grid point lies in the band [2.204, 2.268] rad/s where mu > 0 ...
  for (const auto& p : curve) {
    if (p.omega > 2.204 && p.omega < 2.268) ADD_FAILURE() << "grid point in band " << p.omega;
    else EXPECT_LT(p.mu.mu, 1e-3) << p.omega;  // outside: at most far-away real solutions (|delta| > 1000)
  }
  // ... so the coarse sweep only sees the omega = 0 branch (robstab's 1.23888).
  EXPECT_NEAR(1.0 / c.mu, 1.23888, 1e-4);
  EXPECT_EQ(c.omega, 0.0);

  MuSweepOptions fine = coarse;
  fine.refine = true;
  const MuPeak f = sweepMu(caseBMu, fine);
  EXPECT_NEAR(1.0 / f.mu, 3.0 / 11.0, 1e-6);
  EXPECT_NEAR(f.omega, std::sqrt(5.1), 1e-4);
  // Worst case (q1, q2) = (1.1, 1.0): d1 is the repeated q2 scalar, d2 is q1.
  EXPECT_NEAR(c1 + r1 * f.d2, 1.1, 1e-5);
  EXPECT_NEAR(c2 + r2 * f.d1, 1.0, 5e-3);
  // Cross-check with eigenvalues: A(q*) has a pole at +-j omega*.
  const Eigen::VectorXcd e = caseBA(c1 + r1 * f.d2, c2 + r2 * f.d1).eigenvalues();
  double gap = 1e9;
  for (int i = 0; i < 3; ++i) gap = std::min(gap, std::abs(e(i) - std::complex<double>(0, f.omega)));
  EXPECT_LT(gap, 1e-5);
}

TEST(MuSweep, CaseBBandEdges) {
  // Significant mu only on [2.204, 2.268] (robust.md): probe just inside and outside.
  EXPECT_GT(caseBMu(2.21).mu, 0.5);
  EXPECT_GT(caseBMu(2.26).mu, 0.5);
  EXPECT_LT(caseBMu(2.19).mu, 1e-3);
  EXPECT_LT(caseBMu(2.28).mu, 1e-3);
}
