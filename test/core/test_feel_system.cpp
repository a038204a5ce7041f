// Trim, autopilot back-drive, q schedule, cues, profile blending and staleness of the feel system, each against
// what it must do in closed form (rates, times, RMS, no force step).
#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/feel/feel_system.h"

namespace active_yoke {
namespace {

constexpr double T = 1e-3;

TEST(FeelTrim, RateJumpAndRelease) {
  TrimConfig c;
  c.rate = 0.04;
  c.jump_rate = 0.4;
  c.release_time = 0.02;
  Trim trim(c);
  TrimInput up;
  up.command = TrimCommand::kUp;
  for (int k = 0; k < 2500; ++k) trim.update(T, up, 0.0);
  EXPECT_NEAR(trim.neutral(), 0.04 * 2.5, 1e-12);  // the trim rate, exactly
  TrimInput down;
  down.command = TrimCommand::kDown;
  for (int k = 0; k < 500; ++k) trim.update(T, down, 0.0);
  EXPECT_NEAR(trim.neutral(), 0.08, 1e-12);
  // A commanded position is reached at jump_rate, never in one step.
  TrimInput go;
  go.has_target = true;
  go.target = -0.12;
  double max_step = 0.0, prev = trim.neutral();
  trim.update(T, go, 0.0);
  for (int k = 0; k < 1000; ++k) {
    max_step = std::max(max_step, std::abs(trim.neutral() - prev));
    prev = trim.neutral();
    trim.update(T, TrimInput{}, 0.0);
  }
  EXPECT_NEAR(trim.neutral(), -0.12, 1e-12);
  EXPECT_LE(max_step, 0.4 * T * (1.0 + 1e-12));
  // Release: the neutral follows the held yoke (time constant 0.02 s) and stays there afterwards.
  TrimInput rel;
  rel.release = true;
  for (int k = 0; k < 200; ++k) trim.update(T, rel, 0.25);
  EXPECT_NEAR(trim.neutral(), 0.25 + (-0.12 - 0.25) * std::exp(-0.2 / 0.02), 1e-9);
  for (int k = 0; k < 100; ++k) trim.update(T, TrimInput{}, 0.0);
  EXPECT_NEAR(trim.neutral(), 0.25, 2e-5);
  // The trim range holds.
  for (int k = 0; k < 20000; ++k) trim.update(T, up, 0.0);
  EXPECT_EQ(trim.neutral(), c.neutral_max);
}

TEST(FeelAutopilot, FollowsSmoothlyAndAnOverrideIsLatchedUntilReEngaged) {
  AutopilotConfig c;
  c.max_rate = 0.2;
  c.smoothing_time = 0.05;
  c.engage_time = 0.5;
  c.override_force = 3.0;
  c.override_time = 0.3;
  c.force_filter_time = 0.02;
  AutopilotBackdrive ap(c);
  double prev_neutral = 0.0, max_step = 0.0;
  for (int k = 0; k < 3000; ++k) {
    ap.update(T, true, 0.3, 0.0, 0.0);
    max_step = std::max(max_step, std::abs(ap.neutral(0.0) - prev_neutral));
    prev_neutral = ap.neutral(0.0);
  }
  EXPECT_EQ(ap.state(), AutopilotState::kEngaged);
  EXPECT_NEAR(ap.neutral(0.0), 0.3, 1e-6);
  // No step: the neutral moves at most at max_rate plus the engagement blend's |command - trim| / engage_time.
  EXPECT_LE(max_step, (0.2 + 0.3 / 0.5) * T + 1e-12);
  EXPECT_GT(max_step, 0.2 * T);  // the bound is not vacuous: the blend does add to the rate
  // A force below the threshold, or above it for less than override_time, does not disengage.
  for (int k = 0; k < 2000; ++k) ap.update(T, true, 0.3, 2.9, 0.3);
  for (int k = 0; k < 200; ++k) ap.update(T, true, 0.3, 5.0, 0.3);
  for (int k = 0; k < 200; ++k) ap.update(T, true, 0.3, 0.0, 0.3);
  EXPECT_EQ(ap.state(), AutopilotState::kEngaged);
  // Above it for override_time (+ the filter's rise): overridden, and the neutral goes back to the trim.
  int k_over = -1;
  for (int k = 0; k < 1000; ++k) {
    ap.update(T, true, 0.3, -5.0, 0.3);
    if (k_over < 0 && ap.overridden()) k_over = k;
  }
  ASSERT_GE(k_over, 0);
  // filtered force crosses 3 at t = -0.02 ln(1 - 3/5) = 18.3 ms, then 0.3 s.
  EXPECT_NEAR(k_over * T, 0.3 + 0.02 * std::log(5.0 / 2.0), 3e-3);
  EXPECT_EQ(ap.weight(), 0.0);
  // Latched while engaged stays true, the force gone.
  for (int k = 0; k < 1000; ++k) ap.update(T, true, 0.3, 0.0, 0.0);
  EXPECT_EQ(ap.state(), AutopilotState::kOverridden);
  EXPECT_EQ(ap.weight(), 0.0);
  // Re-engaged (false then true): follows again, from where the yoke is.
  ap.update(T, false, 0.3, 0.0, 0.0);
  EXPECT_EQ(ap.state(), AutopilotState::kOff);
  ap.update(T, true, 0.3, 0.0, 0.0);
  EXPECT_EQ(ap.state(), AutopilotState::kEngaged);
}

TEST(FeelSchedule, InterpolatesAndIsBumpless) {
  QScheduleConfig c;
  c.count = 3;
  c.points[0] = {1000.0, 1.0, 1.0};
  c.points[1] = {3000.0, 2.0, 1.5};
  c.points[2] = {8000.0, 4.0, 2.0};
  c.filter_time = 0.5;
  ASSERT_FALSE(checkSchedule(c));
  EXPECT_DOUBLE_EQ(scheduleAt(c, 500.0).gradient, 1.0);
  EXPECT_DOUBLE_EQ(scheduleAt(c, 2000.0).gradient, 1.5);
  EXPECT_DOUBLE_EQ(scheduleAt(c, 5500.0).damping, 1.75);
  EXPECT_DOUBLE_EQ(scheduleAt(c, 1e6).gradient, 4.0);
  QSchedule s(c);
  // A step of q from 0 to 8000 Pa: q follows 8000 (1 - exp(-t / 0.5)), the scale moves continuously.
  double prev = s.scales().gradient, max_step = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    s.update(T, 8000.0);
    max_step = std::max(max_step, std::abs(s.scales().gradient - prev));
    prev = s.scales().gradient;
  }
  EXPECT_NEAR(s.filteredQ(), 8000.0 * (1.0 - std::exp(-1.0 / 0.5)), 1e-6);
  EXPECT_LT(max_step, 0.01);  // the table's steepest slope x the filter's largest q step: 4e-4 x 16 = 6.4e-3
  s.update(T, std::nan(""));  // a non-finite q holds
  EXPECT_NEAR(s.filteredQ(), 8000.0 * (1.0 - std::exp(-1.0 / 0.5)), 1e-6);
  c.points[1].q = 500.0;  // not increasing
  auto why = checkSchedule(c);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("schedule.points[1].q = 500"), std::string::npos) << *why;
}

TEST(FeelCues, ShakerGatedFadedAndAtItsFrequency) {
  ShakerConfig c;
  c.enabled = true;
  c.frequency_hz = 20.0;
  c.amplitude = 0.6;
  c.attack_time = 0.05;
  c.release_time = 0.1;
  StickShaker shaker(c);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(shaker.update(T, false), 0.0);
  std::vector<double> y;
  double max_step = 0.0, prev = 0.0;
  for (int k = 0; k < 1000; ++k) {
    y.push_back(shaker.update(T, true));
    max_step = std::max(max_step, std::abs(y.back() - prev));
    prev = y.back();
  }
  double peak = 0.0;
  for (std::size_t k = 500; k < y.size(); ++k) peak = std::max(peak, std::abs(y[k]));
  EXPECT_NEAR(peak, 0.6, 0.6 * 0.01);
  EXPECT_LT(max_step, 0.6 * 2.0 * M_PI * 20.0 * T * 1.05 + 0.6 * T / 0.05);  // a sine's slope, no step
  // Frequency: the number of upward zero crossings over the last 0.5 s.
  int ups = 0;
  for (std::size_t k = 501; k < y.size(); ++k) ups += (y[k - 1] < 0.0 && y[k] >= 0.0);
  EXPECT_NEAR(ups, 10, 1);
  // Released: fades to exactly 0 within release_time.
  for (int k = 0; k < 100; ++k) shaker.update(T, false);
  EXPECT_EQ(shaker.level(), 0.0);
  EXPECT_EQ(shaker.update(T, false), 0.0);
}

TEST(FeelCues, BandLimitedVibrationHasItsRmsAndBand) {
  VibrationConfig c;
  c.enabled = true;
  c.center_hz = 12.0;
  c.bandwidth_hz = 6.0;
  c.rms = 0.3;
  c.attack_time = 1e-3;
  BandLimitedVibration v(c, T);
  // The closed-form variance against the brute-force sum of the squared impulse response.
  double b0, a1, a2;
  v.coefficients(&b0, &a1, &a2);
  double s = 0.0, x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (int n = 0; n < 400000; ++n) {
    const double x = n == 0 ? 1.0 : 0.0;
    const double y = b0 * x - b0 * x2 - a1 * y1 - a2 * y2;
    x2 = x1; x1 = x; y2 = y1; y1 = y;
    s += y * y;
  }
  EXPECT_NEAR(v.noiseGain(), 1.0 / std::sqrt(s), 1e-9 / std::sqrt(s));
  // A long run: RMS at intensity 1, and the band: a Goertzel-like power at the centre far above 5x the centre.
  const int n = 200000;
  double sum2 = 0.0;
  std::vector<double> y(n);
  for (int k = 0; k < n; ++k) {
    y[k] = v.update(T, 1.0, true);
    if (k > 1000) sum2 += y[k] * y[k];
  }
  EXPECT_NEAR(std::sqrt(sum2 / (n - 1001)), 0.3, 0.3 * 0.03);
  auto power = [&](double f) {
    std::complex<double> acc = 0.0;
    double total = 0.0;
    for (int blk = 0; blk + 2000 <= n; blk += 2000) {  // averaged 2 s periodograms
      acc = 0.0;
      for (int k = 0; k < 2000; ++k) acc += y[blk + k] * std::exp(std::complex<double>(0.0, -2.0 * M_PI * f * k * T));
      total += std::norm(acc);
    }
    return total;
  };
  EXPECT_GT(power(12.0), 50.0 * power(60.0));
  EXPECT_GT(power(12.0), 20.0 * power(2.0));
  // Gate closed: fades to exactly 0.
  c.release_time = 0.05;
  v.configure(c, T);
  for (int k = 0; k < 100; ++k) v.update(T, 1.0, true);
  for (int k = 0; k < 60; ++k) v.update(T, 1.0, false);
  EXPECT_EQ(v.update(T, 1.0, false), 0.0);
}

FeelProfile light() {
  FeelProfile p = linearProfile(0.3, 0.5, 6.0, "light");
  p.force.breakout = {0.8, 0.8, 0.005};
  p.blend_time = 0.5;
  p.shaker.enabled = true;
  p.shaker.amplitude = 0.4;
  return p;
}

TEST(FeelSystemTest, ProfileSwitchIsBlendedWithoutAForceStep) {
  FeelSystemConfig fc;
  fc.fallback_on_stale_link = false;
  FeelProfile stiff = linearProfile(0.3, 2.0, 30.0, "stiff");
  stiff.blend_time = 0.4;
  FeelSystem sys(light(), linearProfile(1.0, 0.44, 1.0, "safe"), fc);
  const double theta = 0.2, omega = 0.1;
  for (int k = 0; k < 10; ++k) sys.update(k * T, FeelInputs{}, theta, 0.0);
  const double f0 = sys.evaluate(theta, omega).force;
  ASSERT_FALSE(sys.select(stiff));
  double prev = f0, max_step = 0.0;
  int k_done = -1;
  for (int k = 10; k < 1000; ++k) {
    sys.update(k * T, FeelInputs{}, theta, 0.0);
    const double f = sys.evaluate(theta, omega).force;
    max_step = std::max(max_step, std::abs(f - prev));
    prev = f;
    if (k_done < 0 && !sys.blending()) k_done = k;
  }
  const double f1 = 2.0 * omega + 30.0 * theta;
  EXPECT_NEAR(prev, f1, 1e-12);
  // Smoothstep over 0.4 s: the largest step is 1.5 |f1 - f0| T / 0.4 (its peak slope), far from a jump.
  EXPECT_LT(max_step, 1.5 * std::abs(f1 - f0) * T / 0.4 * 1.01);
  EXPECT_NEAR((k_done - 10) * T, 0.4, 2e-3);
  EXPECT_STREQ(sys.status().profile, "stiff");
  // A bad profile is refused with the reason and nothing changes.
  FeelProfile bad = stiff;
  bad.force.damping = -1.0;
  auto why = sys.select(bad);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("force.damping = -1"), std::string::npos);
  sys.update(1.0, FeelInputs{}, theta, 0.0);
  EXPECT_FALSE(sys.blending());
}

TEST(FeelSystemTest, StaleLinkFadesToTheSafeProfileAndStopsTheShaker) {
  FeelSystem sys(light(), linearProfile(1.0, 0.44, 1.0, "safe"));
  FeelInputs in;
  in.on_ground = false;
  in.stall_warning = true;
  // No link yet: the safe profile.
  sys.update(0.0, in, 0.0, 0.0);
  EXPECT_TRUE(sys.status().on_safe_profile);
  // The link comes: blended to the selected profile; the shaker runs.
  for (int k = 1; k < 2000; ++k) {
    in.flight_stamp = k * T;
    sys.update(k * T, in, 0.0, 0.0);
  }
  EXPECT_FALSE(sys.status().on_safe_profile);
  EXPECT_STREQ(sys.status().profile, "light");
  EXPECT_EQ(sys.status().shaker_level, 1.0);
  // Stamps stop at t = 2 s: after max_age (0.2 s) the link is stale: the cue fades to 0, the safe profile in.
  double prev = sys.evaluate(0.1, 0.0).force - sys.status().cue_torque * 0.0, max_step = 0.0;
  for (int k = 2000; k < 4000; ++k) {
    sys.update(k * T, in, 0.1, 0.0);
    const double f = sys.evaluate(0.1, 0.0).force + sys.status().cue_torque;  // the law without the cue
    max_step = std::max(max_step, std::abs(f - prev));
    prev = f;
  }
  EXPECT_TRUE(sys.status().flight_stale);
  EXPECT_TRUE(sys.status().on_safe_profile);
  EXPECT_EQ(sys.status().cue_torque, 0.0);
  EXPECT_EQ(sys.status().shaker_level, 0.0);
  EXPECT_NEAR(sys.evaluate(0.1, 0.0).force, 1.0 * 0.1, 1e-12);
  EXPECT_LT(max_step, 0.05);
}

TEST(FeelSystemTest, ShakerIsGatedByPhaseAndStallWarning) {
  FeelSystem sys(light(), linearProfile(1.0, 0.44, 1.0, "safe"));
  FeelInputs in;
  in.on_ground = true;  // the shaker is an air cue
  in.stall_warning = true;
  for (int k = 0; k < 2000; ++k) {
    in.flight_stamp = k * T;
    sys.update(k * T, in, 0.0, 0.0);
    EXPECT_EQ(sys.status().cue_torque, 0.0);
  }
  in.on_ground = false;
  in.stall_warning = false;
  for (int k = 2000; k < 2500; ++k) {
    in.flight_stamp = k * T;
    sys.update(k * T, in, 0.0, 0.0);
    EXPECT_EQ(sys.status().cue_torque, 0.0);
  }
  in.stall_warning = true;
  double peak = 0.0;
  for (int k = 2500; k < 3000; ++k) {
    in.flight_stamp = k * T;
    sys.update(k * T, in, 0.0, 0.0);
    peak = std::max(peak, std::abs(sys.status().cue_torque));
  }
  EXPECT_NEAR(peak, 0.4, 0.01);
}

TEST(FeelSystemTest, AutopilotMovesTheNeutralAndAStaleCommandReleasesIt) {
  FeelSystemConfig fc;
  fc.fallback_on_stale_link = false;
  FeelSystem sys(light(), linearProfile(1.0, 0.44, 1.0, "safe"), fc);
  FeelInputs in;
  in.autopilot_engaged = true;
  in.autopilot_position = 0.15;
  for (int k = 0; k < 3000; ++k) {
    in.autopilot_stamp = k * T;
    sys.update(k * T, in, 0.0, 0.0);
  }
  EXPECT_EQ(sys.status().autopilot, AutopilotState::kEngaged);
  EXPECT_NEAR(sys.status().neutral, 0.15, 1e-6);
  // The force at the commanded position is zero: the yoke is servoed there by the same admittance.
  EXPECT_NEAR(sys.evaluate(0.15, 0.0).force, 0.0, 1e-9);
  for (int k = 3000; k < 4500; ++k) sys.update(k * T, in, 0.15, 0.0);  // stamps stop
  EXPECT_TRUE(sys.status().autopilot_stale);
  EXPECT_EQ(sys.status().autopilot, AutopilotState::kOff);
  EXPECT_NEAR(sys.status().neutral, 0.0, 1e-12);
}

}  // namespace
}  // namespace active_yoke
