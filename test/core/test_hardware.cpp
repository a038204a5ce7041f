// The shared part of the hardware node: yoke-rate estimate, drive supervisor, and the simulated backend.
#include <cmath>
#include <complex>
#include <limits>

#include <gtest/gtest.h>

#include <string>

#include "active_yoke/core/hardware/drive_supervisor.h"
#include "active_yoke/core/hardware/rate_estimator.h"
#include "active_yoke/core/safety/command_guard.h"
#include "active_yoke/core/sim/command_pipeline.h"
#include "active_yoke/core/sim/simulated_drive.h"

namespace active_yoke {
namespace {

constexpr double kT = 1e-3;

TEST(YokeRateEstimator, RampConvergesAsTheClosedForm) {
  // theta = w0 k T: every difference is exactly w0, so the estimate is w0 (1 - (1 - alpha)^n) after n differences.
  YokeRateEstimator est(kT, 50.0);
  const double a = est.alpha();
  EXPECT_NEAR(a, 1.0 - std::exp(-2.0 * M_PI * 50.0 * kT), 1e-15);
  const double w0 = 0.7;
  EXPECT_EQ(est.update(0.0), 0.0);  // seeds only
  for (int n = 1; n <= 200; ++n) {
    const double expected = w0 * (1.0 - std::pow(1.0 - a, n));
    ASSERT_NEAR(est.update(w0 * n * kT), expected, 1e-9) << "n = " << n;
  }
}

TEST(YokeRateEstimator, SineGainAndPhaseMatchTheTransferFunction) {
  // H(z) = alpha / (1 - (1 - alpha) z^-1) * (1 - z^-1) / T, evaluated at z = exp(j w T).
  const double fc = 30.0, f = 5.0, w = 2.0 * M_PI * f;
  YokeRateEstimator est(kT, fc);
  const double a = est.alpha();
  const std::complex<double> zi = std::exp(std::complex<double>(0.0, -w * kT));
  const std::complex<double> H = a / (1.0 - (1.0 - a) * zi) * (1.0 - zi) / kT;
  // Project the steady-state output on cos and sin over whole periods.
  const int n_settle = 2000, n_fit = 2000;  // 10 periods each
  double c = 0.0, s = 0.0;
  for (int k = 0; k < n_settle + n_fit; ++k) {
    const double y = est.update(std::sin(w * k * kT));
    if (k >= n_settle) {
      c += y * std::cos(w * k * kT);
      s += y * std::sin(w * k * kT);
    }
  }
  const std::complex<double> measured(2.0 * s / n_fit, 2.0 * c / n_fit);  // y = Im(H e^{jwt}) = |H| sin(wt + arg H)
  EXPECT_NEAR(std::abs(measured), std::abs(H), 1e-3 * std::abs(H));
  EXPECT_NEAR(std::arg(measured), std::arg(H), 1e-3);
  EXPECT_NEAR(std::abs(H), w, 0.05 * w);  // well below the cutoff it is a differentiator
}

TEST(YokeRateEstimator, NeverDifferentiatesAcrossAGap) {
  YokeRateEstimator est(kT, 100.0);
  est.update(0.0);
  est.update(0.001);
  EXPECT_TRUE(std::isnan(est.update(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(est.update(0.5), 0.0);  // re-seeded: no 500 rad/s spike from the jump across the gap
  EXPECT_GT(est.update(0.5 + 0.001), 0.0);
}

TEST(YokeRateEstimator, RefusesABadCutoffNamingIt) {
  try {
    YokeRateEstimator bad(kT, 600.0);
    FAIL() << "600 Hz above Nyquist accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate_filter_hz = 600"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("500"), std::string::npos) << e.what();
  }
  EXPECT_THROW(YokeRateEstimator(kT, 0.0), std::invalid_argument);
  EXPECT_THROW(YokeRateEstimator(0.0, 10.0), std::invalid_argument);
}

DriveCycleInput input(bool tripped, EnableRequest r = EnableRequest::kNone, bool fault = false) {
  DriveCycleInput in;
  in.tripped = tripped;
  in.request = r;
  in.drive_fault = fault;
  return in;
}

TEST(DriveSupervisor, AutoEnableArmsOnceInTheFirstCycle) {
  DriveSupervisor s(true);
  const DriveDecision first = s.update(input(false));
  EXPECT_TRUE(first.enabled());
  EXPECT_TRUE(first.armed_now);
  const DriveDecision second = s.update(input(false));
  EXPECT_TRUE(second.enabled());
  EXPECT_FALSE(second.armed_now);
}

TEST(DriveSupervisor, AutoEnableWaitsWhileTripped) {
  DriveSupervisor s(true);
  EXPECT_FALSE(s.update(input(true)).enabled());
  EXPECT_FALSE(s.update(input(false)).enabled());  // auto enable is a start-up request, not a standing one
}

// Issue 18 item 9: the start-up enable of a held yoke would tare the pilot's push (the controller starts on the
// first enabled state). Written first, seen failing (the auto-enable armed the drive with the yoke held).
TEST(DriveSupervisor, AutoEnableOfAHeldYokeIsRefusedAndNotRetriedOnRelease) {
  DriveSupervisor s(true);
  DriveCycleInput held = input(false);
  held.torque_held = true;
  const DriveDecision d = s.update(held);
  EXPECT_FALSE(d.enabled());
  EXPECT_TRUE(d.enable_refused_held);
  // Released: the start-up request is gone, torque needs an explicit hw/enable (no surprise on release).
  EXPECT_FALSE(s.update(input(false)).enabled());
  EXPECT_TRUE(s.update(input(false, EnableRequest::kEnable)).enabled());
}

TEST(DriveSupervisor, AnEnableRequestOfAHeldYokeIsRefusedInTheCycleToo) {
  // hw/enable checks |C_mes| when it is called; the cycle that takes the request checks it again.
  DriveSupervisor s(false);
  DriveCycleInput in = input(false, EnableRequest::kEnable);
  in.torque_held = true;
  const DriveDecision d = s.update(in);
  EXPECT_FALSE(d.enabled());
  EXPECT_TRUE(d.enable_refused_held);
  EXPECT_FALSE(s.update(input(false)).enabled());
}

TEST(DriveSupervisor, TripDisablesInTheSameCycleAndNeverComesBackAlone) {
  DriveSupervisor s(false);
  EXPECT_FALSE(s.update(input(false)).enabled());
  EXPECT_TRUE(s.update(input(false, EnableRequest::kEnable)).armed_now);
  const DriveDecision trip = s.update(input(true));
  EXPECT_EQ(trip.state, DriveState::kDisabled);
  EXPECT_EQ(trip.fault_bits & fault::kSafetyTrip, fault::kSafetyTrip);
  EXPECT_FALSE(s.update(input(false)).enabled());                         // reset alone: still disabled
  EXPECT_FALSE(s.update(input(true, EnableRequest::kEnable)).enabled());  // enable while tripped: refused
  const DriveDecision again = s.update(input(false, EnableRequest::kEnable));
  EXPECT_TRUE(again.enabled());
  EXPECT_TRUE(again.armed_now);
}

TEST(DriveSupervisor, DriveFaultIsHeldUntilAnEnableAfterItIsGone) {
  DriveSupervisor s(true);
  s.update(input(false));
  const DriveDecision f = s.update(input(false, EnableRequest::kNone, true));
  EXPECT_EQ(f.state, DriveState::kFault);
  EXPECT_EQ(f.fault_bits & fault::kDrive, fault::kDrive);
  // The cause went away: disabled, not faulted (issue 18 item 8: the monitor's reset must not read a latch as a
  // fault still reported), and never enabled by itself.
  EXPECT_EQ(s.update(input(false)).state, DriveState::kDisabled);
  EXPECT_EQ(s.update(input(false)).state, DriveState::kDisabled);
  EXPECT_EQ(s.update(input(false, EnableRequest::kNone, true)).state, DriveState::kFault);
  EXPECT_EQ(s.update(input(false, EnableRequest::kEnable, true)).state, DriveState::kFault);  // still present
  EXPECT_TRUE(s.update(input(false, EnableRequest::kEnable)).enabled());
  EXPECT_STRNE(s.enableRefusal(false, true), "");
  EXPECT_STREQ(s.enableRefusal(false, false), "");
  EXPECT_NE(std::string(s.enableRefusal(false, false, true)).find("held"), std::string::npos);
}

TEST(DriveSupervisor, DisableWins) {
  DriveSupervisor s(true);
  s.update(input(false));
  EXPECT_EQ(s.update(input(false, EnableRequest::kDisable)).state, DriveState::kDisabled);
  EXPECT_EQ(s.update(input(false)).state, DriveState::kDisabled);
}

TEST(CommandPipeline, DelaysByItsLengthAndClears) {
  CommandPipeline p(2);
  EXPECT_EQ(p.push(1.0), 0.0);
  EXPECT_EQ(p.push(2.0), 0.0);
  EXPECT_EQ(p.next(), 1.0);
  EXPECT_EQ(p.push(3.0), 1.0);
  EXPECT_EQ(p.push(4.0), 2.0);
  p.clear();
  EXPECT_EQ(p.next(), 0.0);
  EXPECT_EQ(p.push(5.0), 0.0);
  CommandPipeline none(0);
  EXPECT_EQ(none.push(7.0), 7.0);
  EXPECT_EQ(none.next(), 7.0);
  EXPECT_THROW(CommandPipeline(-1), std::invalid_argument);
}

PlantSimConfig plantConfig(int delay) {
  PlantSimConfig c;
  c.plant = YokePlantParams{};
  c.rate_hz = 1000.0;
  c.command_delay = delay;
  return c;
}

TEST(SimulatedDrive, CommandActsOneCycleLaterAndADisableDropsTheQueue) {
  SimulatedDrive d(plantConfig(1), PilotModel{});
  EXPECT_EQ(d.measure().torque_applied, 0.0);
  d.apply(2.0, true);  // sent at k = 0, acts over [1, 2)
  d.advance();
  BackendSample s1 = d.measure();
  EXPECT_EQ(s1.cycle, 1u);
  EXPECT_EQ(s1.torque_applied, 2.0);
  EXPECT_NEAR(s1.motor_current, 2.0 / (d.plant().config().plant.gear_ratio * d.plant().config().motor_kt), 1e-12);
  d.apply(3.0, false);
  d.advance();
  EXPECT_EQ(d.measure().torque_applied, 0.0);
  d.apply(4.0, true);
  d.advance();
  EXPECT_EQ(d.measure().torque_applied, 4.0);  // the 3 N.m queued while disabled never acts
}

// Issue 18 item 2: the simulated drive, like the CAN one, is not walked back to operation by the old wish.
TEST(SimulatedDrive, APowerStageCutNeedsADisableAndANewEnable) {
  SimulatedDrive d(plantConfig(0), PilotModel{});
  d.apply(2.0, true);
  d.advance();
  EXPECT_EQ(d.measure().torque_applied, 2.0);
  d.cutPowerStage();
  for (int i = 0; i < 20; ++i) {
    d.apply(2.0, true);
    d.advance();
    const BackendSample s = d.measure();
    EXPECT_EQ(s.torque_applied, 0.0) << i;
    EXPECT_NE(s.fault_bits & fault::kDrive, 0u) << i;
    EXPECT_NE(std::string(s.fault_text).find("by itself"), std::string::npos);
  }
  d.apply(0.0, false);
  d.advance();
  EXPECT_EQ(d.measure().fault_bits & fault::kDrive, 0u);
  d.apply(2.0, true);
  d.advance();
  EXPECT_EQ(d.measure().torque_applied, 2.0);
}

TEST(SimulatedDrive, InjectedDropoutAndStaleLink) {
  FaultInjection f;
  f.sensor_dropout.enabled = true;
  f.sensor_dropout.t_start = 0.002;
  f.sensor_dropout.duration = 0.001;
  f.stale_publishing.enabled = true;
  f.stale_publishing.t_start = 0.004;
  f.stale_publishing.duration = 0.001;
  SimulatedDrive d(plantConfig(1), PilotModel{}, f);
  for (int k = 0; k < 6; ++k) {
    const BackendSample s = d.measure();
    const bool dropout = k == 2, stale = k == 4;
    EXPECT_EQ(std::isnan(s.theta_y), dropout) << k;
    EXPECT_EQ((s.fault_bits & fault::kSensor) != 0, dropout) << k;
    EXPECT_EQ(s.publish, !stale) << k;
    d.apply(0.0, true);
    d.advance();
  }
}

TEST(FaultInjection, DropoutOfOneChannelLeavesTheOthersAndFlagsASensorFault) {
  for (const auto ch : {FaultInjection::Channel::kThetaY, FaultInjection::Channel::kThetaM,
                        FaultInjection::Channel::kTorque, FaultInjection::Channel::kAll}) {
    FaultInjection f;
    f.sensor_dropout.enabled = true;
    f.sensor_dropout.t_start = 1.0;
    f.sensor_dropout.duration = 0.5;
    f.dropout_channel = ch;
    InjectedMeasurement before{0.1, 10.0, 0.2, 1.0};
    EXPECT_EQ(f.apply(0.999, before), 0u);
    EXPECT_EQ(before.theta_m, 10.0);
    InjectedMeasurement m{0.1, 10.0, 0.2, 1.0};
    EXPECT_EQ(f.apply(1.2, m), fault::kSensor);
    const bool all = ch == FaultInjection::Channel::kAll;
    EXPECT_EQ(std::isnan(m.theta_y), all || ch == FaultInjection::Channel::kThetaY);
    EXPECT_EQ(std::isnan(m.theta_m), all || ch == FaultInjection::Channel::kThetaM);
    EXPECT_EQ(std::isnan(m.torque_measured), all || ch == FaultInjection::Channel::kTorque);
    EXPECT_EQ(m.motor_current, 1.0);
    InjectedMeasurement after{0.1, 10.0, 0.2, 1.0};
    EXPECT_EQ(f.apply(1.5, after), 0u);
    EXPECT_EQ(after.theta_m, 10.0);
  }
}

}  // namespace
}  // namespace active_yoke

namespace active_yoke {
namespace {

DriveCycleInput verdict(bool fresh, EnableRequest r = EnableRequest::kNone) {
  DriveCycleInput in;
  in.verdict_fresh = fresh;
  in.request = r;
  return in;
}

TEST(DriveSupervisorVerdict, NoTorqueBeforeTheFirstFreshVerdict) {
  DriveSupervisor s(true);
  for (int k = 0; k < 5; ++k) {
    const DriveDecision d = s.update(verdict(false));
    EXPECT_FALSE(d.enabled()) << k;
    EXPECT_EQ(d.fault_bits & fault::kVerdictStale, fault::kVerdictStale) << k;
  }
  EXPECT_FALSE(s.update(verdict(false, EnableRequest::kEnable)).enabled());  // an explicit enable is refused too
  const DriveDecision first = s.update(verdict(true));  // the start-up enable waited for it
  EXPECT_TRUE(first.enabled());
  EXPECT_TRUE(first.armed_now);
  EXPECT_EQ(first.fault_bits, 0u);
}

TEST(DriveSupervisorVerdict, AStaleVerdictDisablesAndTorqueNeedsAnEnableAfterIt) {
  DriveSupervisor s(true);
  s.update(verdict(true));
  const DriveDecision stale = s.update(verdict(false));
  EXPECT_FALSE(stale.enabled());
  EXPECT_EQ(stale.fault_bits & fault::kVerdictStale, fault::kVerdictStale);
  EXPECT_FALSE(s.update(verdict(true)).enabled());  // the monitor is back: still no torque by itself
  EXPECT_TRUE(s.update(verdict(true, EnableRequest::kEnable)).enabled());
  EXPECT_NE(std::string(s.enableRefusal(false, false, false, false)).find("verdict"), std::string::npos);
}

}  // namespace
}  // namespace active_yoke
