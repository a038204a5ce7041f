// The profile schema (config/profiles/*.yaml) and the safety check of a nonlinear feel: every shipped profile
// loads and is safe; bad values are refused naming key, value and range; a profile that fails the safety check
// is refused with the reason and a nearest safe value that is indeed accepted.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/feel_profile_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/robust/feel_profile_check.h"

namespace active_yoke {
namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

std::string errorOf(const std::string& yaml) {
  try {
    parseFeelProfile(YAML::Load(yaml), "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FeelProfileConfig, ShippedProfilesLoadByNameAndByPath) {
  const std::vector<std::string> names = shippedFeelProfiles(kRoot);
  ASSERT_GE(names.size(), 3u);
  for (const char* n : {"paper_linear", "light_aircraft_pitch", "transport_pitch"}) {
    const std::string path = resolveFeelProfile(n, kRoot);
    EXPECT_EQ(path, kRoot + "/config/profiles/" + n + ".yaml");
    const FeelProfile p = loadFeelProfile(path);
    EXPECT_EQ(profileName(p), n);
    EXPECT_EQ(profileName(loadFeelProfile(resolveFeelProfile(path, kRoot))), n);  // a path stays a path
  }
  const FeelProfile t = loadFeelProfile(resolveFeelProfile("transport_pitch", kRoot));
  EXPECT_EQ(t.schedule.count, 3u);
  EXPECT_DOUBLE_EQ(t.schedule.points[2].gradient_scale, 1.8);
  EXPECT_TRUE(t.shaker.enabled);
  EXPECT_EQ(t.shaker.phase, CuePhase::kAir);
  EXPECT_EQ(t.ground_roll.phase, CuePhase::kGround);
  EXPECT_DOUBLE_EQ(t.force.gradient.negative.segments[1].slope, 10.0);
  const FeelProfile l = loadFeelProfile(resolveFeelProfile("paper_linear", kRoot));
  EXPECT_DOUBLE_EQ(l.force.gradient.positive.segments[0].slope, 1.0);
  EXPECT_DOUBLE_EQ(l.force.damping, 0.44);
  // An unknown name lists the shipped ones.
  try {
    resolveFeelProfile("concorde", kRoot);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("transport_pitch"), std::string::npos) << e.what();
  }
}

TEST(FeelProfileConfig, BadValuesNameKeyValueAndRange) {
  EXPECT_NE(errorOf("name: x\ninertia: -1\n").find("test.yaml: inertia = -1: must be"), std::string::npos)
      << errorOf("name: x\ninertia: -1\n");
  const std::string e1 = errorOf("name: x\ninertia: 0.2\nforce: {damping: 99}\n");
  EXPECT_NE(e1.find("force.damping = 99: must be a finite number in [0, 50] [N.m.s/rad]"), std::string::npos) << e1;
  const std::string e2 = errorOf("name: x\ninertia: 0.2\nforce: {gradient: {positive: [{to: 0.3, slope: 1}, {to: 0.1, slope: 2}]}}\n");
  EXPECT_NE(e2.find("force.gradient.positive[1].to = 0.1"), std::string::npos) << e2;
  const std::string e3 = errorOf("name: x\ninertia: 0.2\nshaker: {phase: sky}\n");
  EXPECT_NE(e3.find("shaker.phase"), std::string::npos) << e3;
  EXPECT_NE(e3.find("air"), std::string::npos) << e3;
  const std::string e4 = errorOf("name: x\ninertia: 0.2\nforce: {dampng: 1}\n");
  EXPECT_NE(e4.find("dampng"), std::string::npos) << e4;
  const std::string e5 = errorOf("name: x\ninertia: 0.2\ntrim: {neutral_min: 0.2, neutral_max: 0.1}\n");
  EXPECT_NE(e5.find("trim.neutral_max = 0.1"), std::string::npos) << e5;
  const std::string e6 = errorOf("name: x\ninertia: 0.2\nshaker: {frequency_hz: 600}\n");
  EXPECT_NE(e6.find("shaker.frequency_hz = 600"), std::string::npos) << e6;
}

class FeelSafety : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    yoke_ = new YokeConfig(loadYokeConfig(kRoot + "/config/yoke.yaml"));
    check_ = new SafeImpedanceCheck(*yoke_, loadControllerConfig(kRoot + "/config/controllers/pd.yaml"));
  }
  static void TearDownTestSuite() {
    delete check_;
    delete yoke_;
  }
  FeelSafetyReport run(const FeelProfile& p) {
    return checkFeelProfileSafety(p, *check_, yoke_->admittance_limits, yoke_->safety.oscillation);
  }
  static YokeConfig* yoke_;
  static SafeImpedanceCheck* check_;
};
YokeConfig* FeelSafety::yoke_ = nullptr;
SafeImpedanceCheck* FeelSafety::check_ = nullptr;

TEST_F(FeelSafety, EveryShippedProfileIsSafe) {
  for (const std::string& n : shippedFeelProfiles(kRoot)) {
    const FeelSafetyReport r = run(loadFeelProfile(resolveFeelProfile(n, kRoot)));
    EXPECT_TRUE(r.safe) << n << ": " << r.summary();
    EXPECT_GT(r.smallest_safe_inertia, 0.0) << n;
  }
}

TEST_F(FeelSafety, TooLightAnInertiaIsRefusedWithTheNearestSafeValue) {
  FeelProfile p = loadFeelProfile(resolveFeelProfile("transport_pitch", kRoot));
  const FeelSafetyReport ok = run(p);
  ASSERT_TRUE(ok.safe) << ok.summary();
  // The stiffest point of the range needs more inertia than the soft centre: a stiffer soft stop raises it.
  p.inertia = 0.5 * ok.smallest_safe_inertia;
  const FeelSafetyReport bad = run(p);
  ASSERT_FALSE(bad.safe);
  EXPECT_NE(bad.summary().find("nearest safe value: inertia >= "), std::string::npos) << bad.summary();
  p.inertia = bad.smallest_safe_inertia;  // the value it names is accepted
  EXPECT_TRUE(run(p).safe) << run(p).summary();
  // The range covers the scheduled extremes: the schedule's top scale widens it.
  FeelProfile unscheduled = p;
  unscheduled.schedule.count = 0;
  EXPECT_GT(run(p).range.stiffness_max, run(unscheduled).range.stiffness_max);
}

TEST_F(FeelSafety, AStrongShakerIsRefusedAndItsNearestSafeAmplitudeAccepted) {
  FeelProfile p = loadFeelProfile(resolveFeelProfile("transport_pitch", kRoot));
  p.shaker.amplitude = 5.0;
  p.shaker.frequency_hz = 6.0;  // inside the detector's band, near where a light admittance moves most
  p.inertia = 0.4;
  const FeelSafetyReport bad = run(p);
  ASSERT_FALSE(bad.safe);
  const std::string s = bad.summary();
  const std::size_t at = s.find("shaker.amplitude <= ");
  ASSERT_NE(at, std::string::npos) << s;
  p.shaker.amplitude = std::stod(s.substr(at + 20)) * 0.999;
  const FeelSafetyReport ok = run(p);
  EXPECT_TRUE(ok.safe) << ok.summary();
  EXPECT_LE(ok.shaker_rate_rms, ok.cue_rate_limit);
  // The gain against the closed form |j w / (Ja (j w)^2 + D j w + K)| at one corner.
  ForceLawRange r;
  r.stiffness_min = r.stiffness_max = 10.0;
  r.damping_min = r.damping_max = 1.0;
  const double w = 2.0 * M_PI * 20.0;
  EXPECT_NEAR(cueRateGain(0.4, r, 20.0), w / std::hypot(10.0 - 0.4 * w * w, 1.0 * w), 1e-12);
}

TEST_F(FeelSafety, ADetentStrongerThanTheGradientIsRefused) {
  FeelProfile p = loadFeelProfile(resolveFeelProfile("light_aircraft_pitch", kRoot));
  p.force.detent_count = 1;
  p.force.detents[0] = {0.0, 1.0, 0.02};  // pi / 0.02 = 157 N.m/rad of negative stiffness against 5 N.m/rad
  const FeelSafetyReport bad = run(p);
  ASSERT_FALSE(bad.safe);
  const std::string s = bad.summary();
  const std::size_t at = s.find("force.detents[0].force <= ");
  ASSERT_NE(at, std::string::npos) << s;
  p.force.detents[0].force = std::stod(s.substr(at + 26)) * 0.99;
  EXPECT_GE(run(p).range.stiffness_min, 0.0);
}

}  // namespace
}  // namespace active_yoke
