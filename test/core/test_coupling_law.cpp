// CouplingLaw: mode values against msg/CouplingState.msg, each law against its formula, priority saturation
// and takeover timing, dual input with hysteresis, link loss -> independent + alert and timed recovery.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "active_yoke/core/coupling/coupling_law.h"

using active_yoke::CouplingGains;
using active_yoke::CouplingLaw;
using active_yoke::CouplingLawConfig;
using active_yoke::CouplingMode;
using active_yoke::CouplingOutput;
using active_yoke::CouplingYokeInput;
using active_yoke::PartnerHealth;
using active_yoke::Priority;

namespace {

constexpr double kDt = 0.001;

CouplingLawConfig config() {
  CouplingLawConfig c;
  c.sample_time = kDt;
  c.link_recovery_time = 0.0;
  c.engage_time = 0.0;  // formula tests look at the fully engaged law
  c.release_time = 0.0;  // and at the immediate fall-back (the fade has its own tests)
  c.dual_input_time = 0.1;
  c.takeover_threshold = 8.0;
  c.takeover_time = 0.5;
  return c;
}

CouplingYokeInput yoke(double theta, double omega, double torque, bool fresh = true) {
  CouplingYokeInput y;
  y.theta_y = theta;
  y.omega_y = omega;
  y.torque_measured = torque;
  y.fresh = fresh;
  return y;
}

std::string alert(const CouplingOutput& o) { return std::string(o.alert.data()); }

}  // namespace

TEST(CouplingLaw, ModeValuesMatchTheMessage) {
  std::ifstream in(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/msg/CouplingState.msg");
  ASSERT_TRUE(in.good());
  std::map<std::string, int> values;
  const std::regex re(R"(^\s*uint8\s+MODE_([A-Z]+)\s*=\s*(\d+))");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) values[m[1]] = std::stoi(m[2]);
  }
  ASSERT_EQ(values.size(), 4u);
  EXPECT_EQ(values["INDEPENDENT"], static_cast<int>(CouplingMode::kIndependent));
  EXPECT_EQ(values["RIGID"], static_cast<int>(CouplingMode::kRigid));
  EXPECT_EQ(values["SPRING"], static_cast<int>(CouplingMode::kSpring));
  EXPECT_EQ(values["PRIORITY"], static_cast<int>(CouplingMode::kPriority));
  for (const auto& kv : values) {
    const auto mode = active_yoke::couplingModeFromInt(kv.second);
    ASSERT_TRUE(mode.has_value());
    std::string upper = active_yoke::couplingModeName(*mode);
    for (auto& ch : upper) ch = static_cast<char>(std::toupper(ch));
    EXPECT_EQ(upper, kv.first);
  }
  EXPECT_FALSE(active_yoke::couplingModeFromInt(4).has_value());
}

TEST(CouplingLaw, PriorityNames) {
  EXPECT_EQ(active_yoke::parsePriority("pilot"), Priority::kPilot);
  EXPECT_EQ(active_yoke::parsePriority("copilot"), Priority::kCopilot);
  EXPECT_EQ(active_yoke::parsePriority("none"), Priority::kNone);
  EXPECT_FALSE(active_yoke::parsePriority("Pilot").has_value());
  EXPECT_STREQ(active_yoke::priorityName(Priority::kNone), "");
}

TEST(CouplingLaw, RejectsBadGainsNamingTheField) {
  CouplingGains g;
  g.Kc = -1.0;
  auto why = active_yoke::checkCouplingGains(g);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("Kc"), std::string::npos) << *why;
  EXPECT_NE(why->find("-1"), std::string::npos) << *why;
  g = CouplingGains{};
  g.follow_torque_max = INFINITY;
  EXPECT_TRUE(active_yoke::checkCouplingGains(g).has_value());
  g = CouplingGains{};
  g.dual_input_threshold = 0.0;
  EXPECT_TRUE(active_yoke::checkCouplingGains(g).has_value());

  auto c = config();
  c.gains.Dc = std::nan("");
  EXPECT_THROW(CouplingLaw{c}, std::invalid_argument);
  c = config();
  c.takeover_threshold = 0.0;
  EXPECT_THROW(CouplingLaw{c}, std::invalid_argument);

  CouplingLaw law(config());
  CouplingGains bad;
  bad.sync_stiffness = -5.0;
  std::string reason;
  EXPECT_FALSE(law.setGains(bad, &reason));
  EXPECT_NE(reason.find("sync_stiffness"), std::string::npos) << reason;
  EXPECT_EQ(law.gains().sync_stiffness, CouplingGains{}.sync_stiffness);  // old gains kept
}

TEST(CouplingLaw, IndependentAddsNothing) {
  CouplingLaw law(config());
  const auto o = law.update(yoke(0.3, 1.0, 4.0), yoke(-0.2, -2.0, -6.0));
  EXPECT_EQ(o.torque_pilot, 0.0);
  EXPECT_EQ(o.torque_copilot, 0.0);
  EXPECT_EQ(o.mode, CouplingMode::kIndependent);
  EXPECT_TRUE(o.link_healthy);
}

TEST(CouplingLaw, RigidFeedsEachYokeTheOtherTorquePlusASyncSpring) {
  CouplingLaw law(config());
  law.setMode(CouplingMode::kRigid);
  const CouplingGains g = law.gains();
  const double th1 = 0.10, th2 = 0.13, w1 = 0.5, w2 = -0.2, c1 = 3.0, c2 = 1.5;
  const auto o = law.update(yoke(th1, w1, c1), yoke(th2, w2, c2));
  const double sync = g.sync_stiffness * (th2 - th1) + g.sync_damping * (w2 - w1);
  EXPECT_NEAR(o.torque_pilot, c2 + sync, 1e-12);
  EXPECT_NEAR(o.torque_copilot, c1 - sync, 1e-12);
  // Each admittance then sees C_own + coupling: the sum of both torques, plus/minus the sync term.
  EXPECT_NEAR(c1 + o.torque_pilot + c2 + o.torque_copilot, 2.0 * (c1 + c2), 1e-12);
  EXPECT_EQ(o.mode, CouplingMode::kRigid);
  // With the yokes aligned the sync term vanishes: pure torque summing.
  const auto aligned = law.update(yoke(0.2, 0.1, -4.0), yoke(0.2, 0.1, 2.5));
  EXPECT_NEAR(aligned.torque_pilot, 2.5, 1e-12);
  EXPECT_NEAR(aligned.torque_copilot, -4.0, 1e-12);
}

TEST(CouplingLaw, SpringIsAntisymmetricAndMatchesTheFormula) {
  auto c = config();
  c.gains.Kc = 30.0;
  c.gains.Dc = 2.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kSpring);
  for (double dth : {-0.3, 0.0, 0.05, 0.4}) {
    const auto o = law.update(yoke(0.1, 0.7, 1.0), yoke(0.1 + dth, 0.2, -1.0));
    EXPECT_NEAR(o.torque_pilot, 30.0 * dth + 2.0 * (0.2 - 0.7), 1e-12);
    EXPECT_EQ(o.torque_copilot, -o.torque_pilot);
  }
}

TEST(CouplingLaw, PriorityFollowerIsPulledToTheMasterWithASaturatedSpring) {
  auto c = config();
  c.gains.follow_stiffness = 20.0;
  c.gains.follow_torque_max = 5.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kPriority);
  // No master yet: nothing.
  auto o = law.update(yoke(0.2, 0, 0), yoke(0.0, 0, 0));
  EXPECT_EQ(o.torque_pilot, 0.0);
  EXPECT_EQ(o.torque_copilot, 0.0);

  law.setPriority(Priority::kPilot);
  o = law.update(yoke(0.2, 0, 0), yoke(0.1, 0, 0));  // 20 * 0.1 = 2 N.m, unsaturated
  EXPECT_EQ(o.torque_pilot, 0.0);
  EXPECT_NEAR(o.torque_copilot, 2.0, 1e-12);
  EXPECT_STREQ(active_yoke::priorityName(o.priority), "pilot");
  o = law.update(yoke(0.5, 0, 0), yoke(-0.5, 0, 0));  // 20 N.m asked, 5 N.m allowed
  EXPECT_EQ(o.torque_copilot, 5.0);
  o = law.update(yoke(-0.5, 0, 0), yoke(0.5, 0, 0));
  EXPECT_EQ(o.torque_copilot, -5.0);

  law.setPriority(Priority::kCopilot);
  o = law.update(yoke(0.0, 0, 0), yoke(0.1, 0, 0));
  EXPECT_NEAR(o.torque_pilot, 2.0, 1e-12);
  EXPECT_EQ(o.torque_copilot, 0.0);
}

TEST(CouplingLaw, TakeoverAfterHoldingBeyondTheThreshold) {
  CouplingLaw law(config());  // 8 N.m for 0.5 s = 500 samples
  law.setMode(CouplingMode::kPriority);
  law.setPriority(Priority::kPilot);
  // Copilot pushes 9 N.m while the pilot stays at 3 N.m.
  for (int k = 1; k < 500; ++k) {
    ASSERT_EQ(law.update(yoke(0, 0, 3.0), yoke(0, 0, 9.0)).priority, Priority::kPilot) << k;
  }
  EXPECT_EQ(law.update(yoke(0, 0, 3.0), yoke(0, 0, 9.0)).priority, Priority::kCopilot);

  // Both beyond the threshold: nobody takes over, however long.
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(law.update(yoke(0, 0, 9.0), yoke(0, 0, -9.0)).priority, Priority::kCopilot);
  // An interrupted push restarts the count.
  for (int k = 0; k < 499; ++k) law.update(yoke(0, 0, -8.5), yoke(0, 0, 0.0));
  law.update(yoke(0, 0, 7.9), yoke(0, 0, 0.0));
  for (int k = 0; k < 499; ++k) ASSERT_EQ(law.update(yoke(0, 0, -8.5), yoke(0, 0, 0.0)).priority, Priority::kCopilot);
  EXPECT_EQ(law.update(yoke(0, 0, -8.5), yoke(0, 0, 0.0)).priority, Priority::kPilot);
}

TEST(CouplingLaw, NoTakeoverOutsidePriorityMode) {
  CouplingLaw law(config());
  law.setMode(CouplingMode::kSpring);
  for (int k = 0; k < 2000; ++k) law.update(yoke(0, 0, 10.0), yoke(0, 0, 0.0));
  EXPECT_EQ(law.priority(), Priority::kNone);
}

TEST(CouplingLaw, DualInputNeedsOppositeTorquesForTheSetTimeAndClearsWithHysteresis) {
  CouplingLaw law(config());  // threshold 2 N.m, 0.1 s = 100 samples, release below 1 N.m
  law.setMode(CouplingMode::kRigid);
  // Same direction: never dual input.
  for (int k = 0; k < 500; ++k) ASSERT_FALSE(law.update(yoke(0, 0, 3.0), yoke(0, 0, 3.0)).dual_input);
  // Opposite, beyond the threshold: set on the 100th sample.
  for (int k = 1; k < 100; ++k) ASSERT_FALSE(law.update(yoke(0, 0, 3.0), yoke(0, 0, -2.5)).dual_input) << k;
  auto o = law.update(yoke(0, 0, 3.0), yoke(0, 0, -2.5));
  EXPECT_TRUE(o.dual_input);
  EXPECT_NE(alert(o).find("dual input"), std::string::npos) << alert(o);
  // Between release (1 N.m) and threshold (2 N.m): stays set indefinitely.
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(law.update(yoke(0, 0, 1.5), yoke(0, 0, -1.2)).dual_input);
  // Below release: clears after another 100 samples.
  for (int k = 1; k < 100; ++k) ASSERT_TRUE(law.update(yoke(0, 0, 0.5), yoke(0, 0, -1.2)).dual_input) << k;
  o = law.update(yoke(0, 0, 0.5), yoke(0, 0, -1.2));
  EXPECT_FALSE(o.dual_input);
  EXPECT_EQ(alert(o), "");
  // Now 1.5 / -1.2 is not enough to set it again.
  for (int k = 0; k < 1000; ++k) ASSERT_FALSE(law.update(yoke(0, 0, 1.5), yoke(0, 0, -1.2)).dual_input);
}

TEST(CouplingLaw, LinkLossFallsBackToIndependentAndRecoversAfterTheRecoveryTime) {
  auto c = config();
  c.link_recovery_time = 0.2;  // 200 samples
  CouplingLaw law(c);
  law.setMode(CouplingMode::kSpring);
  const auto p = yoke(0.0, 0, 0), cp = yoke(0.1, 0, 0);
  for (int k = 0; k < 300; ++k) law.update(p, cp);
  auto o = law.update(p, cp);
  ASSERT_EQ(o.mode, CouplingMode::kSpring);
  ASSERT_NE(o.torque_pilot, 0.0);

  o = law.update(p, yoke(0.1, 0, 0, false));
  EXPECT_EQ(o.mode, CouplingMode::kIndependent);
  EXPECT_EQ(o.requested_mode, CouplingMode::kSpring);
  EXPECT_EQ(o.torque_pilot, 0.0);
  EXPECT_EQ(o.torque_copilot, 0.0);
  EXPECT_FALSE(o.link_healthy);
  EXPECT_EQ(alert(o), "link lost: copilot state stale");
  o = law.update(yoke(0, 0, 0, false), cp);
  EXPECT_EQ(alert(o), "link lost: pilot state stale");
  // A non-finite value counts as not fresh.
  o = law.update(yoke(0, std::nan(""), 0), cp);
  EXPECT_EQ(alert(o), "link lost: pilot state stale");

  for (int k = 1; k < 200; ++k) {
    o = law.update(p, cp);
    ASSERT_EQ(o.mode, CouplingMode::kIndependent) << k;
    ASSERT_EQ(o.torque_pilot, 0.0);
    ASSERT_FALSE(o.link_healthy);
  }
  o = law.update(p, cp);
  EXPECT_TRUE(o.link_healthy);
  EXPECT_EQ(o.mode, CouplingMode::kSpring);
  EXPECT_EQ(alert(o), "");
}

TEST(CouplingLaw, CouplingTorqueFadesInLinearlyAfterEngaging) {
  auto c = config();
  c.engage_time = 0.1;  // 100 samples
  c.gains.Kc = 10.0;
  c.gains.Dc = 0.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kSpring);
  const double full = 10.0 * 0.5;
  for (int k = 0; k < 100; ++k) {
    const auto o = law.update(yoke(0, 0, 0), yoke(0.5, 0, 0));
    ASSERT_NEAR(o.torque_pilot, full * k / 100.0, 1e-12) << k;
  }
  EXPECT_NEAR(law.update(yoke(0, 0, 0), yoke(0.5, 0, 0)).torque_pilot, full, 1e-12);
}

namespace {
CouplingYokeInput unhealthy(double theta, PartnerHealth h) {
  CouplingYokeInput y = yoke(theta, 0, 0);
  y.health = h;
  return y;
}
}  // namespace

TEST(CouplingLaw, LinkLossFadesTheTorqueInForceOutOverTheReleaseTime) {
  auto c = config();
  c.release_time = 0.1;  // 100 samples
  c.gains.Kc = 20.0;
  c.gains.Dc = 0.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kSpring);
  const auto p = yoke(0.0, 0, 0), cp = yoke(0.5, 0, 0);
  for (int k = 0; k < 10; ++k) law.update(p, cp);
  const double full = 20.0 * 0.5;
  ASSERT_NEAR(law.update(p, cp).torque_pilot, full, 1e-12);
  double previous = full;
  for (int k = 0; k < 120; ++k) {
    const auto o = law.update(p, yoke(0.5, 0, 0, false));
    const double expected = k >= 100 ? 0.0 : full * (1.0 - k / 100.0);
    ASSERT_NEAR(o.torque_pilot, expected, 1e-12) << k;
    ASSERT_NEAR(o.torque_copilot, -expected, 1e-12) << k;
    ASSERT_LE(previous - o.torque_pilot, full / 100.0 + 1e-12) << "a step at " << k;
    ASSERT_EQ(o.mode, CouplingMode::kIndependent);
    ASSERT_FALSE(o.link_healthy);
    previous = o.torque_pilot;
  }
}

TEST(CouplingLaw, ATrippedDisabledOrFaultedPartnerIsALostLinkWithTheSameFadeAndAlert) {
  auto c = config();
  c.release_time = 0.05;  // 50 samples
  c.link_recovery_time = 0.02;
  CouplingLaw stale_law(c), tripped_law(c);
  for (CouplingLaw* law : {&stale_law, &tripped_law}) law->setMode(CouplingMode::kRigid);
  const auto p = yoke(0.0, 0, 3.0), cp = yoke(0.1, 0, 4.0);  // rigid: pilot gets C_c + sync
  for (int k = 0; k < 30; ++k) {
    stale_law.update(p, cp);
    tripped_law.update(p, cp);
  }
  ASSERT_NEAR(tripped_law.update(p, cp).torque_pilot, 4.0 + c.gains.sync_stiffness * 0.1, 1e-12);
  stale_law.update(p, cp);
  for (int k = 0; k < 60; ++k) {
    const auto stale = stale_law.update(p, yoke(0.1, 0, 4.0, false));
    const auto tripped = tripped_law.update(p, unhealthy(0.1, PartnerHealth::kTripped));
    ASSERT_EQ(tripped.torque_pilot, stale.torque_pilot) << "not the link loss's fade at " << k;
    ASSERT_EQ(tripped.torque_copilot, stale.torque_copilot) << k;
    ASSERT_EQ(tripped.mode, CouplingMode::kIndependent);
    ASSERT_EQ(tripped.requested_mode, CouplingMode::kRigid);
    ASSERT_FALSE(tripped.link_healthy);
    ASSERT_EQ(alert(tripped), "link lost: copilot yoke tripped");
  }
  EXPECT_EQ(tripped_law.update(p, cp).torque_pilot, 0.0) << "faded out after release_time";
  EXPECT_EQ(alert(tripped_law.update(p, unhealthy(0.1, PartnerHealth::kDisabled))), "link lost: copilot yoke disabled");
  EXPECT_EQ(alert(tripped_law.update(unhealthy(0, PartnerHealth::kFaulted), cp)), "link lost: pilot yoke faulted");
  EXPECT_EQ(alert(tripped_law.update(unhealthy(0, PartnerHealth::kTripped), yoke(0.1, 0, 0, false))),
            "link lost: pilot yoke tripped, copilot state stale");
  // Healthy again: the requested mode returns after the recovery time, fading in from 0.
  for (int k = 0; k < 19; ++k) ASSERT_FALSE(tripped_law.update(p, cp).link_healthy) << k;
  const auto back = tripped_law.update(p, cp);
  EXPECT_TRUE(back.link_healthy);
  EXPECT_EQ(back.mode, CouplingMode::kRigid);
}

TEST(CouplingLaw, AModeSwitchCrossFadesWithoutAStep) {
  auto c = config();
  c.engage_time = 0.1;  // 100 samples
  c.gains.Kc = 20.0;
  c.gains.Dc = 0.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kRigid);
  const auto p = yoke(0.0, 0, 2.0), cp = yoke(0.5, 0, 10.0);
  for (int k = 0; k < 150; ++k) law.update(p, cp);
  const double rigid = 10.0 + c.gains.sync_stiffness * 0.5, spring = 20.0 * 0.5;
  ASSERT_NEAR(law.update(p, cp).torque_pilot, rigid, 1e-12);
  law.setMode(CouplingMode::kSpring);
  double previous = rigid;
  for (int k = 0; k < 100; ++k) {
    const auto o = law.update(p, cp);
    ASSERT_NEAR(o.torque_pilot, rigid + (spring - rigid) * k / 100.0, 1e-12) << k;
    ASSERT_LE(std::fabs(o.torque_pilot - previous), std::fabs(spring - rigid) / 100.0 + 1e-12) << k;
    previous = o.torque_pilot;
  }
  EXPECT_NEAR(law.update(p, cp).torque_pilot, spring, 1e-12);
}

TEST(CouplingLaw, ALiveGainChangeIsFilteredTowardItsTargetNotStepped) {
  auto c = config();
  c.gain_smoothing_time = 0.2;
  c.gains.Kc = 20.0;
  c.gains.Dc = 0.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kSpring);
  // The yokes 0.1 rad apart, so that Kc = 200 stays within the coupling torque bound (torque_max, 20 N.m): the
  // filter is what is looked at here.
  const auto p = yoke(0.0, 0, 0), cp = yoke(0.1, 0, 0);
  for (int k = 0; k < 10; ++k) law.update(p, cp);
  CouplingGains g = law.gains();
  g.Kc = 200.0;
  ASSERT_TRUE(law.setGains(g));
  EXPECT_EQ(law.gains().Kc, 200.0);          // the target at once
  EXPECT_EQ(law.gainsInForce().Kc, 20.0);    // the gain in force not yet
  const double alpha = 1.0 - std::exp(-kDt / 0.2);
  double previous = 2.0, kc = 20.0, worst_step = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = law.update(p, cp).torque_pilot;
    kc += alpha * (200.0 - kc);
    ASSERT_NEAR(t, kc * 0.1, 1e-9) << k;
    worst_step = std::max(worst_step, std::fabs(t - previous));
    previous = t;
  }
  // 18 N.m in one cycle without the filter; with it at most alpha * 18 N.m (0.09 N.m).
  EXPECT_LE(worst_step, alpha * 18.0 + 1e-9);
  EXPECT_GT(worst_step, 0.9 * alpha * 18.0);
  EXPECT_NEAR(law.gainsInForce().Kc, 200.0, 180.0 * std::exp(-2.0 / 0.2) + 1e-9);
}

TEST(CouplingLaw, GainsBeyondTheirBoundsAreRefusedNamingTheRange) {
  CouplingLaw law(config());
  const struct {
    double CouplingGains::*field;
    double value;
    const char* text;
  } cases[] = {
      {&CouplingGains::sync_stiffness, 50.0, "sync_stiffness = 50: must be in [0, 40] N.m/rad"},
      {&CouplingGains::sync_damping, 6.0, "sync_damping = 6: must be in [0, 5] N.m.s/rad"},
      {&CouplingGains::Kc, 501.0, "Kc = 501: must be in [0, 500] N.m/rad"},
      {&CouplingGains::Dc, -1.0, "Dc = -1: must be in [0, 20] N.m.s/rad"},
      {&CouplingGains::follow_stiffness, 1e9, "follow_stiffness = 1e+09: must be in [0, 200] N.m/rad"},
      {&CouplingGains::follow_torque_max, 11.0, "follow_torque_max = 11: must be in [0, 10] N.m"},
      {&CouplingGains::dual_input_threshold, 0.0, "dual_input_threshold = 0: must be in (0, 20] N.m"},
  };
  for (const auto& tc : cases) {
    CouplingGains g;
    g.*(tc.field) = tc.value;
    std::string why;
    EXPECT_FALSE(law.setGains(g, &why)) << tc.text;
    EXPECT_NE(why.find(tc.text), std::string::npos) << why;
    auto c = config();
    c.gains = g;
    EXPECT_THROW(CouplingLaw{c}, std::invalid_argument) << tc.text;
  }
  EXPECT_EQ(law.gains().Kc, CouplingGains{}.Kc);  // old gains kept
  CouplingGains edge;
  edge.sync_stiffness = 40.0;
  edge.Kc = 500.0;
  EXPECT_TRUE(law.setGains(edge)) << "the bounds themselves are allowed";
}

TEST(CouplingLaw, TheTakeoverThresholdMustStayAboveTheFollowTorqueLimit) {
  auto c = config();  // takeover_threshold 8 N.m
  c.gains.follow_torque_max = 8.0;
  try {
    CouplingLaw law(c);
    ADD_FAILURE() << "follow_torque_max = takeover_threshold accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("follow_torque_max = 8 N.m: must be below takeover_threshold = 8 N.m"),
              std::string::npos) << e.what();
  }
  CouplingLaw law(config());
  CouplingGains g;
  g.follow_torque_max = 9.0;
  std::string why;
  EXPECT_FALSE(law.setGains(g, &why));
  EXPECT_NE(why.find("takeover_threshold"), std::string::npos) << why;
  EXPECT_EQ(law.gains().follow_torque_max, CouplingGains{}.follow_torque_max);
  g.follow_torque_max = 7.9;
  EXPECT_TRUE(law.setGains(g));
}

TEST(CouplingLaw, ReleaseAndGainSmoothingTimesOutsideTheirRangeAreRefused) {
  for (double bad : {-0.1, 1.5, std::nan("")}) {
    auto c = config();
    c.release_time = bad;
    EXPECT_THROW(CouplingLaw{c}, std::invalid_argument) << bad;
  }
  for (double bad : {0.0, 0.005, 11.0}) {
    auto c = config();
    c.gain_smoothing_time = bad;
    try {
      CouplingLaw law(c);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("gain_smoothing_time"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0.01, 10] [s]"), std::string::npos) << e.what();
    }
  }
}

// Issue 18 item 12. Written first, seen failing: a partner whose hw/state carried FAULT_SENSOR (or a rejected
// command, a command timeout) was a healthy partner, and the coupling torque had no bound of its own (rigid
// mode passed a 35 N.m reading of the other yoke straight on).
TEST(CouplingLaw, AnyFaultBitMakesAPartnerUnhealthy) {
  using active_yoke::partnerHealthOf;
  using active_yoke::PartnerStatus;
  PartnerStatus ok;
  ok.drive_enabled = true;
  EXPECT_EQ(partnerHealthOf(ok), PartnerHealth::kHealthy);
  PartnerStatus s = ok;
  s.fault_bits = 32;  // YokeState.FAULT_SENSOR
  EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kSensorFault);
  for (std::uint32_t bit : {1u, 2u, 4u, 8u, 256u}) {  // command timeout, non-finite, unauthorized, clamped, unknown
    s.fault_bits = bit;
    EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kFaulted) << bit;
  }
  s.fault_bits = 16;  // FAULT_SAFETY_TRIP
  EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kTripped);
  s.fault_bits = 128;  // FAULT_VERDICT_STALE
  EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kTripped);
  s.fault_bits = 64 | 32;  // FAULT_DRIVE wins
  EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kFaulted);
  s = ok;
  s.drive_fault = true;
  EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kFaulted);
  s = ok;
  s.drive_enabled = false;
  EXPECT_EQ(partnerHealthOf(s), PartnerHealth::kDisabled);
  EXPECT_STREQ(active_yoke::partnerHealthName(PartnerHealth::kSensorFault), "sensor fault");
}

TEST(CouplingLaw, TheCouplingTorqueIsBoundedAndTheFadeStartsFromTheBoundedTorque) {
  auto c = config();
  c.release_time = 0.05;  // 50 samples
  c.torque_max = 12.0;
  CouplingLaw law(c);
  law.setMode(CouplingMode::kRigid);
  const auto p = yoke(0.0, 0, 3.0);
  for (int k = 0; k < 10; ++k) law.update(p, yoke(0.0, 0, 4.0));
  // The copilot's sensor reads 35 N.m (a fault not flagged yet): the pilot's coupling torque stays at the bound.
  const auto spike = law.update(p, yoke(0.0, 0, 35.0));
  EXPECT_DOUBLE_EQ(spike.torque_pilot, 12.0);
  EXPECT_DOUBLE_EQ(spike.torque_copilot, 3.0);
  // Then flagged: the fade-out starts from the bounded torque, never above it, and not from the faulted reading.
  CouplingYokeInput flagged = yoke(0.0, 0, 35.0);
  flagged.health = PartnerHealth::kSensorFault;
  double previous = 12.0;
  for (int k = 0; k < 60; ++k) {
    const auto o = law.update(p, flagged);
    ASSERT_LE(std::fabs(o.torque_pilot), 12.0) << k;
    ASSERT_LE(o.torque_pilot, previous + 1e-12) << k;
    previous = o.torque_pilot;
    ASSERT_EQ(alert(o), "link lost: copilot yoke sensor fault");
  }
  EXPECT_EQ(previous, 0.0);
}

TEST(CouplingLaw, TheTorqueBoundIsValidated) {
  for (double bad : {0.0, -1.0, 41.0, std::nan("")}) {
    auto c = config();
    c.torque_max = bad;
    try {
      CouplingLaw law(c);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("torque_max"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("(0, 40]"), std::string::npos) << e.what();
    }
  }
}

