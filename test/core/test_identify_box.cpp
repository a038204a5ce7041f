// The identification verdict over the identified 95 % box (issue 19): the corners it evaluates against a
// brute-force 3^4 grid of the box (the corners' worst is the grid's worst, for the safe Ja, the mu margin, the clench
// band and the coupled pair's limit), a box with one unsafe corner is named even though its nominal plant is safe,
// and the re-synthesis the verdict names, run end to end on an identification whose truth makes hinf.yaml unsafe,
// gives a controller that passes the same checks on the identified plant.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../../src/tools/yoke_identify_report.h"
#include "../../src/tools/yoke_identify_verdict.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/plant_overlay.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/identify/sim_experiment.h"
#include "active_yoke/core/robust/coupled_pair_stability.h"
#include "active_yoke/core/robust/instability_modes.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/safe_impedance.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

ay::YokeConfig shippedYoke() { return ay::loadYokeConfig(kRoot + "/config/yoke.yaml"); }

std::vector<std::pair<std::string, ay::ControllerConfig>> controllers(std::initializer_list<const char*> files) {
  std::vector<std::pair<std::string, ay::ControllerConfig>> c;
  for (const char* f : files) c.emplace_back(f, ay::loadControllerConfig(kRoot + "/config/controllers/" + f));
  return c;
}

ay::Estimate around(double value, double rel) { return {value, value * (1.0 - rel), value * (1.0 + rel)}; }

// A box around the configured plant, wider than an identification's (a few per mille), so that the corners and
// the grid's interior points differ measurably.
ay::IdentifiedPlant wideBox(const ay::YokePlantParams& p) {
  ay::IdentifiedPlant id;
  id.k = around(p.k, 0.05);
  id.f = around(p.f, 0.10);
  id.Jm = around(p.Jm, 0.05);
  id.Jy = around(p.Jy, 0.05);
  id.motor_kt = around(0.1, 0.001);
  return id;
}

std::string joined(const ay::RobustnessVerdict& v) {
  std::string s;
  for (const auto& l : v.lines) s += l + "\n";
  return s;
}

ay::ClenchEnvelope verdictClenchSet(const ay::YokeConfig& yoke) {  // the set checkIdentifiedPlant uses
  ay::ClenchEnvelope e;
  e.Ja_lo = yoke.admittance_limits.Ja_min;
  e.Ja_hi = std::max(0.2, e.Ja_lo);
  e.Kp_lo = 100.0;
  e.Kp_hi = 400.0;
  e.Jp_hi = yoke.pilot_envelope.Jp_max;
  e.Dp_lo = yoke.pilot_envelope.Dp_min;
  e.Dp_hi = yoke.pilot_envelope.Dp_max;
  e.points = 3;
  return e;
}

}  // namespace

// The reference: every check computed directly (core/robust) on each of the 82 plants of the 3^4 grid of the box
// (the corners, the edge and face midpoints, the centre) plus the nominal; the worst over the grid must be what
// the verdict found on the corners (within each search's own tolerance).
TEST(IdentifyBox, TheCornersFindTheWorstOfABruteForceGridOfTheBox) {
  const ay::YokeConfig yoke = shippedYoke();
  const ay::IdentifiedPlant id = wideBox(yoke.plant);
  const auto cs = controllers({"pd.yaml", "hinf.yaml"});
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, cs);
  ASSERT_EQ(v.controllers.size(), 2u);
  const std::vector<ay::YokePlantParams> grid = ay::identifiedBoxPlants(yoke.plant, id, 3);
  ASSERT_EQ(grid.size(), 82u);
  const double Da = yoke.admittance.Da, Ka = yoke.admittance.Ka;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const ay::ControllerVerdict& cv = v.controllers[c];
    SCOPED_TRACE(cv.file);
    ASSERT_TRUE(std::isfinite(cv.safe_Ja_worst));
    double ja_max = 0.0, mu_min = std::numeric_limits<double>::infinity(), low = 1e9, high = 0.0;
    const ay::YokeLoopSpec loop0 = ay::safeImpedanceLoop(yoke, cs[c].second);
    for (const ay::YokePlantParams& p : grid) {
      ay::YokeLoopSpec loop = loop0;
      loop.plant = p;
      ja_max = std::max(ja_max, ay::SafeImpedanceCheck(loop, yoke.pilot_envelope, yoke.admittance_limits, "ref")
                                    .smallestSafeJa(Da, Ka));
      const ay::MarginResult m = ay::continuousMargin(loop);
      mu_min = std::min(mu_min, m.nominal_stable ? m.margin : 0.0);
      const ay::ClenchModes modes = ay::clenchModes(loop, verdictClenchSet(yoke));
      if (modes.any_oscillatory) {
        low = std::min(low, modes.lowest.hz);
        high = std::max(high, modes.highest.hz);
      }
    }
    // The box matters: its worst differs from the nominal plant's.
    EXPECT_GT(cv.safe_Ja_worst, cv.safe_Ja_nominal * 1.01);
    EXPECT_NEAR(ja_max, cv.safe_Ja_worst, 0.015 * cv.safe_Ja_worst);  // jaLimit's 1 % tolerance, each side
    EXPECT_NEAR(mu_min, cv.mu_margin_worst, 1e-3 * mu_min);
    EXPECT_LT(cv.mu_margin_worst, cv.mu_margin_identified);
    EXPECT_NEAR(low, cv.clench_low_hz, 0.01 * low);
    EXPECT_NEAR(high, cv.clench_high_hz, 0.01 * high);
  }
  // The coupled pair (spring mode, the identified yoke against the configured one, pd on both, real-time delays):
  // every grid plant is safe at the limit the verdict found, and some plant of the box is not 1 % above it.
  const ay::CouplingVerdict* spring = nullptr;
  for (const auto& c : v.couplings)
    if (c.mode == "spring") spring = &c;
  ASSERT_NE(spring, nullptr);
  ASSERT_GT(spring->largest_worst, 0.0);
  EXPECT_LT(spring->largest_worst, spring->largest_configured);
  ay::CoupledPairSpec spec;
  spec.pilot = ay::safeImpedanceLoop(yoke, cs[0].second);
  spec.copilot = spec.pilot;
  spec.max_coupling_delay = 3;
  const double Dc = ay::CouplingGains{}.Dc;
  bool tight = false;
  for (const ay::YokePlantParams& p : grid) {
    ay::CoupledPairSpec s = spec;
    s.pilot.plant = p;
    ay::CoupledPairStability pair(s, yoke.pilot_envelope);
    EXPECT_TRUE(pair.safe(ay::springLinearCoupling(spring->largest_worst, Dc))) << "k " << p.k << " Jm " << p.Jm;
    if (!pair.safe(ay::springLinearCoupling(1.01 * spring->largest_worst, Dc))) tight = true;
  }
  EXPECT_TRUE(tight);
  std::printf("verdict over the box: %.2f s wall, %.2f s CPU\n", v.seconds, v.cpu_seconds);
}

// A box whose nominal plant is the configured one but whose light-motor corner (Jm 0.08: hinf.yaml has no robustly
// stable Ja there, checked directly) is unsafe: the verdict says so and names the re-synthesis; the same
// identification with a point box passes.
TEST(IdentifyBox, ABoxWithAnUnsafeCornerIsNamedThoughItsNominalPlantIsSafe) {
  const ay::YokeConfig yoke = shippedYoke();
  const auto cs = controllers({"hinf.yaml"});
  ay::IdentifiedPlant id = wideBox(yoke.plant);
  id.k = around(yoke.plant.k, 0.001);
  id.f = around(yoke.plant.f, 0.001);
  id.Jy = around(yoke.plant.Jy, 0.001);
  id.Jm = {yoke.plant.Jm, 0.08, yoke.plant.Jm * 1.001};
  {
    ay::YokeLoopSpec corner = ay::safeImpedanceLoop(yoke, cs[0].second);
    corner.plant.Jm = 0.08;
    EXPECT_FALSE(std::isfinite(ay::SafeImpedanceCheck(corner, yoke.pilot_envelope, yoke.admittance_limits, "ref")
                                   .smallestSafeJa(yoke.admittance.Da, yoke.admittance.Ka)));
  }
  ay::VerdictOptions vo;
  vo.plant_file = "/tmp/bench/plant.yaml";
  vo.check_pair = false;
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, cs, vo);
  const std::string text = joined(v);
  EXPECT_FALSE(v.all_hold);
  EXPECT_TRUE(std::isfinite(v.controllers[0].safe_Ja_nominal)) << text;
  EXPECT_FALSE(std::isfinite(v.controllers[0].safe_Ja_worst)) << text;
  EXPECT_NE(text.find("controller hinf.yaml is not safe on this yoke"), std::string::npos) << text;
  EXPECT_NE(text.find("yoke_analysis synth --objective felt --plant-overlay /tmp/bench/plant.yaml --margin-target 0.53 "
                      "--ja-limit-target 0.0404"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("--out /tmp/bench/hinf_identified.yaml"), std::string::npos) << text;

  ay::IdentifiedPlant point = id;
  point.Jm = around(yoke.plant.Jm, 0.001);
  const ay::RobustnessVerdict p = ay::checkIdentifiedPlant(yoke, point, cs, vo);
  EXPECT_TRUE(p.all_hold) << joined(p);
}

// The coupled pair over the box: a start-up gain safe on the configured plant (the coupling guard accepts it) but
// above the smallest limit over the box is named, with the value to set; so is a guard's limit that the box lowers
// by more than 2 %.
TEST(IdentifyBox, ACouplingGainSafeOnlyOnTheConfiguredPlantIsNamed) {
  const ay::YokeConfig yoke = shippedYoke();
  const auto cs = controllers({"pd.yaml"});
  const ay::IdentifiedPlant id = wideBox(yoke.plant);
  const ay::RobustnessVerdict first = ay::checkIdentifiedPlant(yoke, id, cs);
  const ay::CouplingVerdict* spring = nullptr;
  for (const auto& c : first.couplings)
    if (c.mode == "spring") spring = &c;
  ASSERT_NE(spring, nullptr);
  ASSERT_LT(spring->largest_worst, 0.99 * spring->largest_configured);
  ay::VerdictOptions vo;
  vo.coupling_gains.Kc = 0.5 * (spring->largest_worst + spring->largest_configured);
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, cs, vo);
  const std::string text = joined(v);
  EXPECT_NE(text.find("coupled pair, spring mode: the coupling node's Kc = "), std::string::npos) << text;
  EXPECT_NE(text.find("is not safe with this yoke"), std::string::npos) << text;
  // The start-up gains of cfg/Coupling.cfg hold on this box (their limits are far above them); where the guard's
  // limit does not (what it would accept on the configured plant is unsafe on some of the box), that is named.
  EXPECT_TRUE(spring->value_safe);
  int named = 0;
  for (const auto& c : first.couplings) {
    SCOPED_TRACE(c.mode);
    EXPECT_TRUE(c.value_safe);
    EXPECT_EQ(c.limit_holds, c.largest_worst >= c.largest_configured / 1.02);
    const bool found = joined(first).find("coupled pair, " + c.mode + " mode: the coupling guard, judging on the "
                                          "configured plant") != std::string::npos;
    EXPECT_EQ(found, !c.limit_holds) << joined(first);
    named += found ? 1 : 0;
  }
  EXPECT_GE(named, 1);
}

// Re-synthesis end to end: the simulated yoke has a motor half as heavy as configured (Jm 0.08 kg.m^2), on which
// hinf.yaml has no robustly stable Ja; the identification's verdict names the re-synthesis; the command, run as
// written (yoke_analysis from this build), gives a controller that on the identified plant and its box (with the
// overlay loaded, as the verdict says to run it) is robustly stable at the start-up Ja, keeps the clench modes in
// the detector band and has a positive mu margin.
TEST(IdentifyBox, TheResynthesisTheVerdictNamesPassesTheSameChecksOnTheIdentifiedPlant) {
  const ay::YokeConfig yoke = shippedYoke();
  ay::SensorModelSpec sensors;
  sensors.seed = 2;
  sensors.theta_y = {0.0, 2.0e-4, 1.0e-4};
  sensors.theta_m = {0.0, 0.0, 9.6e-7};
  sensors.torque = {0.0, 0.01, 0.005};
  ay::PlantSimConfig truth = ay::makePlantSimConfig(yoke, sensors);
  ay::TruePlant light;
  light.Jm = 0.08;
  ay::applyTruePlant(truth, light);
  ay::IdentExperimentSpec spec;
  spec.multisine.seed = 2000;
  std::vector<ay::SetupRecording> recs;
  recs.push_back(ay::runSimExperiment(truth, ay::IdentSetup::kFree, spec));
  ay::applyBlockedFixture(truth);
  recs.push_back(ay::runSimExperiment(truth, ay::IdentSetup::kBlocked, spec));
  ay::TwoMassParams start;
  start.k = yoke.plant.k;
  start.f = yoke.plant.f;
  start.Jm = yoke.plant.Jm;
  start.Jy = yoke.plant.Jy;
  ay::IdentificationOptions io;
  io.ramp_cycles = spec.ramp_cycles;
  const ay::IdentifiedPlant id = ay::identifyPlant(recs, start, io);
  EXPECT_NEAR(id.Jm.value, 0.08, 0.03 * 0.08);

  const std::string dir = testing::TempDir() + "identify_resynth";
  fs::create_directories(dir);
  const std::string plant_file = dir + "/plant.yaml";
  ay::VerdictOptions vo;
  vo.plant_file = plant_file;
  vo.check_pair = false;
  const auto shipped = controllers({"hinf.yaml", "pd.yaml"});
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, shipped, vo);
  ay::IdentifyReportInfo info;
  info.producer = "test_identify_box";
  info.yoke = "pilot";
  ay::writeIdentifyReport(dir, yoke, id, v, info);
  ASSERT_TRUE(fs::exists(plant_file));
  const std::string text = joined(v);
  const std::string marker = "re-synthesize: ";
  const auto at = text.find(marker);
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_NE(text.find("controller hinf.yaml is not safe on this yoke"), std::string::npos) << text;
  std::string command = text.substr(at + marker.size());
  command = command.substr(0, command.find(", then run the suite"));
  ASSERT_EQ(command.rfind("yoke_analysis ", 0), 0u) << command;
  const std::string out = dir + "/hinf_identified.yaml";
  fs::remove(out);
  const std::string run = std::string(YOKE_ANALYSIS_EXECUTABLE) + command.substr(std::string("yoke_analysis").size()) +
                          " --config " + kRoot + "/config/yoke.yaml --controller " + kRoot +
                          "/config/controllers/pd.yaml > " + dir + "/synth.log 2>&1";
  ASSERT_EQ(std::system(run.c_str()), 0) << run;
  ASSERT_TRUE(fs::exists(out));
  const ay::ControllerConfig resynth = ay::loadControllerConfig(out);

  // The suite with the overlay loaded: its compensation and its live checks on the identified plant.
  const ay::YokeConfig identified = ay::applyPlantOverlay(yoke, plant_file);
  ay::VerdictOptions vo2 = vo;
  const ay::RobustnessVerdict after =
      ay::checkIdentifiedPlant(identified, id, {{"hinf_identified.yaml", resynth}, shipped[0]}, vo2);
  ASSERT_EQ(after.controllers.size(), 2u);
  const ay::ControllerVerdict& r = after.controllers[0];
  EXPECT_TRUE(std::isfinite(r.safe_Ja_worst)) << joined(after);
  EXPECT_TRUE(r.start_up_safe) << r.safe_Ja_worst << " > start-up Ja " << identified.admittance.Ja;
  EXPECT_TRUE(r.limit_holds) << joined(after);
  EXPECT_GT(r.mu_margin_worst, 0.0);
  EXPECT_TRUE(r.band_covers) << r.clench_low_hz << "-" << r.clench_high_hz << " Hz";
  EXPECT_EQ(joined(after).find("controller hinf_identified.yaml"), std::string::npos) << joined(after);
  std::printf("re-synthesized on the identified plant: safe Ja over the box %.4g kg.m^2 (start-up Ja %.3g), mu margin "
              "%.3g, clench modes %.3g-%.3g Hz\n", r.safe_Ja_worst, identified.admittance.Ja, r.mu_margin_worst,
              r.clench_low_hz, r.clench_high_hz);
  // The shipped hinf.yaml stays unsafe on the same yoke with the overlay: the result is what changed.
  EXPECT_FALSE(std::isfinite(after.controllers[1].safe_Ja_worst));
}
