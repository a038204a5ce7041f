// Issue 20, item 4 on the running suite (feel_switch.test): the live profile switch. Each switch is blended over
// the new profile's blend_time (FeelState.blend is the smoothstep of the elapsed share, the in-force Ja moves by
// at most the smoothstep's peak slope per cycle: never a step); a refused profile (unsafe, malformed, unknown)
// answers ok = false with the reason (the nearest safe value, the key and its range) and changes nothing.
#include "feel_timeline.h"

#include <string>

#include "active_yoke/ControllerState.h"
#include "active_yoke/SetFeelProfile.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

SetFeelProfile::Response call(const std::string& profile) {
  SetFeelProfile srv;
  srv.request.profile = profile;
  EXPECT_TRUE(ros::service::call("/pilot/controller/set_feel_profile", srv)) << profile;
  return srv.response;
}

// Sim time of the first FeelState naming `profile` after t0, or -1.
double firstWith(const Recorder<FeelState>& feel, const std::string& profile, double t0) {
  for (const auto& m : feel.snapshot())
    if (m->header.stamp.toSec() > t0 && m->profile == profile) return m->header.stamp.toSec();
  return -1.0;
}

double smoothstep(double w) { return w * w * (3.0 - 2.0 * w); }

}  // namespace

TEST(FeelSwitch, BlendedSwitchRefusalsKeepTheOldProfile) {
  ros::NodeHandle nh;
  Recorder<FeelState> feel(nh, "/pilot/controller/feel_state");
  Recorder<ControllerState> ctl(nh, "/pilot/controller/state");
  LockstepGate gate(nh, [&] { return feel.connected() && ctl.connected(); });
  ASSERT_TRUE(ros::service::waitForService("/pilot/controller/set_feel_profile", ros::Duration(kStartTimeout)));
  ASSERT_TRUE(waitCycle(ctl, 2000, kStartTimeout + simBudget(2.0)));
  EXPECT_EQ(feel.last()->profile, "light_aircraft_pitch");
  EXPECT_DOUBLE_EQ(ctl.last()->Ja, 0.15);

  // To transport_pitch by name.
  const double t_ask = ctl.last()->header.stamp.toSec();
  SetFeelProfile::Response r = call("transport_pitch");
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_NE(r.message.find("blended over 1.5 s"), std::string::npos) << r.message;
  double t_switch = -1.0;
  ASSERT_TRUE(waitUntil([&] { return (t_switch = firstWith(feel, "transport_pitch", t_ask)) > 0.0; }, simBudget(2.0)));
  ASSERT_TRUE(waitCycle(ctl, static_cast<std::uint64_t>((t_switch + 3.6) * 1000.0), simBudget(4.0)));

  // The blend: the smoothstep of the elapsed share of 1.5 s (FeelState every 20 ms: 1/75 of the share).
  const auto v = feel.snapshot();
  for (double share : {0.25, 0.5, 0.75}) {
    const auto m = stateAt(v, t_switch + share * 1.5);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->blend, smoothstep(share), 0.03) << "share " << share;
  }
  EXPECT_DOUBLE_EQ(stateAt(v, t_switch + 1.56)->blend, 1.0);
  // Ja in force: 0.15 -> 0.4 through the blend (then the law's own 0.2 s smoothing), at most the smoothstep's
  // peak slope 1.5 x 0.25 / 1.5 s per second, never a step.
  double max_dJa = 0.0, prev = -1.0;
  ControllerState::ConstPtr end;
  for (const auto& [cycle, s] : byCycle(ctl.snapshot())) {
    if (cycle < static_cast<std::uint64_t>(t_ask * 1000.0)) continue;
    if (prev >= 0.0) max_dJa = std::max(max_dJa, std::abs(s->Ja - prev));
    prev = s->Ja;
    end = s;
  }
  EXPECT_LT(max_dJa, 1.5 * 0.25 / 1.5 * 1e-3 * 1.02);
  EXPECT_GT(max_dJa, 0.0);
  EXPECT_NEAR(end->Ja, 0.4, 2e-4);

  // Refused: unsafe (the nearest safe inertia named), malformed (the key, its value, its range), unknown.
  const std::string dir = std::string(ACTIVE_YOKE_SOURCE_DIR) + "/test/ros/feel/";
  r = call(dir + "unsafe_light.yaml");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("nearest safe value: inertia >= "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the old one kept"), std::string::npos) << r.message;
  r = call(dir + "bad_damping.yaml");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("force.damping = -1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("must be"), std::string::npos) << r.message;
  r = call("no_such_profile");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("light_aircraft_pitch"), std::string::npos) << "the shipped profiles named: " << r.message;
  const std::uint64_t k_refused = ctl.last()->cycle;
  ASSERT_TRUE(waitCycle(ctl, k_refused + 500, simBudget(0.5)));
  for (const auto& m : feel.snapshot()) {
    if (m->header.stamp.toSec() < k_refused * 1e-3) continue;
    EXPECT_EQ(m->profile, "transport_pitch");
    EXPECT_DOUBLE_EQ(m->blend, 1.0);
  }
  for (const auto& s : ctl.snapshot()) {
    if (s->cycle >= k_refused) {
      EXPECT_NEAR(s->Ja, 0.4, 2e-4);
    }
  }

  // Back to light_aircraft_pitch by path.
  const double t_back = ctl.last()->header.stamp.toSec();
  r = call(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/profiles/light_aircraft_pitch.yaml");
  EXPECT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(waitUntil([&] { return firstWith(feel, "light_aircraft_pitch", t_back) > 0.0; }, simBudget(2.0)));
  ASSERT_TRUE(waitCycle(ctl, ctl.last()->cycle + 2500, simBudget(2.5)));
  EXPECT_NEAR(ctl.last()->Ja, 0.15, 2e-3);
}

ACTIVE_YOKE_ROSTEST_MAIN("feel_switch_test")
