// yoke_feel_test on the core simulator: every shipped profile passes its Part 60 style tests; a wrong bench
// (a torque sensor reading 30 % high, or yoke compensation off) fails the tests it should; the tool's JSON
// carries the interface other checks rely on (tests[] with name, measured, reference, tolerance, unit, pass).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/feel_profile_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "../../src/tools/yoke_feel_test.h"

namespace active_yoke {
namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

feel_test::BenchOptions options(const std::string& profile) {
  feel_test::BenchOptions o;
  o.yoke = loadYokeConfig(kRoot + "/config/yoke.yaml");
  o.controller = loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  o.profile = loadFeelProfile(resolveFeelProfile(profile, kRoot));
  return o;
}

const feel_test::TestItem* find(const feel_test::Report& r, const std::string& name) {
  for (const auto& t : r.tests)
    if (t.name == name) return &t;
  return nullptr;
}

TEST(FeelTest, EveryShippedProfilePasses) {
  for (const std::string& n : shippedFeelProfiles(kRoot)) {
    const feel_test::Report r = feel_test::run(options(n));
    EXPECT_TRUE(r.pass) << n;
    EXPECT_FALSE(r.diverged) << n;
    for (const auto& t : r.tests) EXPECT_TRUE(t.pass) << n << ": " << t.name << " " << t.measured << " vs " << t.reference;
    // Every gradient segment inside the swept travel is measured, and the free response has its periods.
    EXPECT_TRUE(find(r, "static.gradient_positive[0]")) << n;
    EXPECT_TRUE(find(r, "static.gradient_negative[0]")) << n;
    EXPECT_TRUE(find(r, "static.breakout_positive")) << n;
    EXPECT_TRUE(find(r, "dynamic_positive.P0")) << n;
    EXPECT_TRUE(find(r, "trim_rate_up")) << n;
    EXPECT_TRUE(find(r, "sweep_moderate.peak_force_positive")) << n;
    EXPECT_TRUE(find(r, "sweep_rapid.peak_force_negative")) << n;
  }
}

TEST(FeelTest, TheGradientOfTheLinearProfileIsItsKa) {
  // Independent of the reference simulation: the profile's own number, and the servo's finite stiffness
  // (PD, Kp = 150 N.m/rad in series) is the only bias: K_meas ~ 1 / (1/Ka + 1/Kp).
  const feel_test::Report r = feel_test::run(options("paper_linear"));
  const auto* g = find(r, "static.gradient_positive[0]");
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->measured, 1.0 / (1.0 + 1.0 / 150.0), 0.01);
}

TEST(FeelTest, ATorqueSensorReading30PercentHighFailsTheGradients) {
  feel_test::BenchOptions o = options("light_aircraft_pitch");
  o.torque_sensor_gain = 1.3;
  const feel_test::Report r = feel_test::run(o);
  EXPECT_FALSE(r.pass);
  int gradients = 0;
  for (const auto& t : r.tests) {
    if (t.name.find("static.gradient_") != 0) continue;
    ++gradients;
    EXPECT_FALSE(t.pass) << t.name;
    EXPECT_NEAR(t.measured / t.reference, 0.96 / 1.3, 0.03) << t.name;  // the sensor's 1/1.3 on the bench's 0.96
  }
  EXPECT_EQ(gradients, 4);
  EXPECT_TRUE(find(r, "trim_rate_up")->pass);  // the free yoke's trim following does not involve the sensor's scale
}

TEST(FeelTest, CompensationOffFailsTheDynamicTestsOnly) {
  feel_test::BenchOptions o = options("light_aircraft_pitch");
  o.compensation = 0;  // the pilot feels Ja + Jy = 0.18 kg.m^2 instead of 0.15
  const feel_test::Report r = feel_test::run(o);
  EXPECT_FALSE(r.pass);
  EXPECT_FALSE(find(r, "dynamic_positive.P0")->pass);
  EXPECT_GT(find(r, "dynamic_positive.P0")->measured, find(r, "dynamic_positive.P0")->reference);
  for (const auto& t : r.tests)
    if (t.name.find("static.") == 0) {
      EXPECT_TRUE(t.pass) << t.name;
    }
}

TEST(FeelTest, TheToolWritesTheJsonInterface) {
  const std::string out = std::string(::testing::TempDir()) + "feel_test_light.json";
  const std::string cmd = std::string(YOKE_FEEL_TEST_BIN) + " --profile " + kRoot +
                          "/config/profiles/light_aircraft_pitch.yaml --json " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream f(out);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j.at("pass"), true);
  ASSERT_GT(j.at("tests").size(), 10u);
  for (const auto& t : j.at("tests")) {
    for (const char* k : {"name", "measured", "reference", "tolerance", "unit", "pass"}) EXPECT_TRUE(t.contains(k)) << k;
  }
  // A wrong bench exits 1 and says so.
  const std::string bad = std::string(YOKE_FEEL_TEST_BIN) + " --profile light_aircraft_pitch --torque-sensor-gain 1.3 --json " +
                          out + " > /dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
  std::remove(out.c_str());
}

// The suite's path (launch/feel_test.launch): the plan flown as one session from the scenario file the tool writes
// (the rig as the pilot model, as the sim backend reads it), recorded and analysed by analyseRecording, gives what
// the core bench gives test by test from rest: the concatenation, the scenario's pilot model and the analysis of
// a recording are checked against run(), an independent path (its own rig, its own runs).
TEST(FeelTest, TheSuitesScenarioAndRecordingGiveTheCoreReport) {
  const feel_test::BenchOptions o = options("light_aircraft_pitch");
  const feel_test::Plan plan = feel_test::makePlan(o);
  const std::string dir = ::testing::TempDir();
  feel_test::writeScenario(plan, "feel_test_light", kRoot + "/config/controllers/pd.yaml", dir + "/feel_test.yaml");
  const feel_test::Recording rec = feel_test::flyScenarioOnCore(o, plan, dir + "/feel_test.yaml");
  ASSERT_NEAR(rec.t.back(), plan.end(), 2e-3);
  const feel_test::Report suite = feel_test::analyseRecording(o.profile, plan, rec, feel_test::ForceSource::kRig);
  const feel_test::Report core = feel_test::run(o);
  EXPECT_TRUE(suite.pass);
  ASSERT_EQ(suite.tests.size(), core.tests.size());
  for (std::size_t i = 0; i < core.tests.size(); ++i) {
    EXPECT_EQ(suite.tests[i].name, core.tests[i].name);
    EXPECT_DOUBLE_EQ(suite.tests[i].reference, core.tests[i].reference) << core.tests[i].name;
    // Each segment starts where the last left the yoke (at rest within the breakout and friction, not exactly 0).
    EXPECT_NEAR(suite.tests[i].measured, core.tests[i].measured, 0.25 * core.tests[i].tolerance) << core.tests[i].name;
  }
  // The force from the torque sensor instead of the rig (a live yoke moved by a person): the statics agree with the
  // rig's (the sensor reads the pilot's torque less the yoke's inertia reaction, nil when quasi-static).
  const feel_test::Report sensor = feel_test::analyseRecording(o.profile, plan, rec, feel_test::ForceSource::kSensor);
  for (const auto& t : sensor.tests)
    if (t.name.find("static.gradient") == 0) {
      EXPECT_TRUE(t.pass) << t.name << " " << t.measured;
    }
}

TEST(FeelTest, CompensationOffFailsTheDynamicTestsThroughTheSuitesPath) {
  feel_test::BenchOptions o = options("light_aircraft_pitch");
  const feel_test::Plan plan = feel_test::makePlan(o, {"static", "release_positive"});
  const std::string path = std::string(::testing::TempDir()) + "/feel_test_plan.yaml";
  feel_test::writeScenario(plan, "feel_test_light", kRoot + "/config/controllers/pd.yaml", path);
  o.compensation = 0;  // the pilot feels Ja + Jy = 0.18 kg.m^2 instead of 0.15
  const feel_test::Report r = feel_test::analyseRecording(o.profile, plan, feel_test::flyScenarioOnCore(o, plan, path),
                                                          feel_test::ForceSource::kRig);
  EXPECT_FALSE(r.pass);
  ASSERT_TRUE(find(r, "dynamic_positive.P0"));
  EXPECT_FALSE(find(r, "dynamic_positive.P0")->pass);
  EXPECT_GT(find(r, "dynamic_positive.P0")->measured, find(r, "dynamic_positive.P0")->reference);
  for (const auto& t : r.tests)
    if (t.name.find("static.") == 0) {
      EXPECT_TRUE(t.pass) << t.name;
    }
}

// The pair joined by the coupling's spring (coupling:=spring, the rig on the pilot's yoke, the copilot's hands off),
// flown on the core simulator (two yokes, core/coupling's spring law with the node's one-cycle delay): the pilot's
// yoke passes every test against the pair's references (the ideal pair under the rig; the gradients of the derived
// static force, core/feel/coupled_feel_reference.h); against the single yoke's, its gradients fail, high (he
// feels both feels, the copilot's in series with the spring).
TEST(FeelTest, TheSpringCoupledPairPassesAgainstThePairsReference) {
  feel_test::BenchOptions o = options("transport_pitch");
  const double Kc = 20.0, Dc = 1.0;  // the coupling node's defaults
  o.spring_stiffness = Kc;
  const feel_test::Plan plan = feel_test::makePlan(o, {"static", "release_positive"});
  const std::string path = std::string(::testing::TempDir()) + "/feel_test_spring.yaml";
  feel_test::writeScenario(plan, "feel_test_transport", kRoot + "/config/controllers/pd.yaml", path);
  const auto recs = feel_test::flySpringPairOnCore(o, plan, path, Kc, Dc);
  ASSERT_NEAR(recs[0].t.back(), plan.end(), 2e-3);
  const feel_test::SpringReference spring{Kc, Dc};
  const feel_test::Report pair =
      feel_test::analyseRecording(o.profile, plan, recs[0], feel_test::ForceSource::kRig, nullptr, 0.0, &spring);
  for (const auto& t : pair.tests)
    std::printf("spring pair %s: %.4g against %.4g +- %.3g %s %s\n", t.name.c_str(), t.measured, t.reference, t.tolerance,
                t.unit.c_str(), t.pass ? "PASS" : "FAIL");
  EXPECT_TRUE(pair.pass);
  const feel_test::Report single = feel_test::analyseRecording(o.profile, plan, recs[0], feel_test::ForceSource::kRig);
  int gradients = 0;
  for (const auto& t : single.tests)
    if (t.name.find("static.gradient") == 0) {
      ++gradients;
      EXPECT_FALSE(t.pass) << t.name << " " << t.measured << " against the single yoke's " << t.reference;
      EXPECT_GT(t.measured, 1.3 * t.reference) << t.name;
    }
  EXPECT_EQ(gradients, 4);
  // The copilot's yoke is pulled along, short of the pilot's.
  double peak1 = 0.0, peak2 = 0.0;
  for (std::size_t i = 0; i < recs[0].t.size(); ++i) {
    peak1 = std::max(peak1, recs[0].theta[i]);
    peak2 = std::max(peak2, recs[1].theta[i]);
  }
  EXPECT_GT(peak2, 0.3 * peak1);
  EXPECT_LT(peak2, 0.9 * peak1);
}

TEST(FeelTest, AStifferTrueTorqueSensorIsNoWrongBench) {
  // The scenario's true_plant.k 1.3 x the configured k: the sim's torque sensor reads the torque through it, not
  // its twist times the configured k, so the reading and every gradient stay as on the right bench (within 2 %);
  // a sensor reading wrong is --torque-sensor-gain's wrong bench (ATorqueSensorReading30PercentHighFailsTheGradients).
  const feel_test::BenchOptions o = options("light_aircraft_pitch");
  const feel_test::Plan plan = feel_test::makePlan(o, {"static"});
  const std::string dir = ::testing::TempDir();
  feel_test::writeScenario(plan, "right", kRoot + "/config/controllers/pd.yaml", dir + "/right.yaml");
  feel_test::writeScenario(plan, "stiff", kRoot + "/config/controllers/pd.yaml", dir + "/stiff.yaml", 1.3 * o.yoke.plant.k);
  const auto right = feel_test::analyseRecording(o.profile, plan, feel_test::flyScenarioOnCore(o, plan, dir + "/right.yaml"),
                                                 feel_test::ForceSource::kRig);
  const auto stiff = feel_test::analyseRecording(o.profile, plan, feel_test::flyScenarioOnCore(o, plan, dir + "/stiff.yaml"),
                                                 feel_test::ForceSource::kRig);
  ASSERT_EQ(right.tests.size(), stiff.tests.size());
  for (std::size_t i = 0; i < right.tests.size(); ++i)
    if (right.tests[i].name.find("static.gradient_") == 0) {
      EXPECT_NEAR(stiff.tests[i].measured / right.tests[i].measured, 1.0, 0.02) << right.tests[i].name;
    }
}

TEST(FeelTest, TheShippedPlansAreWhatTheToolWrites) {
  // config/scenarios/feel_test/<profile>/ (launch/feel_test.launch's default plans) must not drift from the tool.
  for (const std::string& n : shippedFeelProfiles(kRoot)) {
    const std::string dir = std::string(::testing::TempDir()) + "/plan_" + n;
    const std::string cmd = "mkdir -p " + dir + " && " + YOKE_FEEL_TEST_BIN + " --profile " + n + " --json " + dir +
                            "/x.json --write-scenario " + dir + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << n;
    for (const char* f : {"feel_test.yaml", "feel_test_inputs.yaml", "feel_test_plan.yaml"}) {
      std::ifstream a(dir + "/" + f), b(kRoot + "/config/scenarios/feel_test/" + n + "/" + f);
      ASSERT_TRUE(b.good()) << n << "/" << f << " is not shipped";
      const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
      EXPECT_EQ(sa, sb) << n << "/" << f << ": regenerate with yoke_feel_test --profile " << n
                        << " --json /tmp/x.json --write-scenario config/scenarios/feel_test/" << n;
    }
  }
}

}  // namespace
}  // namespace active_yoke
