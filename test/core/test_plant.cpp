// The two-mass spring model: energy, modes, pilot augmentation, parameter validation.
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {
namespace {
using namespace plant_index;

double energy(const YokePlantParams& p, const Eigen::VectorXd& x) {
  const double twist = x(kThetaY) - x(kThetaM);
  return 0.5 * p.Jy * x(kOmegaY) * x(kOmegaY) + 0.5 * p.Jm * x(kOmegaM) * x(kOmegaM) + 0.5 * p.k * twist * twist;
}

TEST(YokePlant, LosslessPlantConservesEnergyUnderZoh) {
  YokePlantParams p;
  p.f = 0.0;
  const StateSpace d = discretizeZoh(yokePlantModel(p), 1e-3);
  Eigen::VectorXd x(4);
  x << 0.01, -0.02, 0.5, -0.1;
  const double e0 = energy(p, x);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 20 s, ~570 periods of the resonance
    x = d.A * x;
    worst = std::max(worst, std::abs(energy(p, x) - e0) / e0);
  }
  EXPECT_LT(worst, 1e-9);
  // With friction the same run must lose energy: the check above is not vacuous.
  YokePlantParams lossy = p;
  lossy.f = 2.5;
  const StateSpace dl = discretizeZoh(yokePlantModel(lossy), 1e-3);
  x << 0.01, -0.02, 0.5, -0.1;
  for (int k = 0; k < 1000; ++k) x = dl.A * x;
  EXPECT_LT(energy(lossy, x), 0.5 * e0);
}

TEST(YokePlant, FreeModesAreTheTwoMassResonance) {
  YokePlantParams p;
  p.f = 0.0;
  const double w = std::sqrt(p.k * (1.0 / p.Jy + 1.0 / p.Jm));
  EXPECT_NEAR(freeResonance(p), w, 1e-12 * w);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(yokePlantModel(p).A).eigenvalues();
  int found_plus = 0, found_minus = 0, found_zero = 0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(ev(i) - std::complex<double>(0, w)) < 1e-8 * w) ++found_plus;
    if (std::abs(ev(i) - std::complex<double>(0, -w)) < 1e-8 * w) ++found_minus;
    if (std::abs(ev(i)) < 1e-6) ++found_zero;  // rigid-body mode (double eigenvalue: looser)
  }
  EXPECT_EQ(found_plus, 1);
  EXPECT_EQ(found_minus, 1);
  EXPECT_EQ(found_zero, 2);
}

TEST(YokePlant, DampedModesMatchCharacteristicPolynomial) {
  // det(sI - A) = s^2 (s^2 + f m s + k m), m = 1/Jy + 1/Jm.
  const YokePlantParams p;
  const double m = 1.0 / p.Jy + 1.0 / p.Jm;
  const std::complex<double> disc = std::sqrt(std::complex<double>(p.f * p.f * m * m - 4.0 * p.k * m));
  const std::complex<double> r1 = (-p.f * m + disc) / 2.0, r2 = (-p.f * m - disc) / 2.0;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(yokePlantModel(p).A).eigenvalues();
  auto has = [&](std::complex<double> r) {
    for (int i = 0; i < 4; ++i)
      if (std::abs(ev(i) - r) < 1e-8 * std::abs(r)) return true;
    return false;
  };
  EXPECT_TRUE(has(r1));
  EXPECT_TRUE(has(r2));
}

TEST(YokePlant, PilotAugmentationRow) {
  const YokePlantParams p;
  PilotImpedance pilot;
  pilot.Jp = 0.05;
  pilot.Dp = 1.2;
  pilot.Kp = 30.0;
  const StateSpace s = yokePlantModel(p, pilot);
  const double J = p.Jy + pilot.Jp;
  EXPECT_NEAR(s.A(kOmegaY, kThetaY), -(p.k + pilot.Kp) / J, 1e-12);
  EXPECT_NEAR(s.A(kOmegaY, kThetaM), p.k / J, 1e-12);
  EXPECT_NEAR(s.A(kOmegaY, kOmegaY), -(p.f + pilot.Dp) / J, 1e-12);
  EXPECT_NEAR(s.A(kOmegaY, kOmegaM), p.f / J, 1e-12);
  EXPECT_NEAR(s.B(kOmegaY, kPilotTorque), 1.0 / J, 1e-12);
  EXPECT_EQ(s.B(kOmegaY, kMotorTorque), 0.0);
  // Motor row and outputs do not see the pilot.
  const StateSpace free = yokePlantModel(p);
  EXPECT_EQ(s.A.row(kOmegaM), free.A.row(kOmegaM));
  EXPECT_EQ(s.B.row(kOmegaM), free.B.row(kOmegaM));
  EXPECT_EQ(s.C, free.C);
  EXPECT_DOUBLE_EQ(s.C(kOutTorque, kThetaY), p.k);
  EXPECT_DOUBLE_EQ(s.C(kOutTorque, kThetaM), -p.k);
  // Static check: a pilot torque Cp against the pilot's own stiffness with a locked motor (theta_m = 0):
  // (k + Kp) theta_y = Cp.
  Eigen::Matrix2d Ayy;  // yoke (theta_y, omega_y) subsystem with theta_m = omega_m = 0
  Ayy << s.A(kThetaY, kThetaY), s.A(kThetaY, kOmegaY), s.A(kOmegaY, kThetaY), s.A(kOmegaY, kOmegaY);
  const Eigen::Vector2d xs = -Ayy.inverse() * Eigen::Vector2d(0.0, s.B(kOmegaY, kPilotTorque) * 2.0);
  EXPECT_NEAR(xs(0), 2.0 / (p.k + pilot.Kp), 1e-12);
}

void expectRejected(const YokePlantParams& p, const std::string& name) {
  try {
    validate(p);
    ADD_FAILURE() << name << " accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
  EXPECT_THROW(yokePlantModel(p), std::invalid_argument);
}

void expectRejected(const PilotImpedance& p, const std::string& name) {
  try {
    validate(p);
    ADD_FAILURE() << name << " accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
  EXPECT_THROW(yokePlantModel(YokePlantParams{}, p), std::invalid_argument);
}

TEST(YokePlant, ValidateNamesEachBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(validate(YokePlantParams{}));
  EXPECT_NO_THROW(validate(PilotImpedance{}));
  for (double bad : {0.0, -1.0, nan}) {
    YokePlantParams p;
    p.k = bad;
    expectRejected(p, "k");
    p = YokePlantParams{};
    p.Jm = bad;
    expectRejected(p, "Jm");
    p = YokePlantParams{};
    p.Jy = bad;
    expectRejected(p, "Jy");
    p = YokePlantParams{};
    p.gear_ratio = bad;
    expectRejected(p, "gear_ratio");
  }
  for (double bad : {-0.1, nan, std::numeric_limits<double>::infinity()}) {
    YokePlantParams p;
    p.f = bad;
    expectRejected(p, "plant.f");
    PilotImpedance q;
    q.Jp = bad;
    expectRejected(q, "Jp");
    q = PilotImpedance{};
    q.Dp = bad;
    expectRejected(q, "Dp");
    q = PilotImpedance{};
    q.Kp = bad;
    expectRejected(q, "Kp");
  }
  YokePlantParams frictionless;
  frictionless.f = 0.0;
  EXPECT_NO_THROW(validate(frictionless));
}

}  // namespace
}  // namespace active_yoke
