// yoke_identify's verdict (issue 19): a wrong configured plant is caught (the true Jy 40 % above the configured
// one: the verdict names plant.Jy, the felt-inertia error and the controller whose Ja_min rises), and a correct
// one passes. The experiment and fit run on the simulator, the re-check with the shipped config and controllers.
#include <fstream>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../../src/tools/yoke_identify_verdict.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/plant_overlay.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/identify/sim_experiment.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

ay::IdentifiedPlant identifyOn(const ay::YokeConfig& yoke, const ay::TruePlant& truth_keys) {
  ay::SensorModelSpec sensors;
  sensors.seed = 4;
  sensors.theta_y = {0.0, 2.0e-4, 1.0e-4};
  sensors.theta_m = {0.0, 0.0, 9.6e-7};
  sensors.torque = {0.0, 0.01, 0.005};
  ay::PlantSimConfig truth = ay::makePlantSimConfig(yoke, sensors);
  ay::applyTruePlant(truth, truth_keys);
  ay::IdentExperimentSpec spec;
  spec.multisine.seed = 4000;
  std::vector<ay::SetupRecording> recs;
  recs.push_back(ay::runSimExperiment(truth, ay::IdentSetup::kFree, spec));
  ay::applyBlockedFixture(truth);
  recs.push_back(ay::runSimExperiment(truth, ay::IdentSetup::kBlocked, spec));
  ay::TwoMassParams start;
  start.k = yoke.plant.k;
  start.f = yoke.plant.f;
  start.Jm = yoke.plant.Jm;
  start.Jy = yoke.plant.Jy;
  return ay::identifyPlant(recs, start, {});
}

std::vector<std::pair<std::string, ay::ControllerConfig>> shippedControllers() {
  std::vector<std::pair<std::string, ay::ControllerConfig>> c;
  for (const char* f : {"hinf.yaml", "hinf_mixsens.yaml", "pd.yaml"}) {
    c.emplace_back(f, ay::loadControllerConfig(kRoot + "/config/controllers/" + f));
  }
  return c;
}

std::string joined(const ay::RobustnessVerdict& v) {
  std::string s;
  for (const auto& l : v.lines) s += l + "\n";
  return s;
}

}  // namespace

TEST(IdentifyVerdict, AYokeFortyPercentHeavierThanConfiguredIsCaughtAndNamed) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::TruePlant heavy = ay::loadTruePlantFile(kRoot + "/config/identify/true_plant_heavy_yoke.yaml");
  ASSERT_TRUE(heavy.Jy.has_value());
  EXPECT_NEAR(*heavy.Jy, 1.4 * yoke.plant.Jy, 1e-12);
  const ay::IdentifiedPlant id = identifyOn(yoke, heavy);
  EXPECT_NEAR(id.Jy.value, *heavy.Jy, 0.03 * *heavy.Jy);
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, shippedControllers());
  const std::string text = joined(v);
  EXPECT_FALSE(v.all_hold) << text;
  EXPECT_NE(text.find("plant.Jy = 0.03 kg.m^2 is outside"), std::string::npos) << text;
  EXPECT_NE(text.find("felt inertia"), std::string::npos) << text;
  EXPECT_NEAR(v.felt_inertia_error_low, 0.012, 0.001);
  // The limit that no longer holds: a controller whose safe Ja rises above what the check on the configured plant
  // accepts, with the Ja_min to set.
  EXPECT_NE(text.find("Ja_min rises to"), std::string::npos) << text;
  EXPECT_NE(text.find("set admittance_limits.Ja_min >="), std::string::npos) << text;
  // k, f, Jm were configured right: not named.
  EXPECT_EQ(text.find("plant.k ="), std::string::npos) << text;
  EXPECT_EQ(text.find("plant.Jm ="), std::string::npos) << text;
}

TEST(IdentifyVerdict, TheConfiguredPlantItselfPasses) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::IdentifiedPlant id = identifyOn(yoke, ay::TruePlant{});
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, shippedControllers());
  EXPECT_TRUE(v.all_hold) << joined(v);
  EXPECT_NE(joined(v).find("the shipped admittance_limits hold"), std::string::npos);
}

// Issue 19 item 4: the mu margins and the detector band re-checked on the identified plant. On the configured plant
// itself the margins agree with the configured ones and the clench modes lie in the shipped band (as
// test_detector_band finds); a band narrowed above the lowest clench mode is named with the value to set.
TEST(IdentifyVerdict, TheMuMarginsAndTheDetectorBandAreRecheckedOnTheIdentifiedPlant) {
  ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::IdentifiedPlant id = identifyOn(yoke, ay::TruePlant{});
  const ay::RobustnessVerdict v = ay::checkIdentifiedPlant(yoke, id, shippedControllers());
  int judged = 0;
  for (const ay::ControllerVerdict& cv : v.controllers) {
    if (!std::isfinite(cv.safe_Ja_configured)) continue;
    ++judged;
    SCOPED_TRACE(cv.file);
    EXPECT_GT(cv.mu_margin_configured, 0.0);
    EXPECT_NEAR(cv.mu_margin_identified, cv.mu_margin_configured, 0.05 * cv.mu_margin_configured);
    EXPECT_TRUE(cv.band_covers) << cv.clench_low_hz << "-" << cv.clench_high_hz << " Hz";
    EXPECT_GT(cv.clench_high_hz, cv.clench_low_hz);
  }
  EXPECT_GE(judged, 2);
  yoke.safety.oscillation.band_low_hz = 10.0;
  const ay::RobustnessVerdict narrow = ay::checkIdentifiedPlant(yoke, id, shippedControllers());
  EXPECT_FALSE(narrow.all_hold);
  EXPECT_NE(joined(narrow).find("outside the instability detector's band 10-40 Hz: set safety.oscillation.band_low_hz <= "),
            std::string::npos)
      << joined(narrow);
}

TEST(TruePlantFile, RefusesABadValueNamingTheKey) {
  try {
    ay::parseTruePlant(YAML::Load("plant: {Jy: -1}"), "t.yaml");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("plant.Jy = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ay::parseTruePlant(YAML::Load("plant: {mass: 1}"), "t.yaml"), std::exception);
}

TEST(PlantOverlay, LoadsTheIdentifiedPlantOverTheConfiguredOneAndSaysSo) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const std::string path = testing::TempDir() + "identify_overlay.yaml";
  {
    std::ofstream o(path);
    o << "plant:\n  k: 650\n  Jy: 0.036\n  motor_kt: 0.104\n  coulomb_friction: 0.15\n"
      << "intervals:\n  k: [640, 660]\nverdict: |\n  the shipped limits do not all hold\n";
  }
  std::string summary;
  const ay::YokeConfig c = ay::applyPlantOverlay(yoke, path, &summary);
  EXPECT_DOUBLE_EQ(c.plant.k, 650.0);
  EXPECT_DOUBLE_EQ(c.plant.Jy, 0.036);
  EXPECT_DOUBLE_EQ(c.motor_kt, 0.104);
  EXPECT_DOUBLE_EQ(c.plant.Jm, yoke.plant.Jm);  // absent: the configured one
  EXPECT_NE(summary.find("k 650 (configured 800)"), std::string::npos) << summary;
  // A Jy the compensated limits cannot render is refused, naming the limit.
  {
    std::ofstream o(path);
    o << "plant:\n  Jy: 0.06\n";
  }
  try {
    ay::applyPlantOverlay(yoke, path);
    FAIL();
  } catch (const ay::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("admittance_limits.Ja_min = 0.05"), std::string::npos) << e.what();
  }
  {
    std::ofstream o(path);
    o << "plant:\n  k: -3\n";
  }
  try {
    ay::applyPlantOverlay(yoke, path);
    FAIL();
  } catch (const ay::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.k = -3"), std::string::npos) << e.what();
  }
}
