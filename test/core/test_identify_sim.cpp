// The identification on the simulator (issue 19): the sim-only truths of YokePlantSim against closed forms
// (Coulomb deceleration, the true torque constant's static deflection, the fixture), then the whole procedure
// (free + blocked experiments, FRFs, two-mass fit, ramp) on a plant that differs from the configured one, with
// the scenario's sensor noise and quantization and the one-sample command delay: the issue's accuracy (k, Jm,
// Jy within 3 %, f within 10 %, torque constant within 2 %) and 95 % intervals holding the truth in >= 9 of 10
// seeds, for several truths.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/identify/identification.h"
#include "active_yoke/core/identify/sim_experiment.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace ay = active_yoke;

namespace {

struct Truth {
  double k, f, Jm, Jy, coulomb, offset, kt;
};

// The bench-like sensors of the shipped scenarios (fig15_pilot_session.yaml), with the truth's offset.
ay::PlantSimConfig simulated(const Truth& t, std::uint64_t seed) {
  ay::PlantSimConfig c;
  c.plant.k = t.k;
  c.plant.f = t.f;
  c.plant.Jm = t.Jm;
  c.plant.Jy = t.Jy;
  c.command_delay = 1;
  c.motor_kt = 0.1;  // what the drive is configured with
  c.true_motor_kt = t.kt;
  c.coulomb_friction = t.coulomb;
  c.sensors.seed = seed;
  c.sensors.theta_y = {0.0, 2.0e-4, 1.0e-4};
  c.sensors.theta_m = {0.0, 0.0, 9.6e-7};
  c.sensors.torque = {t.offset, 0.01, 0.005};
  return c;
}

ay::IdentifiedPlant identify(const Truth& t, std::uint64_t seed) {
  ay::IdentExperimentSpec spec;
  spec.multisine.seed = 1000 * seed;
  const ay::PlantSimConfig truth = simulated(t, seed);
  std::vector<ay::SetupRecording> recs;
  recs.push_back(ay::runSimExperiment(truth, ay::IdentSetup::kFree, spec));
  recs.push_back(ay::runSimExperiment(ay::withBlockedFixture(truth), ay::IdentSetup::kBlocked, spec));
  ay::IdentificationOptions o;
  o.configured_motor_kt = 0.1;
  return ay::identifyPlant(recs, ay::TwoMassParams{}, o);  // starts from the shipped plant (k 800, Jy 0.03, ...)
}

bool inside(const ay::Estimate& e, double truth) { return e.low <= truth && truth <= e.high; }

}  // namespace

TEST(SimTruths, CoulombFrictionDeceleratesTheSpinningYokeAtFcOverTheTotalInertia) {
  ay::PlantSimConfig c;
  c.coulomb_friction = 0.15;
  ay::YokePlantSim sim(c, ay::PilotModel{});
  sim.setState(Eigen::Vector4d(0.0, 0.0, 1.0, 1.0));
  const double J = c.plant.Jm + c.plant.Jy;
  for (int i = 0; i < 100; ++i) sim.advance();
  // Momentum (Jm w_m + Jy w_y) falls by Fc t, the inner spring and damper being internal forces.
  const double momentum = c.plant.Jm * sim.state()(3) + c.plant.Jy * sim.state()(2);
  EXPECT_NEAR(momentum, J * 1.0 - 0.15 * 0.1, 1e-6);
}

TEST(SimTruths, TheTrueTorqueConstantScalesTheAppliedTorqueAndTheFixtureHoldsTheYoke) {
  ay::PlantSimConfig c;
  c.true_motor_kt = 0.104;
  c = ay::withBlockedFixture(c);
  ay::YokePlantSim sim(c, ay::PilotModel{});
  for (int i = 0; i < 5000; ++i) {
    sim.command(5.0);
    sim.advance();
  }
  // Static: k (theta_m - theta_y) = 5 N.m x 1.04; the fixture holds theta_y within 5.2 / 1e7 rad.
  EXPECT_NEAR(sim.state()(1), 5.0 * 1.04 / c.plant.k, 1e-6);
  EXPECT_LT(std::abs(sim.state()(0)), 1e-6);
  EXPECT_NEAR(sim.measure().motor_current, 5.0 / (100 * 0.1), 1e-12);  // the drive's current uses its kt
}

TEST(SimTruths, BadSimOnlyValuesAreRefusedNamingTheField) {
  ay::PlantSimConfig c;
  c.coulomb_friction = -1.0;
  try {
    ay::YokePlantSim sim(c, ay::PilotModel{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coulomb_friction = -1"), std::string::npos);
  }
}

TEST(SimExperiment, IsDeterministicAndStopsAtTheTravelLimit) {
  const Truth t{650, 3.1, 0.19, 0.036, 0.15, 0.05, 0.104};
  ay::IdentExperimentSpec spec;
  spec.realizations = 2;
  spec.periods = 2;
  const auto a = ay::runSimExperiment(simulated(t, 3), ay::IdentSetup::kFree, spec);
  const auto b = ay::runSimExperiment(simulated(t, 3), ay::IdentSetup::kFree, spec);
  EXPECT_EQ(a.realizations[1].y[0], b.realizations[1].y[0]);
  spec.hold_kp = 0.0;
  spec.theta_max = 0.01;
  try {
    ay::runSimExperiment(simulated(t, 3), ay::IdentSetup::kFree, spec);
    FAIL() << "no stop";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("|theta_y|"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ay::runSimExperiment(simulated(t, 3), ay::IdentSetup::kBlocked, spec), std::invalid_argument);
}

class IdentifyTruth : public ::testing::TestWithParam<Truth> {};

TEST_P(IdentifyTruth, FindsThePlantWithinTheIssuesToleranceAndItsIntervalsHoldTheTruth) {
  const Truth t = GetParam();
  const int seeds = 10;
  int in_k = 0, in_f = 0, in_Jm = 0, in_Jy = 0, in_kt = 0, in_fc = 0, in_off = 0;
  for (int s = 1; s <= seeds; ++s) {
    const ay::IdentifiedPlant p = identify(t, static_cast<std::uint64_t>(s));
    EXPECT_TRUE(p.dynamic.converged) << p.dynamic.report;
    EXPECT_NEAR(p.k.value, t.k, 0.03 * t.k) << "seed " << s;
    EXPECT_NEAR(p.Jm.value, t.Jm, 0.03 * t.Jm) << "seed " << s;
    EXPECT_NEAR(p.Jy.value, t.Jy, 0.03 * t.Jy) << "seed " << s;
    EXPECT_NEAR(p.f.value, t.f, 0.10 * t.f) << "seed " << s;
    EXPECT_NEAR(p.motor_kt.value, t.kt, 0.02 * t.kt) << "seed " << s;
    EXPECT_NEAR(p.coulomb_friction.value, t.coulomb, 0.03) << "seed " << s;
    EXPECT_NEAR(p.torque_offset.value, t.offset, 0.01) << "seed " << s;
    auto z = [](const ay::Estimate& e, double truth) { return (e.value - truth) / (0.5 * (e.high - e.low) / 1.96); };
    std::printf("seed %d z: k %.2f f %.2f Jm %.2f Jy %.2f kt %.2f Fc %.2f off %.2f\n", s, z(p.k, t.k), z(p.f, t.f),
                z(p.Jm, t.Jm), z(p.Jy, t.Jy), z(p.motor_kt, t.kt), z(p.coulomb_friction, t.coulomb),
                z(p.torque_offset, t.offset));
    in_k += inside(p.k, t.k);
    in_f += inside(p.f, t.f);
    in_Jm += inside(p.Jm, t.Jm);
    in_Jy += inside(p.Jy, t.Jy);
    in_kt += inside(p.motor_kt, t.kt);
    in_fc += inside(p.coulomb_friction, t.coulomb);
    in_off += inside(p.torque_offset, t.offset);
    if (s == 1) {
      for (const ay::SetupResult& sr : p.setups) {
        // The free yoke's positions: Coulomb friction's part uncorrelated with the excitation moves the free yoke at
        // low frequency, which no linear model predicts (67-89 % with Fc 0.1-0.25 N.m, 99 % without); the torque
        // and the blocked channels > 90 %.
        for (std::size_t c = 0; c < sr.fit_percent.size(); ++c) {
          const bool free_position = sr.setup == ay::IdentSetup::kFree && sr.outputs[c] != ay::IdentOutput::kTorque;
          EXPECT_GT(sr.fit_percent[c], free_position ? 60.0 : 90.0) << "channel " << c;
        }
      }
      std::printf("k %.1f [%.1f %.1f] f %.3f [%.3f %.3f] Jm %.4f [%.4f %.4f] Jy %.5f [%.5f %.5f] kt %.4f [%.4f %.4f] "
                  "Fc %.3f off %.3f chi2r %.2f\n",
                  p.k.value, p.k.low, p.k.high, p.f.value, p.f.low, p.f.high, p.Jm.value, p.Jm.low, p.Jm.high,
                  p.Jy.value, p.Jy.low, p.Jy.high, p.motor_kt.value, p.motor_kt.low, p.motor_kt.high,
                  p.coulomb_friction.value, p.torque_offset.value, p.dynamic.reduced_chi2);
      for (const ay::SetupResult& sr : p.setups) {
        for (std::size_t c = 0; c < sr.fit_percent.size(); ++c) std::printf("fit %.1f %% ", sr.fit_percent[c]);
      }
      std::printf("\n");
    }
  }
  EXPECT_GE(in_k, 9);
  EXPECT_GE(in_f, 9);
  EXPECT_GE(in_Jm, 9);
  EXPECT_GE(in_Jy, 9);
  EXPECT_GE(in_kt, 9);
  EXPECT_GE(in_fc, 9);
  EXPECT_GE(in_off, 9);
  std::printf("inside: k %d f %d Jm %d Jy %d kt %d Fc %d offset %d of %d\n", in_k, in_f, in_Jm, in_Jy, in_kt, in_fc, in_off, seeds);
}

// The issue's example, a stiffer lighter yoke, and the shipped plant with a weaker torque constant.
INSTANTIATE_TEST_SUITE_P(Truths, IdentifyTruth,
                         ::testing::Values(Truth{650, 3.1, 0.19, 0.036, 0.15, 0.05, 0.104}, Truth{650, 3.1, 0.19, 0.036, 0.0, 0.05, 0.104},
                                           Truth{1000, 2.0, 0.14, 0.025, 0.10, -0.08, 0.098},
                                           Truth{800, 2.5, 0.16, 0.03, 0.25, 0.0, 0.095}));
