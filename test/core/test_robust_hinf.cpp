// H-infinity norm against SLICOT AB13DD's published example and dense-grid oracles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/SVD>

#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/robust/hinf_norm.h"

using namespace active_yoke;

namespace {
double sigma(const StateSpace& s, double w) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(s.frequencyResponse(w)).singularValues()(0);
}
// Dense log grid plus local golden refinement: a lower bound that converges to the norm.
double gridNorm(const StateSpace& s, double wmin, double wmax, int n) {
  double best = sigma(s, 0.0);
  for (int i = 0; i < n; ++i) best = std::max(best, sigma(s, wmin * std::pow(wmax / wmin, double(i) / (n - 1))));
  return best;
}
StateSpace randomStable(std::mt19937& rng, int n, int m, int p, bool with_d) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd A(n, n), B(n, m), C(p, n), D = Eigen::MatrixXd::Zero(p, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = N(rng);
  const double shift = A.eigenvalues().real().maxCoeff() + 0.3;
  A -= shift * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < B.size(); ++i) B.data()[i] = N(rng);
  for (int i = 0; i < C.size(); ++i) C.data()[i] = N(rng);
  if (with_d)
    for (int i = 0; i < D.size(); ++i) D.data()[i] = N(rng);
  return StateSpace(A, B, C, D);
}
}  // namespace

TEST(HinfNorm, SlicotAb13ddExample) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A.block<2, 2>(0, 0) << 0, 1, -0.5, -0.0002;
  A.block<2, 2>(2, 2) << 0, 1, -1, -0.00002;
  A.block<2, 2>(4, 4) << 0, 1, -2, -0.000002;
  Eigen::MatrixXd B(6, 1);
  B << 1, 0, 1, 0, 1, 0;
  const StateSpace s(A, B, B.transpose(), Eigen::MatrixXd::Zero(1, 1));
  const HinfNormResult r = hinfNorm(s);
  EXPECT_TRUE(r.stable);
  EXPECT_NEAR(r.norm / 5.000000001e5, 1.0, 1e-8);
  EXPECT_NEAR(r.peak_frequency, 1.414213562, 1e-8);
  EXPECT_LE(r.iterations, 30);
}

TEST(HinfNorm, RandomSystemsWithAndWithoutFeedthroughMatchDenseGrid) {
  std::mt19937 rng(7);
  for (int k = 0; k < 20; ++k) {
    const StateSpace s = randomStable(rng, 5, 2, 3, k % 2 == 1);
    const HinfNormResult r = hinfNorm(s);
    const double g = gridNorm(s, 1e-3, 1e3, 20000);
    EXPECT_GE(r.norm, g * (1 - 1e-9)) << k;   // the grid can only underestimate
    EXPECT_LE(r.norm, g * (1 + 2e-3)) << k;   // and is close on a dense grid
    EXPECT_NEAR(sigma(s, r.peak_frequency), r.norm, 1e-6 * r.norm) << k;  // the peak is where claimed
  }
}

TEST(HinfNorm, DiscreteSystemViaBilinearMatchesUnitCircleGrid) {
  std::mt19937 rng(11);
  const double T = 1e-2;
  for (int k = 0; k < 10; ++k) {
    const StateSpace d = discretizeZoh(randomStable(rng, 4, 1, 2, k % 2 == 0), T);
    const HinfNormResult r = hinfNorm(d);
    double g = 0.0;
    for (int i = 0; i <= 40000; ++i) g = std::max(g, sigma(d, M_PI / T * i / 40000.0));
    EXPECT_TRUE(r.stable);
    EXPECT_GE(r.norm, g * (1 - 1e-9)) << k;
    EXPECT_LE(r.norm, g * (1 + 1e-3)) << k;
    EXPECT_NEAR(sigma(d, r.peak_frequency), r.norm, 1e-6 * r.norm) << k;
  }
}

TEST(HinfNorm, PoleOnImaginaryAxisGivesInfinity) {
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -4, 0;
  const StateSpace s(A, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1));
  const HinfNormResult r = hinfNorm(s);
  EXPECT_TRUE(std::isinf(r.norm));
  EXPECT_NEAR(r.peak_frequency, 2.0, 1e-9);
}
