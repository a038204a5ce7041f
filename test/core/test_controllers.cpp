// Inner position controllers: PD closed-loop stability and stiffness, PD vs its state-space realization, the
// paper's eq. (5) controller, and the torque limit.
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/control/state_space_controller.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {
namespace {
using namespace plant_index;

constexpr double kT = 1e-3;

// The PD law as a continuous 3-input state-space system, eq. (2): x' = (theta_m - x)/tau,
// C_m = Kp e - (Kv/tau) theta_m + (Kv/tau) x = Kp e - Kv s/(tau s + 1) theta_m.
StateSpace pdRealization(const PdGains& g) {
  Eigen::MatrixXd A(1, 1), B(1, 3), C(1, 1), D(1, 3);
  A << -1.0 / g.tau_v;
  B << 0.0, 1.0 / g.tau_v, 0.0;
  C << g.Kv / g.tau_v;
  D << g.Kp, -g.Kv / g.tau_v, 0.0;
  return StateSpace(A, B, C, D);
}

StateSpace hinfEq5() {
  Eigen::MatrixXd A(2, 2), B(2, 3), C(1, 2), D(1, 3);
  A << -14.85, 388.1, -1.099, -120.8;
  B << -1854, -29.4, 20.79, 471, 12.31, 2.032;
  C << -0.03916, 3.374;
  D << 0.3516, -0.3053, -0.02547;
  return StateSpace(A, B, C, D);
}

// Sampled loop: ZOH plant (4 states), discrete controller K (nk states) fed (0 - theta_y, theta_m, C_mes), and a
// one-sample command delay (1 state). Input: the pilot torque C_p. Output: theta_y.
StateSpace closedLoop(const StateSpace& plant_zoh, const StateSpace& K) {
  const int np = 4, nk = K.states(), n = np + nk + 1;
  Eigen::MatrixXd Cy(3, np);  // controller inputs as a function of the plant state (theta_ref = 0)
  Cy.row(0) = -plant_zoh.C.row(kOutThetaY);
  Cy.row(1) = plant_zoh.C.row(kOutThetaM);
  Cy.row(2) = plant_zoh.C.row(kOutTorque);
  StateSpace cl(Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, 1), Eigen::MatrixXd::Zero(1, n),
                Eigen::MatrixXd::Zero(1, 1), plant_zoh.sample_time);
  cl.A.block(0, 0, np, np) = plant_zoh.A;
  cl.A.block(0, np + nk, np, 1) = plant_zoh.B.col(kMotorTorque);  // the delayed command acts on the plant
  cl.A.block(np, 0, nk, np) = K.B * Cy;
  cl.A.block(np, np, nk, nk) = K.A;
  cl.A.block(np + nk, 0, 1, np) = K.D * Cy;  // delay state <- this sample's command
  cl.A.block(np + nk, np, 1, nk) = K.C;
  cl.B.block(0, 0, np, 1) = plant_zoh.B.col(kPilotTorque);
  cl.C(0, kThetaY) = 1.0;
  return cl;
}

double spectralRadius(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().cwiseAbs().maxCoeff();
}

const StateSpace& plantZoh() {
  static const StateSpace p = discretizeZoh(yokePlantModel(YokePlantParams{}), kT);
  return p;
}

TEST(PdLoop, PaperGainsGiveStableSampledLoop) {
  const PdGains g;  // Kp = 150, Kv = 4.8, tau_v = 1 ms
  const StateSpace cl = closedLoop(plantZoh(), discretizeTustin(pdRealization(g), kT));
  EXPECT_LT(spectralRadius(cl.A), 1.0);
  // The analysis can say "unstable": twenty times the stiffness gain destabilizes the delayed loop
  // (spectral radius about 1.04).
  PdGains hot = g;
  hot.Kp *= 20.0;
  EXPECT_GT(spectralRadius(closedLoop(plantZoh(), discretizeTustin(pdRealization(hot), kT)).A), 1.0);
}

// Sample-by-sample simulation of the same loop with the real PdController; returns theta_y after n samples.
struct LoopSim {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  double delayed = 0.0;
  double step(PositionController& c, double theta_ref, double pilot_torque) {
    const Eigen::VectorXd y = plantZoh().C * x;
    PositionControllerInput in;
    in.tracking_error = theta_ref - y(kOutThetaY);
    in.theta_m = y(kOutThetaM);
    in.torque_measured = y(kOutTorque);
    const double cmd = c.update(in);
    x = plantZoh().A * x + plantZoh().B.col(kMotorTorque) * delayed + plantZoh().B.col(kPilotTorque) * pilot_torque;
    delayed = cmd;
    return y(kOutThetaY);
  }
};

TEST(PdLoop, SimulationFollowsTheClosedLoopMatrix) {
  PdController pd(PdGains{}, kT);
  const StateSpace cl = closedLoop(plantZoh(), discretizeTustin(pdRealization(PdGains{}), kT));
  LoopSim sim;
  // Compare outputs only: the filter state coordinates of the two realizations differ.
  Eigen::VectorXd xc = Eigen::VectorXd::Zero(cl.states());
  const double Cp = 1.0;
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double th_sim = sim.step(pd, 0.0, Cp);
    const double th_cl = (cl.C * xc)(0);
    xc = cl.A * xc + cl.B * Cp;
    worst = std::max(worst, std::abs(th_sim - th_cl));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(PdLoop, StaticStiffnessIsKp) {
  const PdGains g;
  const double Cp = 2.0;
  // By simulation with the real controller.
  PdController pd(g, kT);
  LoopSim sim;
  double th = 0.0;
  for (int k = 0; k < 5000; ++k) th = sim.step(pd, 0.0, Cp);
  EXPECT_NEAR(th, Cp / g.Kp, 1e-6 * Cp / g.Kp);
  // By the closed-loop DC gain C (I - A)^-1 B.
  const StateSpace cl = closedLoop(plantZoh(), discretizeTustin(pdRealization(g), kT));
  const int n = cl.states();
  const double dc = (cl.C * (Eigen::MatrixXd::Identity(n, n) - cl.A).inverse() * cl.B)(0, 0);
  EXPECT_NEAR(dc, 1.0 / g.Kp, 1e-9 / g.Kp);
}

TEST(PdController, MatchesItsStateSpaceRealizationSampleBySample) {
  const PdGains g;
  PdController pd(g, kT);
  StateSpaceControllerSpec spec;
  spec.system = pdRealization(g);
  StateSpaceController ss(spec, kT);
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 0.05);
  double worst = 0.0, biggest = 0.0;
  for (int k = 0; k < 2000; ++k) {
    PositionControllerInput in;
    in.tracking_error = n(rng);
    in.theta_m = n(rng);
    in.torque_measured = 20.0 * n(rng);  // not used by eq. (2): D and B are 0 in that column
    const double a = pd.update(in), b = ss.update(in);
    worst = std::max(worst, std::abs(a - b) / std::max(1.0, std::abs(a)));
    biggest = std::max(biggest, std::abs(a));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(biggest, 10.0);  // the derivative term was exercised
}

TEST(PdController, SeedAndReset) {
  PdController pd(PdGains{}, kT);
  PositionControllerInput in;
  in.theta_m = 0.7;
  pd.seed(in);
  EXPECT_DOUBLE_EQ(pd.update(in), 0.0);  // theta_m "had been constant": no derivative kick
  in.tracking_error = 0.01;
  EXPECT_DOUBLE_EQ(pd.update(in), 150.0 * 0.01);
  // A ramp of theta_m settles to -Kv * rate (Tustin keeps the filter's DC gain).
  pd.reset();
  const double rate = 0.3;
  double out = 0.0;
  for (int k = 0; k < 200; ++k) {
    PositionControllerInput r;
    r.theta_m = rate * k * kT;
    out = pd.update(r);
  }
  EXPECT_NEAR(out, -4.8 * rate, 1e-9);
  // A clone carries the state.
  auto copy = pd.clone();
  PositionControllerInput r;
  r.theta_m = rate * 200 * kT;
  EXPECT_DOUBLE_EQ(copy->update(r), pd.update(r));
  EXPECT_EQ(copy->name(), "pd");
}

TEST(PdController, RejectsBadGains) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expect_named = [](const PdGains& g, double T, const std::string& name) {
    try {
      PdController c(g, T);
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  expect_named({-1.0, 4.8, 1e-3}, kT, "Kp");
  expect_named({150.0, nan, 1e-3}, kT, "Kv");
  expect_named({150.0, 4.8, 0.0}, kT, "tau_v");
  expect_named({150.0, 4.8, 1e-3}, 0.0, "sample_time");
  // Non-finite measurements produce no torque and leave the state alone.
  PdController a(PdGains{}, kT), b(PdGains{}, kT);
  PositionControllerInput in;
  in.theta_m = 0.1;
  a.update(in);
  b.update(in);
  PositionControllerInput bad = in;
  bad.theta_m = nan;
  EXPECT_EQ(a.update(bad), 0.0);
  in.theta_m = 0.2;
  EXPECT_EQ(a.update(in), b.update(in));
}

TEST(StateSpaceController, PaperHinfControllerDiscretizesAndRuns) {
  StateSpaceControllerSpec spec;
  spec.name = "hinf";
  spec.system = hinfEq5();
  StateSpaceController K(spec, kT);
  EXPECT_EQ(K.name(), "hinf");
  const StateSpace& d = K.discreteSystem();
  ASSERT_TRUE(d.isDiscrete());
  EXPECT_DOUBLE_EQ(d.sample_time, kT);
  EXPECT_LT(spectralRadius(d.A), 1.0);  // eq. (5) is a stable controller, so is its Tustin image
  // Constant inputs settle to the continuous DC gain D - C A^-1 B, computed by hand here.
  const StateSpace c = hinfEq5();
  const Eigen::Vector3d u(0.01, -0.02, 0.5);
  const double dc = ((c.D - c.C * c.A.inverse() * c.B) * u)(0);
  PositionControllerInput in;
  in.tracking_error = u(0);
  in.theta_m = u(1);
  in.torque_measured = u(2);
  double y = 0.0;
  for (int k = 0; k < 3000; ++k) y = K.update(in);  // slowest pole ~ 20 rad/s: 3 s is 60 time constants
  EXPECT_NEAR(y, dc, 1e-9 * std::abs(dc) + 1e-12);
  EXPECT_GT(std::abs(dc), 1e-3);
  // seed() starts on that equilibrium directly.
  StateSpaceController seeded(spec, kT);
  seeded.seed(in);
  EXPECT_NEAR(seeded.update(in), dc, 1e-9 * std::abs(dc));
  // Scaling: output_scale * K(input_scale .* u).
  StateSpaceControllerSpec scaled = spec;
  scaled.input_scale = Eigen::Vector3d(2.0, 0.5, -1.0);
  scaled.output_scale = 3.0;
  StateSpaceController Ks(scaled, kT), Kref(spec, kT);
  PositionControllerInput ref_in;
  ref_in.tracking_error = 2.0 * u(0);
  ref_in.theta_m = 0.5 * u(1);
  ref_in.torque_measured = -u(2);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(Ks.update(in), 3.0 * Kref.update(ref_in), 1e-9);
  // Prewarp reaches the discrete system.
  StateSpaceControllerSpec warped = spec;
  warped.prewarp_rad_s = 120.0;
  StateSpaceController Kw(warped, kT);
  EXPECT_LT((Kw.discreteSystem().frequencyResponse(120.0) - c.frequencyResponse(120.0)).norm(),
            1e-10 * c.frequencyResponse(120.0).norm());
}

TEST(StateSpaceController, AcceptsMatchingDiscreteSystemOnly) {
  StateSpaceControllerSpec spec;
  spec.system = discretizeTustin(hinfEq5(), kT);
  EXPECT_NO_THROW(StateSpaceController(spec, kT));
  EXPECT_NO_THROW(StateSpaceController(spec, kT * (1.0 + 1e-12)));
  EXPECT_THROW(StateSpaceController(spec, 2e-3), std::invalid_argument);
  StateSpaceControllerSpec two_inputs;
  two_inputs.system = hinfEq5();
  two_inputs.system.B.conservativeResize(2, 2);
  two_inputs.system.D.conservativeResize(1, 2);
  EXPECT_THROW(StateSpaceController(two_inputs, kT), std::invalid_argument);
  StateSpaceControllerSpec nan_entry;
  nan_entry.system = hinfEq5();
  nan_entry.system.A(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(StateSpaceController(nan_entry, kT), std::invalid_argument);
  StateSpaceControllerSpec ok;
  ok.system = hinfEq5();
  EXPECT_THROW(StateSpaceController(ok, 0.0), std::invalid_argument);
  EXPECT_THROW(StateSpaceController(ok, -kT), std::invalid_argument);
}

TEST(StateSpaceController, SeedFallsBackToResetWithAnIntegrator) {
  StateSpaceControllerSpec spec;  // C_m = integral of the error
  spec.system = StateSpace(Eigen::MatrixXd::Zero(1, 1), (Eigen::MatrixXd(1, 3) << 1, 0, 0).finished(),
                           Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 3));
  StateSpaceController K(spec, kT);
  PositionControllerInput in;
  in.tracking_error = 1.0;
  for (int k = 0; k < 10; ++k) K.update(in);
  K.seed(in);
  // Tustin integrator from rest: y[0] = (T/2) u.
  EXPECT_NEAR(K.update(in), kT / 2.0, 1e-15);
}

TEST(TorqueLimit, ClampsAndMapsNanToZero) {
  const TorqueLimit lim(20.0);
  bool sat = true;
  EXPECT_EQ(lim.apply(5.0, &sat), 5.0);
  EXPECT_FALSE(sat);
  EXPECT_EQ(lim.apply(-20.0, &sat), -20.0);
  EXPECT_FALSE(sat);
  EXPECT_EQ(lim.apply(25.0, &sat), 20.0);
  EXPECT_TRUE(sat);
  EXPECT_EQ(lim.apply(-1e9, &sat), -20.0);
  EXPECT_TRUE(sat);
  EXPECT_EQ(lim.apply(std::numeric_limits<double>::infinity(), &sat), 20.0);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(lim.apply(std::numeric_limits<double>::quiet_NaN(), &sat), 0.0);
  EXPECT_TRUE(sat);
  EXPECT_EQ(lim.apply(3.0), 3.0);  // the flag is optional
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(TorqueLimit{bad}, std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace active_yoke
