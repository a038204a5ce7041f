// Live impedance requests: what reaches the loop and what is refused (values kept) - including after
// dynamic_reconfigure has clamped the request to the .cfg bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/control/impedance_request.h"

namespace active_yoke {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct CfgParam {
  double def, min, max;
};

// The double parameters of cfg/ControllerReconfigure.cfg as dynamic_reconfigure will see them (default, min, max).
std::map<std::string, CfgParam> readControllerCfg() {
  std::ifstream in(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/cfg/ControllerReconfigure.cfg");
  if (!in) throw std::runtime_error("cannot open cfg/ControllerReconfigure.cfg");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::regex add(
      R"re(add\(\s*"(\w+)"\s*,\s*double_t\s*,\s*\d+\s*,\s*"[^"]*"\s*,\s*([-+.\deE]+)\s*,\s*([-+.\deE]+)\s*,\s*([-+.\deE]+)\s*\))re");
  std::map<std::string, CfgParam> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), add); it != std::sregex_iterator(); ++it) {
    out[(*it)[1]] = {std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4])};
  }
  return out;
}

// What dynamic_reconfigure's __clamp__ does before the callback runs.
double clampLikeServer(double v, const CfgParam& p) { return std::min(std::max(v, p.min), p.max); }

class ImpedanceRequestTest : public ::testing::Test {
 protected:
  AdmittanceLimits limits;  // defaults: Ja [0.02, 10], Da [0, 50], Ka [0, 200]
  ImpedanceSettings current{{1.0, 0.44, 1.0}, 0.2};

  ImpedanceSettings request(double Ja, double Da, double Ka, double smoothing = 0.2) const {
    return ImpedanceSettings{{Ja, Da, Ka}, smoothing};
  }
  void expectImpedanceKept(const ImpedanceDecision& d) const {
    EXPECT_FALSE(d.impedance_accepted);
    EXPECT_FALSE(d.accepted());
    EXPECT_EQ(d.values.impedance.Ja, current.impedance.Ja);
    EXPECT_EQ(d.values.impedance.Da, current.impedance.Da);
    EXPECT_EQ(d.values.impedance.Ka, current.impedance.Ka);
  }
};

TEST_F(ImpedanceRequestTest, AcceptsPhysicalValuesInsideLimits) {
  const auto d = decideImpedanceRequest(current, request(0.5, 2.0, 30.0, 0.05), limits);
  EXPECT_TRUE(d.accepted());
  EXPECT_TRUE(d.message.empty()) << d.message;
  EXPECT_EQ(d.values.impedance.Ja, 0.5);
  EXPECT_EQ(d.values.impedance.Da, 2.0);
  EXPECT_EQ(d.values.impedance.Ka, 30.0);
  EXPECT_EQ(d.values.smoothing_time, 0.05);
}

TEST_F(ImpedanceRequestTest, ZeroDampingAndStiffnessArePhysical) {
  // Ka = 0 is a pure inertia-damper, Da = 0 an undamped one: both allowed by the model and default limits.
  const auto d = decideImpedanceRequest(current, request(0.5, 0.0, 0.0), limits);
  EXPECT_TRUE(d.accepted()) << d.message;
  EXPECT_EQ(d.values.impedance.Da, 0.0);
  EXPECT_EQ(d.values.impedance.Ka, 0.0);
}

TEST_F(ImpedanceRequestTest, RefusesNaNAndInfinity) {
  for (const auto& r : {request(kNaN, 0.44, 1.0), request(1.0, kInf, 1.0), request(1.0, 0.44, -kInf)}) {
    const auto d = decideImpedanceRequest(current, r, limits);
    expectImpedanceKept(d);
    EXPECT_FALSE(d.message.empty());
  }
}

TEST_F(ImpedanceRequestTest, RefusesZeroInertiaNamingIt) {
  const auto d = decideImpedanceRequest(current, request(0.0, 0.44, 1.0), limits);
  expectImpedanceKept(d);
  EXPECT_NE(d.message.find("Ja"), std::string::npos) << d.message;
}

TEST_F(ImpedanceRequestTest, RefusesNegativeDampingNamingIt) {
  const auto d = decideImpedanceRequest(current, request(1.0, -0.1, 1.0), limits);
  expectImpedanceKept(d);
  EXPECT_NE(d.message.find("Da"), std::string::npos) << d.message;
}

TEST_F(ImpedanceRequestTest, RefusesNegativeStiffness) {
  expectImpedanceKept(decideImpedanceRequest(current, request(1.0, 0.44, -2.0), limits));
}

TEST_F(ImpedanceRequestTest, RefusesPhysicalValuesOutsideAdmittanceLimits) {
  expectImpedanceKept(decideImpedanceRequest(current, request(limits.Ja_min / 2.0, 0.44, 1.0), limits));
  expectImpedanceKept(decideImpedanceRequest(current, request(limits.Ja_max * 2.0, 0.44, 1.0), limits));
  expectImpedanceKept(decideImpedanceRequest(current, request(1.0, limits.Da_max + 1.0, 1.0), limits));
  const auto d = decideImpedanceRequest(current, request(1.0, 0.44, limits.Ka_max + 1.0), limits);
  expectImpedanceKept(d);
  EXPECT_NE(d.message.find("Ka"), std::string::npos) << d.message;
}

TEST_F(ImpedanceRequestTest, TighterLimitsRefuseWhatDefaultsAccept) {
  AdmittanceLimits tight = limits;
  tight.Ka_max = 10.0;
  EXPECT_TRUE(decideImpedanceRequest(current, request(1.0, 0.44, 20.0), limits).accepted());
  expectImpedanceKept(decideImpedanceRequest(current, request(1.0, 0.44, 20.0), tight));
}

TEST_F(ImpedanceRequestTest, OneBadValueRefusesTheWholeTriple) {
  // Ja and Da are fine, Ka is not: the apply group is all or nothing, so Ja and Da must not change either.
  const auto d = decideImpedanceRequest(current, request(2.0, 3.0, -1.0), limits);
  expectImpedanceKept(d);
}

TEST_F(ImpedanceRequestTest, SmoothingTimeJudgedOnItsOwn) {
  const auto d = decideImpedanceRequest(current, request(0.5, 1.0, 2.0, -0.1), limits);
  EXPECT_TRUE(d.impedance_accepted);
  EXPECT_FALSE(d.smoothing_accepted);
  EXPECT_FALSE(d.accepted());
  EXPECT_EQ(d.values.impedance.Ja, 0.5);
  EXPECT_EQ(d.values.smoothing_time, current.smoothing_time);
  EXPECT_NE(d.message.find("smoothing_time"), std::string::npos) << d.message;

  EXPECT_FALSE(decideImpedanceRequest(current, request(1.0, 0.44, 1.0, kNaN), limits).smoothing_accepted);
  // A live change is never a step: 0 (and anything below the minimum) is refused, the minimum itself taken.
  const auto zero = decideImpedanceRequest(current, request(1.0, 0.44, 1.0, 0.0), limits);
  EXPECT_FALSE(zero.smoothing_accepted);
  EXPECT_NE(zero.message.find("smoothing_time = 0: must be a finite number >= 0.05 [s]"), std::string::npos)
      << zero.message;
  EXPECT_EQ(zero.values.smoothing_time, current.smoothing_time);
  const auto minimum = decideImpedanceRequest(current, request(1.0, 0.44, 1.0, kMinLiveSmoothingTime), limits);
  EXPECT_TRUE(minimum.smoothing_accepted);
}

TEST_F(ImpedanceRequestTest, BothPartsRefusedGivesBothReasons) {
  const auto d = decideImpedanceRequest(current, request(-1.0, 0.44, 1.0, -1.0), limits);
  expectImpedanceKept(d);
  EXPECT_FALSE(d.smoothing_accepted);
  EXPECT_NE(d.message.find("Ja"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("smoothing_time"), std::string::npos) << d.message;
}

TEST_F(ImpedanceRequestTest, AdditionalCheckCanVetoAndSeesOnlyValuesThatPassedTheBasicChecks) {
  int calls = 0;
  AdditionalImpedanceCheck margin = [&calls](const AdmittanceParams& p) -> std::optional<std::string> {
    ++calls;
    if (p.Ja < 0.3) return std::string("robust margin too small for Ja = ") + std::to_string(p.Ja);
    return std::nullopt;
  };
  const auto vetoed = decideImpedanceRequest(current, request(0.1, 0.44, 1.0), limits, margin);
  expectImpedanceKept(vetoed);
  EXPECT_NE(vetoed.message.find("robust margin"), std::string::npos) << vetoed.message;
  EXPECT_EQ(calls, 1);

  EXPECT_TRUE(decideImpedanceRequest(current, request(0.5, 0.44, 1.0), limits, margin).accepted());
  EXPECT_EQ(calls, 2);

  expectImpedanceKept(decideImpedanceRequest(current, request(-1.0, 0.44, 1.0), limits, margin));
  EXPECT_EQ(calls, 2) << "the additional check must not run on a non-physical request";
}

TEST_F(ImpedanceRequestTest, ThrowingAdditionalCheckRefuses) {
  AdditionalImpedanceCheck broken = [](const AdmittanceParams&) -> std::optional<std::string> {
    throw std::runtime_error("solver diverged");
  };
  const auto d = decideImpedanceRequest(current, request(0.5, 0.44, 1.0), limits, broken);
  expectImpedanceKept(d);
  EXPECT_NE(d.message.find("solver diverged"), std::string::npos) << d.message;
}

// The .cfg bounds must be strictly wider than the admittance limits: then the server's clamp maps any request
// outside the .cfg range onto a .cfg bound, which is itself refused, so a clamp never creates an acceptance.
TEST_F(ImpedanceRequestTest, ServerClampCannotTurnARefusalIntoAnAcceptance) {
  const auto cfg = readControllerCfg();
  ASSERT_EQ(cfg.count("Ja"), 1u);
  ASSERT_EQ(cfg.count("Da"), 1u);
  ASSERT_EQ(cfg.count("Ka"), 1u);
  ASSERT_EQ(cfg.count("smoothing_time"), 1u);
  const CfgParam ja = cfg.at("Ja"), da = cfg.at("Da"), ka = cfg.at("Ka"), st = cfg.at("smoothing_time");

  EXPECT_LE(ja.min, 0.0);  // a clamp at the bottom lands on a non-physical Ja
  EXPECT_GT(ja.max, limits.Ja_max);
  EXPECT_LT(da.min, limits.Da_min);
  EXPECT_GT(da.max, limits.Da_max);
  EXPECT_LT(ka.min, limits.Ka_min);
  EXPECT_GT(ka.max, limits.Ka_max);
  EXPECT_LT(st.min, 0.0);

  // Far outside the .cfg range, in both directions, for each parameter in turn.
  for (double huge : {-1e9, 1e9}) {
    const ImpedanceSettings clamped[] = {
        request(clampLikeServer(huge, ja), 0.44, 1.0), request(1.0, clampLikeServer(huge, da), 1.0),
        request(1.0, 0.44, clampLikeServer(huge, ka))};
    for (const auto& r : clamped) expectImpedanceKept(decideImpedanceRequest(current, r, limits));
  }
  EXPECT_FALSE(
      decideImpedanceRequest(current, request(1.0, 0.44, 1.0, clampLikeServer(-1e9, st)), limits).smoothing_accepted);
  // Ja = -1 survives the clamp unchanged and is refused.
  expectImpedanceKept(decideImpedanceRequest(current, request(clampLikeServer(-1.0, ja), 0.44, 1.0), limits));
}

TEST_F(ImpedanceRequestTest, CfgDefaultsAreAcceptable) {
  const auto cfg = readControllerCfg();
  ASSERT_EQ(cfg.size(), 4u);
  const auto d = decideImpedanceRequest(
      current, request(cfg.at("Ja").def, cfg.at("Da").def, cfg.at("Ka").def, cfg.at("smoothing_time").def),
      limits);
  EXPECT_TRUE(d.accepted()) << d.message;
}

}  // namespace
}  // namespace active_yoke

namespace active_yoke {
namespace {
// Same clamp invariant for the limits actually shipped in config/yoke.yaml.
TEST(ImpedanceRequestShippedConfig, CfgBoundsAreWiderThanShippedLimits) {
  const YokeConfig yoke = loadYokeConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/yoke.yaml");
  const AdmittanceLimits& l = yoke.admittance_limits;
  const auto cfg = readControllerCfg();
  EXPECT_LE(cfg.at("Ja").min, 0.0);
  EXPECT_GT(cfg.at("Ja").max, l.Ja_max);
  EXPECT_LT(cfg.at("Da").min, l.Da_min);
  EXPECT_GT(cfg.at("Da").max, l.Da_max);
  EXPECT_LT(cfg.at("Ka").min, l.Ka_min);
  EXPECT_GT(cfg.at("Ka").max, l.Ka_max);
  // The shipped start-up impedance is itself an acceptable request.
  const ImpedanceSettings start{yoke.admittance, yoke.smoothing_time};
  EXPECT_TRUE(decideImpedanceRequest(start, start, l).accepted());
  // And a request just below the shipped Ja_min is refused although the default limits would take it.
  const ImpedanceSettings light{{l.Ja_min * 0.9, yoke.admittance.Da, yoke.admittance.Ka}, yoke.smoothing_time};
  EXPECT_FALSE(decideImpedanceRequest(start, light, l).impedance_accepted);
}
}  // namespace
}  // namespace active_yoke
