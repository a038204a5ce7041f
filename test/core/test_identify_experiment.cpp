// The identify node's state machine (core/identify/experiment.h, issue 19) driven sample by sample on the core
// simulator, as the node drives it from hw/state: the whole schedule (enable, rest, free yoke, the fixture
// mounted where the yoke stands, blocked yoke, ring-down, ramp) finds the issue's truth within its tolerance,
// and every stop condition zeroes the torque from its sample on with a reason that names it.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "active_yoke/core/identify/experiment.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace ay = active_yoke;

namespace {

ay::PlantSimConfig issueTruth(std::uint64_t seed) {
  ay::PlantSimConfig c;
  c.plant.k = 650.0;
  c.plant.f = 3.1;
  c.plant.Jm = 0.19;
  c.plant.Jy = 0.036;
  c.command_delay = 1;
  c.motor_kt = 0.1;
  c.true_motor_kt = 0.104;
  c.coulomb_friction = 0.15;
  c.sensors.seed = seed;
  c.sensors.theta_y = {0.0, 2.0e-4, 1.0e-4};
  c.sensors.theta_m = {0.0, 0.0, 9.6e-7};
  c.sensors.torque = {0.05, 0.01, 0.005};
  return c;
}

ay::IdentifySample sampleOf(const ay::PlantMeasurement& m, bool enabled) {
  ay::IdentifySample s;
  s.cycle = m.cycle;
  s.theta_y = m.theta_y;
  s.theta_m = m.theta_m;
  s.omega_y = m.omega_y;
  s.omega_m = m.omega_m;
  s.torque_measured = m.torque_measured;
  s.drive_enabled = enabled;
  return s;
}

struct DriveResult {
  std::uint64_t samples = 0;        // steps taken
  std::uint64_t fixture_cycle = 0;  // when the fixture was mounted
  double torque_after_stop = 0.0;   // the largest |torque| returned once finished
};

// Drives the experiment on `plant` until it finishes (or max_samples); `tamper` may change a sample first.
DriveResult drive(ay::IdentifyExperiment& e, ay::YokePlantSim& plant, std::uint64_t max_samples,
          const std::function<void(std::uint64_t, ay::IdentifySample&)>& tamper = {},
          std::uint64_t enable_at = 3) {
  DriveResult r;
  for (std::uint64_t k = 0; k < max_samples; ++k) {
    ay::IdentifySample s = sampleOf(plant.measure(), k >= enable_at);
    if (tamper) tamper(k, s);
    const bool was_finished = e.finished();
    const double u = e.step(s);
    if (was_finished || e.finished()) r.torque_after_stop = std::max(r.torque_after_stop, std::abs(u));
    if (e.fixtureRequested() && r.fixture_cycle == 0) {
      r.fixture_cycle = k;
      plant.setFixture(1e7, 2.0 * std::sqrt(1e7 * plant.config().plant.Jy));
      e.fixtureMounted();
    }
    plant.command(u);
    plant.advance();
    ++r.samples;
    if (e.finished()) break;
  }
  return r;
}

ay::IdentExperimentSpec shortSpec(std::uint64_t seed) {
  ay::IdentExperimentSpec spec;
  spec.multisine.seed = 1000 * seed;
  return spec;
}

}  // namespace

TEST(IdentifyExperiment, TheWholeScheduleOnTheSimulatorFindsTheIssuesTruth) {
  for (std::uint64_t seed : {1u, 2u}) {
    ay::YokePlantSim plant(issueTruth(seed), ay::PilotModel{});
    ay::IdentifyExperiment e(shortSpec(seed), ay::IdentifyScheduleOptions{});
    const DriveResult r = drive(e, plant, 200000);
    ASSERT_EQ(e.phase(), ay::IdentifyPhase::kDone) << e.stopReason();
    // The schedule is what samplesPlanned says, counted from the enable (3 samples of waiting before it).
    EXPECT_EQ(e.samplesRun(), e.samplesPlanned());
    EXPECT_EQ(r.samples, e.samplesPlanned() + 3);
    EXPECT_GT(r.fixture_cycle, 30000u);  // after the free yoke's 10 x 3 s
    ASSERT_EQ(e.recordings().size(), 2u);
    EXPECT_EQ(e.recordings()[0].setup, ay::IdentSetup::kFree);
    EXPECT_EQ(e.recordings()[1].setup, ay::IdentSetup::kBlocked);
    ay::IdentificationOptions o;
    o.configured_motor_kt = 0.1;
    const ay::IdentifiedPlant p = ay::identifyPlant(e.recordings(), ay::TwoMassParams{}, o);
    EXPECT_NEAR(p.k.value, 650.0, 0.03 * 650.0) << "seed " << seed;
    EXPECT_NEAR(p.Jm.value, 0.19, 0.03 * 0.19) << "seed " << seed;
    EXPECT_NEAR(p.Jy.value, 0.036, 0.03 * 0.036) << "seed " << seed;
    EXPECT_NEAR(p.f.value, 3.1, 0.10 * 3.1) << "seed " << seed;
    EXPECT_NEAR(p.motor_kt.value, 0.104, 0.02 * 0.104) << "seed " << seed;
    EXPECT_NEAR(p.coulomb_friction.value, 0.15, 0.03) << "seed " << seed;
    EXPECT_NEAR(p.torque_offset.value, 0.05, 0.01) << "seed " << seed;
    // The fixture is mounted where the yoke stood: the blocked yoke then stays there.
    const auto& theta_y_free_end = e.recordings()[0].realizations.back().y[0].back();
    EXPECT_LT(std::abs(theta_y_free_end), 0.05);
  }
}

TEST(IdentifyExperiment, TheHandOnTheYokeAtTheStartStopsItBeforeAnyExcitation) {
  // The pilot pushes 2 N.m from 50 ms on: against the hold, C_mes shows it within the rest.
  ay::PilotModel pilot;
  pilot.impedance = ay::PilotImpedanceProfile(ay::PilotImpedance{0.01, 2.0, 0.0}, {});
  ay::TorqueComponent push;
  push.shape = ay::TorqueShape::kStep;
  push.t_start = 0.05;
  push.amplitude = 2.0;
  pilot.torque = ay::PilotTorqueProfile({push});
  ay::YokePlantSim plant(issueTruth(1), pilot);
  ay::IdentifyExperiment e(shortSpec(1), ay::IdentifyScheduleOptions{});
  const DriveResult r = drive(e, plant, 5000);
  ASSERT_TRUE(e.stopped());
  EXPECT_NE(e.stopReason().find("hand is on the yoke"), std::string::npos) << e.stopReason();
  EXPECT_NE(e.stopReason().find("rest"), std::string::npos) << e.stopReason();
  EXPECT_LT(r.samples, 300u);  // within the 0.2 s rest
  EXPECT_EQ(r.torque_after_stop, 0.0);
  EXPECT_TRUE(e.recordings()[0].realizations[0].u.empty());  // no excitation sample was sent
}

TEST(IdentifyExperiment, ATripATravelLimitASpeedLimitTheOperatorOrAFaultStopsItAtOnce) {
  struct Case {
    const char* name;
    std::function<void(std::uint64_t, ay::IdentifySample&)> tamper;
    std::function<void(ay::IdentifyExperiment&, std::uint64_t)> act;
    const char* reason;
  };
  const std::uint64_t at = 2000;  // inside the free yoke's first realization
  const Case cases[] = {
      {"trip", [&](std::uint64_t k, ay::IdentifySample& s) { if (k >= at) s.drive_enabled = false; }, {},
       "the drive left the enabled state"},
      {"fault", [&](std::uint64_t k, ay::IdentifySample& s) { if (k >= at) { s.fault = true; s.fault_text = "the monitor tripped: peak current"; } }, {},
       "the monitor tripped: peak current"},
      {"travel", [&](std::uint64_t k, ay::IdentifySample& s) { if (k >= at) s.theta_y = 1.7; }, {}, "|theta_y| = 1.7 rad exceeds 1.6 rad"},
      {"speed", [&](std::uint64_t k, ay::IdentifySample& s) { if (k >= at) s.omega_m = -12.0; }, {}, "|omega_m| = -12 rad/s exceeds 10 rad/s"},
      {"nan", [&](std::uint64_t k, ay::IdentifySample& s) { if (k >= at) s.torque_measured = std::nan(""); }, {}, "non-finite"},
      {"operator", {}, [&](ay::IdentifyExperiment& e, std::uint64_t k) { if (k == at) e.stop("operator stop (Ctrl-C)"); },
       "operator stop (Ctrl-C)"},
  };
  for (const Case& c : cases) {
    ay::YokePlantSim plant(issueTruth(1), ay::PilotModel{});
    ay::IdentifyExperiment e(shortSpec(1), ay::IdentifyScheduleOptions{});
    std::uint64_t k = 0;
    double after = 0.0, before = 0.0;
    for (; k < 10000 && !e.finished(); ++k) {
      if (c.act) c.act(e, k);
      ay::IdentifySample s = sampleOf(plant.measure(), k >= 3);
      if (c.tamper) c.tamper(k, s);
      const double u = e.step(s);
      (k < at ? before : after) = std::max(k < at ? before : after, std::abs(u));
      plant.command(u);
      plant.advance();
    }
    ASSERT_TRUE(e.stopped()) << c.name;
    EXPECT_EQ(k, at + 1) << c.name << ": stopped at the sample that showed it";
    EXPECT_EQ(after, 0.0) << c.name;
    EXPECT_GT(before, 1.0) << c.name << ": the excitation was running";
    EXPECT_NE(e.stopReason().find(c.reason), std::string::npos) << c.name << ": " << e.stopReason();
    EXPECT_NE(e.stopReason().find("free yoke"), std::string::npos) << c.name << ": " << e.stopReason();
    EXPECT_EQ(e.step(sampleOf(plant.measure(), true)), 0.0) << c.name << ": stays stopped";
  }
}

TEST(IdentifyExperiment, ADriveNeverEnabledTimesOutAndABadSpecIsRefused) {
  ay::YokePlantSim plant(issueTruth(1), ay::PilotModel{});
  ay::IdentifyScheduleOptions o;
  o.enable_timeout = 0.1;
  ay::IdentifyExperiment e(shortSpec(1), o);
  const DriveResult r = drive(e, plant, 1000, {}, /*enable_at=*/100000);
  ASSERT_TRUE(e.stopped());
  EXPECT_NE(e.stopReason().find("not enabled within 0.1 s"), std::string::npos) << e.stopReason();
  EXPECT_EQ(r.samples, 101u);  // the 101st sample without an enable is past 0.1 s
  ay::IdentExperimentSpec bad = shortSpec(1);
  bad.multisine.peak = 30.0;  // its RMS would exceed the continuous-current torque
  EXPECT_THROW(ay::IdentifyExperiment(bad, ay::IdentifyScheduleOptions{}), std::invalid_argument);
  ay::IdentifyScheduleOptions none;
  none.free_setup = none.blocked_setup = false;
  EXPECT_THROW(ay::IdentifyExperiment(shortSpec(1), none), std::invalid_argument);
}
