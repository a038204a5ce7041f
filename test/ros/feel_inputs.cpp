// Issue 20, items 1-3 on the running suite (lockstep, profile:=transport_pitch, feel_inputs.test): the test plays
// the simulator bridge on a sim-time timeline (a message every 20 ms, stamped with its sim time) and reads
// FeelState, ControllerState and the yoke. Each expectation is the profile's own number in closed form:
//   0-0.5 s    no input: the profile at start-up (Ja 0.4), q at q_default 3000 Pa, everything stale
//   0.5-2.5 s  q = 8000 Pa, stall warning, in the air: q filtered (0.5 s) toward 8000, scale to 1.8, shaker on
//   2.5-3.5 s  q = NaN (refused, counted): the last good sample ages, stale after 0.5 s: q back to 3000
//              bumplessly, the shaker off
//   3-7.5 s    autopilot engaged at +0.1 rad: the yoke is back-driven there; the pilot's -4.5 N.m push
//              (scenario, 5.5-6.5 s) overrides it after 0.4 s: "overridden", latched while engaged stays true
//   7.5-8 s    engaged false: "off"
//   8-10 s     engaged at -0.1 rad, then silence: stale after 0.5 s, the back-drive released smoothly
//   12-13 s    trim UP (0.02 rad/s); 13-14 s trim to 0.1 rad (0.2 rad/s); 14-14.5 s UP (a NaN target refused
//              at 14.1 s), then silence: the last UP holds until it is stale (0.5 s), then the neutral stays
#include "feel_timeline.h"

#include <diagnostic_msgs/DiagnosticArray.h>

#include <cstdio>
#include <limits>
#include <string>

#include "active_yoke/ControllerState.h"
#include "active_yoke/FeelAutopilot.h"
#include "active_yoke/FeelFlightState.h"
#include "active_yoke/FeelTrim.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The newest value of a diagnostics key of the pilot's controller, or -1.
double diagnosticValue(const Recorder<diagnostic_msgs::DiagnosticArray>& diag, const std::string& key) {
  const auto v = diag.snapshot();
  for (std::size_t i = v.size(); i-- > 0;) {
    for (const auto& s : v[i]->status) {
      if (s.name.find("controller") == std::string::npos) continue;
      for (const auto& kv : s.values)
        if (kv.key == key) return std::stod(kv.value);
    }
  }
  return -1.0;
}

}  // namespace

TEST(FeelInputs, ProfileScheduleShakerAutopilotOverrideTrimAndStaleness) {
  ros::NodeHandle nh;
  Recorder<FeelState> feel(nh, "/pilot/controller/feel_state");
  Recorder<ControllerState> ctl(nh, "/pilot/controller/state");
  Recorder<YokeState> yoke(nh, "/pilot/hw/state");
  Recorder<diagnostic_msgs::DiagnosticArray> diag(nh, "/diagnostics");
  ros::Publisher flight_pub = nh.advertise<FeelFlightState>("/pilot/feel/flight_state", 16);
  ros::Publisher ap_pub = nh.advertise<FeelAutopilot>("/pilot/feel/autopilot", 16);
  ros::Publisher trim_pub = nh.advertise<FeelTrim>("/pilot/feel/trim", 16);

  SimTimeline timeline(nh, 20, [&](long t, const ros::Time& stamp) {
    if (t >= 500 && t < 3500) {
      FeelFlightState f;
      f.header.stamp = stamp;
      f.dynamic_pressure = t < 2500 ? 8000.0 : kNaN;
      f.airspeed = 100.0;
      f.stall_warning = true;
      f.on_ground = false;
      flight_pub.publish(f);
    }
    if (t >= 3000 && t < 10000) {
      FeelAutopilot a;
      a.header.stamp = stamp;
      a.engaged = t < 7500 || t >= 8000;
      a.position = t < 8000 ? 0.1 : -0.1;
      ap_pub.publish(a);
    }
    if (t >= 12000 && t < 14500) {
      FeelTrim m;
      m.header.stamp = stamp;
      m.command = (t < 13000 || t >= 14000) ? FeelTrim::UP : FeelTrim::NONE;
      m.has_target = t >= 13000 && t < 14000;
      m.target = 0.1;
      if (t == 14100) {
        m.has_target = true;
        m.target = kNaN;  // refused: the previous UP stays in force
      }
      trim_pub.publish(m);
    }
  });
  LockstepGate gate(nh, [&] {
    return feel.connected() && ctl.connected() && yoke.connected() && flight_pub.getNumSubscribers() > 0 &&
           ap_pub.getNumSubscribers() > 0 && trim_pub.getNumSubscribers() > 0;
  });
  ASSERT_TRUE(waitUntil([&] {
    auto m = feel.last();
    return m && m->header.stamp.toSec() >= 16.5;
  }, kStartTimeout + simBudget(16.5))) << "FeelState did not reach t = 16.5 s";
  const auto v = feel.snapshot();
  auto at = [&](double t) {
    auto m = stateAt(v, t);
    if (!m) ADD_FAILURE() << "no FeelState by t = " << t;
    return m ? *m : FeelState();
  };

  // Start-up: the profile, its Ja, its default schedule point; no input yet.
  FeelState s = at(0.45);
  EXPECT_EQ(s.profile, "transport_pitch");
  EXPECT_FALSE(s.on_safe_profile);
  EXPECT_TRUE(s.flight_stale && s.autopilot_stale && s.trim_stale);
  EXPECT_DOUBLE_EQ(s.dynamic_pressure, 3000.0);
  EXPECT_DOUBLE_EQ(s.gradient_scale, 1.0);
  EXPECT_EQ(s.autopilot, "off");
  {
    const auto c = byCycle(ctl.snapshot());
    ASSERT_TRUE(c.count(450));
    EXPECT_DOUBLE_EQ(c.at(450)->Ja, 0.4) << "the profile's inertia is the start-up Ja";
  }

  // q scheduling: 8000 Pa from about 0.5 s, filtered with 0.5 s: at 2.48 s q = 8000 - 5000 exp(-1.98 / 0.5),
  // within a few cycles of the input's arrival; the table gives 1 + 0.8 (q - 3000) / 5000.
  s = at(2.48);
  const double q248 = 8000.0 - 5000.0 * std::exp(-1.98 / 0.5);
  EXPECT_NEAR(s.dynamic_pressure, q248, 30.0);
  EXPECT_NEAR(s.gradient_scale, 1.0 + 0.8 * (s.dynamic_pressure - 3000.0) / 5000.0, 1e-9);
  EXPECT_NEAR(s.damping_scale, 1.0 + 0.4 * (s.dynamic_pressure - 3000.0) / 5000.0, 1e-9);
  EXPECT_FALSE(s.flight_stale);
  // Stall warning in the air: the shaker is on, its torque oscillates.
  EXPECT_DOUBLE_EQ(s.shaker_level, 1.0);
  double cue_max = 0.0;
  for (const auto& m : v)
    if (m->header.stamp.toSec() > 1.0 && m->header.stamp.toSec() < 2.5) cue_max = std::max(cue_max, std::abs(m->cue_torque));
  EXPECT_GT(cue_max, 0.1) << "the shaker's 0.5 N.m should show in the sampled cue torque";

  // From 2.5 s only NaN q: refused, so the sample of 2.48 s ages: fresh until 2.98 s, stale after.
  EXPECT_FALSE(at(2.9).flight_stale);
  EXPECT_TRUE(at(3.06).flight_stale);
  EXPECT_TRUE(at(3.3).flight_stale);
  EXPECT_DOUBLE_EQ(at(3.3).shaker_level, 0.0) << "release_time 0.1 s after the stale link";
  EXPECT_DOUBLE_EQ(at(3.3).cue_torque, 0.0);
  // Back to q_default = 3000 through the filter: at 5.48 s within 3000 + 5000 exp(-2.5 / 0.5) = 3034.
  s = at(5.48);
  EXPECT_NEAR(s.dynamic_pressure, 3000.0, 60.0);
  EXPECT_GT(s.dynamic_pressure, 3000.0);
  // Bumpless: per 20 ms the scale moves at most 0.8 / 5000 x (5000 / 0.5 Pa/s) x 0.02 s = 0.032.
  EXPECT_LT(maxStep(v, 2.5, 5.5, [](const FeelState& m) { return m.gradient_scale; }), 0.035);
  ASSERT_TRUE(waitUntil([&] { return diagnosticValue(diag, "feel refused flight states (non-finite, out of range)") >= 50; }, 30.0))
      << "the 50 NaN flight states were not counted";

  // Autopilot back-drive to +0.1 rad from 3 s: engaged, the neutral there and the free yoke with it (within the
  // friction band 0.08 N.m / 8 N.m/rad = 0.01 rad).
  s = at(5.4);
  EXPECT_EQ(s.autopilot, "engaged");
  EXPECT_NEAR(s.neutral, 0.1, 1e-3);
  EXPECT_NEAR(s.autopilot_weight, 1.0, 1e-9);
  {
    const auto y = byCycle(yoke.snapshot());
    ASSERT_TRUE(y.count(5400));
    EXPECT_NEAR(y.at(5400)->theta_y, 0.1, 0.015) << "the yoke should be back-driven to the autopilot's position";
  }
  // The push from 5.5 s: overridden after override_time 0.4 s at the earliest (the force filter, and the arm's
  // damping while the yoke moves, delay it), and while the 1 s push lasts.
  double t_override = -1.0;
  for (const auto& m : v) {
    if (m->header.stamp.toSec() > 5.0 && m->autopilot == "overridden") {
      t_override = m->header.stamp.toSec();
      break;
    }
  }
  RecordProperty("t_override", std::to_string(t_override));  // the report's figure
  std::printf("override reported at t = %.3f s (push from 5.5 s)\n", t_override);
  EXPECT_GT(t_override, 5.5 + 0.4 - 1e-9);
  EXPECT_LT(t_override, 6.5);
  EXPECT_EQ(at(7.4).autopilot, "overridden") << "latched while the autopilot stays engaged";
  // Released like a disengagement: the weight falls to 0 over engage_time (1 s).
  EXPECT_NEAR(at(t_override + 1.04).autopilot_weight, 0.0, 1e-9);
  EXPECT_EQ(at(7.96).autopilot, "off");
  // Re-engaged at -0.1 rad from 8 s, then silence from 10 s: stale at 10.48 s, released smoothly to the trim.
  s = at(9.96);
  EXPECT_EQ(s.autopilot, "engaged");
  EXPECT_NEAR(s.neutral, -0.1, 1e-3);
  EXPECT_FALSE(at(10.4).autopilot_stale);
  EXPECT_TRUE(at(10.56).autopilot_stale);
  s = at(11.9);
  EXPECT_EQ(s.autopilot, "off");
  EXPECT_NEAR(s.neutral, s.trim_neutral, 1e-6);
  // A release as fast as the engagement (engage_time 1 s, smoothstep): at most 1.5 x 0.1 rad / 1 s x 0.02 s;
  // a step would be 0.1 rad.
  EXPECT_LT(maxStep(v, 9.9, 11.9, [](const FeelState& m) { return m.neutral; }), 0.0035);

  // Trim UP 12-13 s at 0.02 rad/s: 0.02 rad (a cycle or two of arrival either side).
  EXPECT_NEAR(at(12.98).trim_neutral, 0.02 * 0.98, 5e-5);
  // To 0.1 rad at jump_rate 0.2 rad/s: there after 0.4 s.
  EXPECT_NEAR(at(13.5).trim_neutral, 0.1, 1e-12);
  EXPECT_LT(maxStep(v, 12.9, 13.6, [](const FeelState& m) { return m.trim_neutral; }), 0.2 * 0.02 * 1.05);
  // UP from 14 s; the last UP (14.48 s) counts until it is stale (14.98 s): 0.98 s of trim up in all.
  s = at(15.1);
  EXPECT_TRUE(s.trim_stale);
  EXPECT_NEAR(s.trim_neutral, 0.1 + 0.02 * 0.98, 2e-4);
  EXPECT_DOUBLE_EQ(at(16.4).trim_neutral, s.trim_neutral) << "a stale trim command must stop";
  ASSERT_TRUE(waitUntil([&] { return diagnosticValue(diag, "feel refused trim commands (non-finite, bad command)") >= 1; }, 30.0))
      << "the NaN trim target was not counted";
}

ACTIVE_YOKE_ROSTEST_MAIN("feel_inputs_test")
