// FeelRuntime: the hand-offs from the node's non-real-time side to the loop (inputs, profile switch), each
// against what it must do: a refused input is counted and never reaches the feel, so a sender of nothing but
// garbage goes stale; a requested profile is selected at the next cycle and blended (force and Ja), never a
// step; a stale link returns the filtered q to the profile's q_default (closed form) and closes the cues; the
// loop side allocates nothing; a writer thread racing the loop never shows it a torn sample.
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "active_yoke/core/feel/feel_runtime.h"
#include "allocation_counter.h"

namespace active_yoke {
namespace {

constexpr double T = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

FeelProfile scheduled() {
  FeelProfile p = linearProfile(0.4, 1.0, 10.0, "scheduled");
  p.schedule.filter_time = 0.5;
  p.schedule.q_default = 3000.0;
  p.schedule.count = 2;
  p.schedule.points[0] = {0.0, 0.5, 1.0};
  p.schedule.points[1] = {8000.0, 2.0, 1.0};
  p.shaker.enabled = true;
  p.shaker.frequency_hz = 14.0;
  p.shaker.amplitude = 0.5;
  p.shaker.phase = CuePhase::kAir;
  p.blend_time = 0.5;
  return p;
}

FeelSystemConfig config() {
  FeelSystemConfig c;
  c.flight_max_age = c.autopilot_max_age = c.trim_max_age = 0.2;
  c.fallback_on_stale_link = false;
  return c;
}

FlightStateSample flight(double t, double q, bool stall = false) {
  FlightStateSample s;
  s.stamp = t;
  s.dynamic_pressure = q;
  s.stall_warning = stall;
  s.on_ground = false;
  return s;
}

TEST(FeelRuntime, RefusedInputsAreCountedAndNeverReachTheFeel) {
  FeelRuntime rt(scheduled(), scheduled(), config());
  EXPECT_EQ(rt.offerFlightState(flight(0.0, kNaN)) != nullptr, true);
  EXPECT_NE(rt.offerFlightState(flight(0.0, -1.0)), nullptr);
  FlightStateSample b = flight(0.0, 100.0);
  b.buffet = 1.5;
  EXPECT_NE(rt.offerFlightState(b), nullptr);
  EXPECT_EQ(rt.refusedFlightStates(), 3u);
  AutopilotSample a;
  a.engaged = true;
  a.position = std::numeric_limits<double>::infinity();
  EXPECT_NE(rt.offerAutopilot(a), nullptr);
  EXPECT_EQ(rt.refusedAutopilots(), 1u);
  TrimSample tr;
  tr.trim.has_target = true;
  tr.trim.target = kNaN;
  EXPECT_NE(rt.offerTrim(tr), nullptr);
  tr.trim.has_target = false;
  tr.trim.command = static_cast<TrimCommand>(3);
  EXPECT_STREQ(rt.offerTrim(tr), "command must be UP (1), NONE (0) or DOWN (-1)");
  EXPECT_EQ(rt.refusedTrims(), 2u);
  rt.update(0.0, 0.0, 0.0);
  // Nothing was taken: every group is still "never received".
  EXPECT_TRUE(rt.status().flight_stale);
  EXPECT_TRUE(rt.status().autopilot_stale);
  EXPECT_TRUE(rt.status().trim_stale);

  // A good sample at t = 0, then garbage only: the good one ages and goes stale after max_age.
  ASSERT_EQ(rt.offerFlightState(flight(0.0, 8000.0)), nullptr);
  int k_stale = -1;
  for (int k = 0; k < 400; ++k) {
    if (k > 0) {
      EXPECT_NE(rt.offerFlightState(flight(k * T, kNaN)), nullptr);
    }
    rt.update(k * T, 0.0, 0.0);
    if (k_stale < 0 && rt.status().flight_stale) k_stale = k;
  }
  EXPECT_NEAR(k_stale, 201, 1);  // fresh while now - stamp <= 0.2 s
  EXPECT_EQ(rt.refusedFlightStates(), 3u + 399u);
}

TEST(FeelRuntime, StaleLinkReturnsQToTheDefaultPointBumplesslyAndStopsTheShaker) {
  FeelRuntime rt(scheduled(), scheduled(), config());
  int k = 0;
  for (; k < 3000; ++k) {
    rt.offerFlightState(flight(k * T, 8000.0, true));
    rt.update(k * T, 0.0, 0.0);
  }
  // 3 s of q = 8000 from q_default = 3000 through the 0.5 s filter.
  const double q3 = 8000.0 - 5000.0 * std::exp(-3.0 / 0.5);
  EXPECT_NEAR(rt.status().q, q3, 1.0);
  EXPECT_EQ(rt.status().shaker_level, 1.0);
  // The link stops at t = 2.999 s; stale from 3.2 s: q filters back to 3000 (closed form), the shaker fades out.
  double prev = rt.status().gradient_scale, max_step = 0.0;
  const int k_last = k - 1;
  for (; k < 6200; ++k) {
    rt.update(k * T, 0.0, 0.0);
    max_step = std::max(max_step, std::abs(rt.status().gradient_scale - prev));
    prev = rt.status().gradient_scale;
  }
  const int k_stale = k_last + 201;
  const double q_stale = 8000.0 - (8000.0 - q3) * std::exp(-(k_stale - k_last) * T / 0.5);
  const double q_end = 3000.0 + (q_stale - 3000.0) * std::exp(-(6199 - k_stale + 1) * T / 0.5);
  EXPECT_TRUE(rt.status().flight_stale);
  EXPECT_NEAR(rt.status().q, q_end, 2.0);
  EXPECT_EQ(rt.status().shaker_level, 0.0);
  EXPECT_EQ(rt.status().cue_torque, 0.0);
  // Bumpless: the scale's largest step per cycle is the filter's, (slope 1.5/8000 per Pa) x 5000 Pa x T / 0.5.
  EXPECT_LT(max_step, 1.5 / 8000.0 * 5000.0 * T / 0.5 * 1.01);
}

TEST(FeelRuntime, RequestedProfileIsBlendedInForceAndInertia) {
  FeelRuntime rt(scheduled(), scheduled(), config());
  const double theta = 0.1, omega = 0.0;
  rt.update(0.0, theta, 0.0);
  const double f0 = rt.system().evaluate(theta, omega).force;
  FeelProfile stiff = linearProfile(1.0, 2.0, 30.0, "stiff");
  stiff.blend_time = 0.5;
  stiff.schedule.q_default = 3000.0;  // no link: q stays at the same default point, the old side's force constant
  rt.requestProfile(stiff);
  EXPECT_EQ(rt.switchesApplied(), 0u);  // taken by the loop, not by the request
  double prev_f = f0, prev_j = rt.inertia(), max_df = 0.0, max_dj = 0.0;
  for (int k = 1; k < 1000; ++k) {
    rt.update(k * T, theta, 0.0);
    const double f = rt.system().evaluate(theta, omega).force, j = rt.inertia();
    max_df = std::max(max_df, std::abs(f - prev_f));
    max_dj = std::max(max_dj, std::abs(j - prev_j));
    prev_f = f;
    prev_j = j;
  }
  EXPECT_EQ(rt.switchesApplied(), 1u);
  EXPECT_STREQ(rt.status().profile, "stiff");
  EXPECT_NEAR(prev_f, 30.0 * theta, 1e-12);
  EXPECT_DOUBLE_EQ(rt.inertia(), 1.0);
  // The smoothstep's peak slope 1.5 / blend_time.
  EXPECT_LT(max_df, 1.5 * std::abs(30.0 * theta - f0) * T / 0.5 * 1.01);
  EXPECT_LT(max_dj, 1.5 * (1.0 - 0.4) * T / 0.5 * 1.01);
  EXPECT_GT(max_dj, 1.5 * (1.0 - 0.4) * T / 0.5 * 0.9);  // it did blend, not step
}

TEST(FeelRuntime, TheLoopSideIsAllocationFree) {
  FeelRuntime rt(scheduled(), scheduled(), config());
  FeelProfile other = scheduled();
  setProfileName(other, "other");
  rt.offerFlightState(flight(0.0, 5000.0, true));
  rt.update(0.0, 0.0, 0.0);
  rt.requestProfile(other);
  g_allocations = 0;
  g_counting = true;
  for (int k = 1; k < 2000; ++k) {
    rt.update(k * T, 0.05, 1.0);
    (void)rt.system().evaluate(0.05, 0.0);
    (void)rt.inertia();
    (void)rt.status();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(rt.switchesApplied(), 1u);
}

TEST(FeelRuntime, AWriterRacingTheLoopNeverShowsATornSample) {
  // The writer offers autopilot samples whose position encodes the stamp (position = stamp / 1000); a torn copy
  // would pair one sample's stamp with another's position, and the neutral the feel follows would not be one
  // the writer sent. The loop checks the pairing through what it takes.
  FeelRuntime rt(scheduled(), scheduled(), config());
  std::atomic<bool> stop{false};
  std::atomic<long> written{0};
  std::thread writer([&] {
    for (long i = 1; !stop.load(); ++i) {
      written.store(i);
      AutopilotSample a;
      a.stamp = static_cast<double>(i);
      a.engaged = true;
      a.position = a.stamp / 1000.0;
      rt.offerAutopilot(a);
      FlightStateSample f = flight(a.stamp, static_cast<double>(i % 9000));
      f.buffet = (i % 2) ? 0.25 : 0.75;
      f.ground_roll = (i % 2) ? 0.25 : 0.75;  // a torn one would pair 0.25 with 0.75
      rt.offerFlightState(f);
    }
  });
  long torn = 0, taken = 0;
  double last_stamp = 0.0;
  // Until the loop has taken 200 different samples (a loaded machine may run both threads on one core: the loop
  // yields each cycle so that they interleave), at most 5e6 cycles.
  for (long k = 0; k < 5000000 && taken < 200; ++k) {
    std::this_thread::yield();
    rt.update(k * T, 0.0, 0.0);
    const FeelInputs& in = rt.inputs();
    if (!std::isfinite(in.autopilot_stamp)) continue;
    if (in.autopilot_position != in.autopilot_stamp / 1000.0) ++torn;
    if (std::isfinite(in.flight_stamp) && in.buffet != in.ground_roll) ++torn;
    EXPECT_GE(in.autopilot_stamp, last_stamp);  // never an older sample after a newer one
    if (in.autopilot_stamp != last_stamp) ++taken;
    last_stamp = in.autopilot_stamp;
  }
  stop.store(true);
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_GE(taken, 200) << "written " << written.load();  // the loop did see the samples change under it
  EXPECT_EQ(rt.refusedAutopilots(), 0u);
  EXPECT_EQ(rt.refusedFlightStates(), 0u);
}

}  // namespace
}  // namespace active_yoke
