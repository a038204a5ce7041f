// Discretization against closed forms and the published SLICOT AB04MD example.
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "active_yoke/core/lti/discretization.h"

namespace active_yoke {
namespace {

StateSpace doubleIntegrator() {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  D << 0;
  return StateSpace(A, B, C, D);
}

// A lightly damped resonance plus a real pole, two inputs: enough structure for frequency checks.
StateSpace testSystem() {
  Eigen::MatrixXd A(3, 3), B(3, 2), C(2, 3), D(2, 2);
  A << 0, 1, 0, -400, -4, 1, 0, 0, -30;
  B << 0, 0.5, 1, 0, 2, -1;
  C << 1, 0, 0.3, 0, 1, -2;
  D << 0.1, 0, 0, -0.2;
  return StateSpace(A, B, C, D);
}

double relErr(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) { return (a - b).norm() / b.norm(); }

TEST(Zoh, DoubleIntegratorMatchesClosedForm) {
  for (double T : {1e-3, 0.37, 2.0}) {
    const StateSpace d = discretizeZoh(doubleIntegrator(), T);
    Eigen::Matrix2d Ad;
    Ad << 1, T, 0, 1;
    Eigen::Vector2d Bd(T * T / 2, T);
    EXPECT_LT((d.A - Ad).norm(), 1e-12) << "T = " << T;
    EXPECT_LT((d.B - Bd).norm(), 1e-12) << "T = " << T;
    EXPECT_EQ(d.C, doubleIntegrator().C);
    EXPECT_EQ(d.D, doubleIntegrator().D);
    EXPECT_DOUBLE_EQ(d.sample_time, T);
  }
}

TEST(Zoh, FirstOrderMatchesClosedForm) {
  const double a = -7.0, b = 3.0, T = 0.05;
  const StateSpace d = discretizeZoh(StateSpace(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                                Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1)),
                                     T);
  EXPECT_NEAR(d.A(0, 0), std::exp(a * T), 1e-14);
  EXPECT_NEAR(d.B(0, 0), (std::exp(a * T) - 1.0) / a * b, 1e-14);
}

TEST(Bilinear, SlicotAb04mdExample) {
  Eigen::MatrixXd A(2, 2), B(2, 2), C(2, 2), D(2, 2);
  A << 1, 0.5, 0.5, 1;
  B << 0, 1, -1, 0;
  C << -1, 0, 0, 1;
  D << 1, 0, 0, -1;
  const StateSpace d = bilinear(StateSpace(A, B, C, D), 1.0, 1.0);
  Eigen::Matrix2d Ad, Bd, Cd, Dd;  // published to 4 decimals
  Ad << -1, -4, -4, -1;
  Bd << 2.8284, 0, 0, -2.8284;
  Cd << 0, 2.8284, -2.8284, 0;
  Dd << -1, 0, 0, -3;
  EXPECT_LT((d.A - Ad).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((d.B - Bd).cwiseAbs().maxCoeff(), 5e-5);
  EXPECT_LT((d.C - Cd).cwiseAbs().maxCoeff(), 5e-5);
  EXPECT_LT((d.D - Dd).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(d.sample_time, 0.0);  // the example keeps the result unmarked
}

TEST(Tustin, FrequencyResponseEqualsContinuousAtWarpedFrequency) {
  const StateSpace c = testSystem();
  const double T = 1e-3;
  const StateSpace d = discretizeTustin(c, T);
  EXPECT_DOUBLE_EQ(d.sample_time, T);
  for (double w : {0.1, 3.0, 20.0, 150.0, 900.0, 3000.0}) {
    const double warped = (2.0 / T) * std::tan(w * T / 2.0);
    EXPECT_LT(relErr(d.frequencyResponse(w), c.frequencyResponse(warped)), 1e-9) << "w = " << w;
  }
  // Close to DC the warp is negligible: matches the continuous response at the same frequency.
  EXPECT_LT(relErr(d.frequencyResponse(1.0), c.frequencyResponse(1.0)), 1e-6);
  // ... but not near Nyquist (feedthrough D dominates there, hence a modest gap, still 1e6 times the tolerance
  // above), which is what makes the warped-frequency check meaningful.
  EXPECT_GT(relErr(d.frequencyResponse(2500.0), c.frequencyResponse(2500.0)), 1e-3);
}

TEST(Tustin, PrewarpIsExactAtTheChosenFrequency) {
  const StateSpace c = testSystem();
  const double T = 1e-3, wp = 20.0;  // the resonance of testSystem()
  const StateSpace d = discretizeTustin(c, T, wp);
  EXPECT_LT(relErr(d.frequencyResponse(wp), c.frequencyResponse(wp)), 1e-10);
  for (double w : {1.0, 100.0, 2000.0}) {
    const double mapped = wp * std::tan(w * T / 2.0) / std::tan(wp * T / 2.0);
    EXPECT_LT(relErr(d.frequencyResponse(w), c.frequencyResponse(mapped)), 1e-9) << "w = " << w;
  }
  // Without prewarp the lightly damped peak is not hit exactly.
  const StateSpace plain = discretizeTustin(c, T);
  EXPECT_GT(relErr(plain.frequencyResponse(wp), c.frequencyResponse(wp)), 1e-6);
}

TEST(Tustin, DcGainPreserved) {
  const StateSpace c = testSystem();
  const StateSpace d = discretizeTustin(c, 1e-2);
  const Eigen::MatrixXd dc_c = c.D - c.C * c.A.inverse() * c.B;
  const Eigen::MatrixXd dc_d = d.D + d.C * (Eigen::MatrixXd::Identity(3, 3) - d.A).inverse() * d.B;
  EXPECT_LT((dc_c - dc_d).norm(), 1e-10 * dc_c.norm());
}

TEST(Discretization, RejectsBadArguments) {
  const StateSpace c = testSystem();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double T : {0.0, -1e-3, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(discretizeTustin(c, T), std::invalid_argument) << T;
    EXPECT_THROW(discretizeZoh(c, T), std::invalid_argument) << T;
  }
  const double T = 1e-3;
  for (double wp : {-1.0, M_PI / T, 1.5 * M_PI / T, nan}) {
    EXPECT_THROW(discretizeTustin(c, T, wp), std::invalid_argument) << wp;
  }
  EXPECT_NO_THROW(discretizeTustin(c, T, 0.99 * M_PI / T));
  const StateSpace d = discretizeTustin(c, T);
  EXPECT_THROW(discretizeTustin(d, T), std::invalid_argument);
  EXPECT_THROW(discretizeZoh(d, T), std::invalid_argument);
  // A pole exactly at s = 2/T makes (beta I - A) singular.
  StateSpace bad(Eigen::MatrixXd::Constant(1, 1, 2.0 / T), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                 Eigen::MatrixXd::Zero(1, 1));
  EXPECT_THROW(discretizeTustin(bad, T), std::invalid_argument);
  EXPECT_THROW(bilinear(c, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(bilinear(c, 1.0, -1.0), std::invalid_argument);
  try {
    discretizeTustin(c, -2.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample time"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace active_yoke
