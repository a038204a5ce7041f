// SafetyMonitor: every check and its reason code (against msg/SafetyState.msg), latching, reset only after
// the cause has cleared (I2t re-arm at the analytically predicted cooling time), staleness and deadline misses.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/safety/safety_monitor.h"

using active_yoke::SafetyMonitor;
using active_yoke::SafetyMonitorConfig;
using active_yoke::TripReason;
using active_yoke::YokeSample;

namespace {

constexpr double kDt = 0.001;

SafetyMonitorConfig config() {
  SafetyMonitorConfig c;
  c.sample_time = kDt;
  c.current.peak_current = 12.0;
  c.current.peak_tolerance_time = 0.02;
  c.current.continuous_current = 5.0;
  c.current.i2t_time_constant = 2.0;
  c.torque_sensor_max = 40.0;
  c.theta_max = 1.0;
  c.omega_max = 10.0;
  c.state_timeout = 0.02;
  c.deadline_miss_cycles = 10;
  // The samples here are synthetic: C_mes and the angles are set independently, not by one spring
  // (test_safety_plausibility judges them against each other).
  c.plausibility.enabled = false;
  return c;
}

// Feeds quiet samples from cycle `k` on, advancing t by kDt; returns the next cycle.
struct Feeder {
  SafetyMonitor& m;
  std::uint64_t k = 0;
  YokeSample base{};
  bool feed(const YokeSample& overrides) {
    YokeSample s = overrides;
    s.t = static_cast<double>(k) * kDt;
    s.cycle = k++;
    return m.update(s);
  }
  bool quiet(int n) {
    bool t = false;
    for (int i = 0; i < n; ++i) t = feed(base);
    return t;
  }
  double now() const { return static_cast<double>(k - 1) * kDt; }
};

bool contains(const char* text, const std::string& part) { return std::string(text).find(part) != std::string::npos; }

}  // namespace

TEST(SafetyMonitor, ReasonCodesMatchTheMessage) {
  std::ifstream in(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/msg/SafetyState.msg");
  ASSERT_TRUE(in.good());
  std::map<std::string, int> values;
  const std::regex re(R"(^\s*uint8\s+REASON_([A-Z0-9_]+)\s*=\s*(\d+))");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, re)) values[m[1]] = std::stoi(m[2]);
  }
  const std::map<std::string, TripReason> ours = {
      {"NONE", TripReason::kNone},
      {"PEAK_CURRENT", TripReason::kPeakCurrent},
      {"I2T", TripReason::kI2t},
      {"TORQUE_OVERLOAD", TripReason::kTorqueOverload},
      {"POSITION_LIMIT", TripReason::kPositionLimit},
      {"VELOCITY_LIMIT", TripReason::kVelocityLimit},
      {"STALE_STATE", TripReason::kStaleState},
      {"DEADLINE_MISS", TripReason::kDeadlineMiss},
      {"INSTABILITY", TripReason::kInstability},
      {"NONFINITE", TripReason::kNonFinite},
      {"DRIVE_FAULT", TripReason::kDriveFault},
      {"SENSOR_FAULT", TripReason::kSensorFault},
  };
  ASSERT_EQ(values.size(), ours.size());
  for (const auto& kv : ours) {
    ASSERT_TRUE(values.count(kv.first)) << kv.first;
    EXPECT_EQ(values[kv.first], static_cast<int>(kv.second)) << kv.first;
  }
}

TEST(SafetyMonitor, RejectsBadConfig) {
  auto c = config();
  c.theta_max = 0.0;
  EXPECT_THROW(SafetyMonitor{c}, std::invalid_argument);
  c = config();
  c.deadline_miss_cycles = -1;
  try {
    SafetyMonitor m(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "deadline_miss_cycles")) << e.what();
  }
  c = config();
  c.current.peak_current = -3.0;  // validated by the sub-monitor
  EXPECT_THROW(SafetyMonitor{c}, std::invalid_argument);
}

TEST(SafetyMonitor, MapsSafetyLimits) {
  active_yoke::SafetyLimits l;
  l.peak_current = 9.0;
  l.peak_tolerance_time = 0.05;
  l.continuous_current = 3.0;
  l.i2t_time_constant = 4.0;
  l.torque_sensor_max = 30.0;
  l.theta_max = 0.7;
  l.omega_max = 8.0;
  l.state_timeout = 0.03;
  l.deadline_miss_cycles = 4;
  const SafetyMonitorConfig c = active_yoke::makeSafetyMonitorConfig(l, 0.002);
  EXPECT_EQ(c.sample_time, 0.002);
  EXPECT_EQ(c.current.sample_time, 0.002);
  EXPECT_EQ(c.oscillation.sample_time, 0.002);
  EXPECT_EQ(c.current.peak_current, 9.0);
  EXPECT_EQ(c.current.peak_tolerance_time, 0.05);
  EXPECT_EQ(c.current.continuous_current, 3.0);
  EXPECT_EQ(c.current.i2t_time_constant, 4.0);
  EXPECT_EQ(c.torque_sensor_max, 30.0);
  EXPECT_EQ(c.theta_max, 0.7);
  EXPECT_EQ(c.omega_max, 8.0);
  EXPECT_EQ(c.state_timeout, 0.03);
  EXPECT_EQ(c.deadline_miss_cycles, 4);
  EXPECT_THROW(active_yoke::makeSafetyMonitorConfig(l, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(SafetyMonitor{c});
}

TEST(SafetyMonitor, QuietOperationNeverTrips) {
  SafetyMonitor m(config());
  Feeder f{m};
  f.base.motor_current = 4.9;
  f.base.theta_y = 0.99;
  f.base.omega_y = 0.0;
  f.base.torque_measured = -39.9;
  EXPECT_FALSE(f.quiet(20000));
  EXPECT_FALSE(m.checkStale(f.now() + 0.02));
  EXPECT_EQ(m.reason(), TripReason::kNone);
  EXPECT_STREQ(m.detail(), "");
}

TEST(SafetyMonitor, EachLimitTripsWithItsReasonAndNamesValueAndLimit) {
  const struct {
    TripReason reason;
    void (*spoil)(YokeSample&);
    const char* measured;
    const char* limit;
  } cases[] = {
      {TripReason::kTorqueOverload, [](YokeSample& s) { s.torque_measured = -41.5; }, "-41.50", "40.00"},
      {TripReason::kPositionLimit, [](YokeSample& s) { s.theta_y = 1.25; }, "1.250", "1.000"},
      {TripReason::kVelocityLimit, [](YokeSample& s) { s.omega_y = -12.0; }, "-12.00", "10.00"},
      {TripReason::kNonFinite, [](YokeSample& s) { s.omega_y = std::nan(""); }, "omega_y", "non-finite"},
      {TripReason::kNonFinite, [](YokeSample& s) { s.motor_current = -INFINITY; }, "motor_current", "non-finite"},
      {TripReason::kDriveFault, [](YokeSample& s) { s.drive_fault = true; }, "fault", "drive"},
  };
  for (const auto& k : cases) {
    SafetyMonitor m(config());
    Feeder f{m};
    f.quiet(100);
    YokeSample bad{};
    k.spoil(bad);
    EXPECT_TRUE(f.feed(bad)) << active_yoke::tripReasonName(k.reason);
    EXPECT_EQ(m.reason(), k.reason) << m.detail();
    EXPECT_EQ(m.tripCycle(), 100u);
    EXPECT_TRUE(contains(m.detail(), k.measured)) << m.detail();
    EXPECT_TRUE(contains(m.detail(), k.limit)) << m.detail();
  }
}

TEST(SafetyMonitor, PeakCurrentTripsAfterTheToleranceWithAReadableDetail) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample s{};
  s.motor_current = 14.2;
  for (int i = 0; i < 20; ++i) ASSERT_FALSE(f.feed(s)) << i;  // 20 samples = the 0.020 s tolerance
  EXPECT_TRUE(f.feed(s));
  EXPECT_EQ(m.reason(), TripReason::kPeakCurrent);
  EXPECT_STREQ(m.detail(), "motor current 14.2 A above peak limit 12.0 A for 0.021 s (tolerance 0.020 s)");
  EXPECT_EQ(m.tripCycle(), 20u);
}

TEST(SafetyMonitor, FirstTripIsLatchedAndNotOverwritten) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample s{};
  s.theta_y = 1.1;
  ASSERT_TRUE(f.feed(s));
  const std::string detail = m.detail();
  s.theta_y = 0.0;
  s.omega_y = 20.0;  // a second, different violation
  EXPECT_TRUE(f.feed(s));
  EXPECT_TRUE(f.quiet(1000));  // cause gone: still latched
  EXPECT_EQ(m.reason(), TripReason::kPositionLimit);
  EXPECT_EQ(detail, m.detail());
  EXPECT_EQ(m.tripCycle(), 0u);
}

TEST(SafetyMonitor, ResetOnlyAfterTheCauseCleared) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample s{};
  s.torque_measured = 45.0;
  ASSERT_TRUE(f.feed(s));
  EXPECT_TRUE(f.feed(s));
  EXPECT_FALSE(m.reset(f.now()));
  EXPECT_TRUE(contains(m.resetRefusal(), "torque")) << m.resetRefusal();
  EXPECT_TRUE(contains(m.resetRefusal(), "45.00")) << m.resetRefusal();
  EXPECT_TRUE(m.tripped());
  f.quiet(1);
  EXPECT_TRUE(m.reset(f.now())) << m.resetRefusal();
  EXPECT_FALSE(m.tripped());
  EXPECT_EQ(m.reason(), TripReason::kNone);
  EXPECT_STREQ(m.detail(), "");
  EXPECT_EQ(m.tripCycle(), 0u);
  // Armed again: the next violation trips anew.
  EXPECT_TRUE(f.feed(s));
  EXPECT_EQ(m.tripCycle(), 3u);
}

TEST(SafetyMonitor, ResetRefusedWhileAnotherConditionIsActive) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample s{};
  s.theta_y = 1.2;
  ASSERT_TRUE(f.feed(s));
  s.theta_y = 0.0;
  s.omega_y = 11.0;
  f.feed(s);
  EXPECT_FALSE(m.reset(f.now()));
  EXPECT_TRUE(contains(m.resetRefusal(), "velocity")) << m.resetRefusal();
}

TEST(SafetyMonitor, I2tTripsAtThePredictedTimeAndReArmsAtHalfAfterCooling) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample hot{};
  hot.motor_current = 10.0;
  const double e_trip = (144.0 - 25.0) * 2.0;           // [A^2.s]
  const double t_trip = e_trip / (100.0 - 25.0);        // 3.173 s
  int n = 0;
  while (!f.feed(hot) && n < 10000) ++n;
  ++n;
  ASSERT_EQ(m.reason(), TripReason::kI2t) << m.detail();
  EXPECT_LE(std::fabs(n * kDt - t_trip), kDt);
  EXPECT_TRUE(contains(m.detail(), "I2t")) << m.detail();
  // At zero current E falls by Ic^2 = 25 A^2.s per second; the 0.5 re-arm level is reached after
  // (E - 0.5 E_trip) / 25 s.
  const double e_now = m.currentMonitor().i2tEnergy();
  const double t_rearm = (e_now - 0.5 * e_trip) / 25.0;
  const int n_rearm = static_cast<int>(std::ceil(t_rearm / kDt));
  f.quiet(n_rearm - 2);
  EXPECT_FALSE(m.reset(f.now()));
  EXPECT_TRUE(contains(m.resetRefusal(), "I2t")) << m.resetRefusal();
  f.quiet(3);
  EXPECT_TRUE(m.reset(f.now())) << m.resetRefusal();
  EXPECT_LT(m.i2tFraction(), 0.5);
}

TEST(SafetyMonitor, PeakResetRefusedWhileCurrentIsAboveTheLimit) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample s{};
  s.motor_current = -13.0;
  for (int i = 0; i < 21; ++i) f.feed(s);
  ASSERT_EQ(m.reason(), TripReason::kPeakCurrent);
  EXPECT_FALSE(m.reset(f.now()));
  EXPECT_TRUE(contains(m.resetRefusal(), "still above")) << m.resetRefusal();
  f.quiet(1);
  EXPECT_TRUE(m.reset(f.now())) << m.resetRefusal();
}

TEST(SafetyMonitor, DeadlineMissesTripAfterMoreThanNCycles) {
  SafetyMonitor m(config());
  Feeder f{m};
  YokeSample miss{};
  miss.command_received = false;
  // 10 misses tolerated, a command resets the count, then 11 in a row trip.
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(f.feed(miss)) << i;
  ASSERT_FALSE(f.quiet(1));
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(f.feed(miss)) << i;
  EXPECT_TRUE(f.feed(miss));
  EXPECT_EQ(m.reason(), TripReason::kDeadlineMiss);
  EXPECT_TRUE(contains(m.detail(), "11 consecutive")) << m.detail();
  EXPECT_TRUE(contains(m.detail(), "limit 10")) << m.detail();
  EXPECT_FALSE(m.reset(f.now()));
  f.quiet(1);
  EXPECT_TRUE(m.reset(f.now())) << m.resetRefusal();
}

TEST(SafetyMonitor, StaleStateTripsAndResetNeedsFreshData) {
  SafetyMonitor m(config());
  EXPECT_FALSE(m.checkStale(100.0));  // starts the clock: nothing received yet
  EXPECT_FALSE(m.checkStale(100.015));
  EXPECT_TRUE(m.checkStale(100.025));
  EXPECT_EQ(m.reason(), TripReason::kStaleState);
  EXPECT_FALSE(m.reset(100.03));
  EXPECT_TRUE(contains(m.resetRefusal(), "no hardware state")) << m.resetRefusal();

  YokeSample s{};
  s.t = 100.04;
  m.update(s);
  EXPECT_TRUE(m.tripped());
  EXPECT_FALSE(m.reset(100.07));  // that sample is already 0.03 s old
  EXPECT_TRUE(m.reset(100.05)) << m.resetRefusal();

  // Samples flowing, then a gap.
  for (int i = 1; i <= 10; ++i) {
    s.t = 100.05 + i * kDt;
    s.cycle = static_cast<std::uint64_t>(i);  // each state a new cycle: a repeated one is not judged again
    m.update(s);
    EXPECT_FALSE(m.checkStale(s.t + 0.5 * kDt));
  }
  EXPECT_FALSE(m.checkStale(s.t + 0.019));
  EXPECT_TRUE(m.checkStale(s.t + 0.021));
  EXPECT_EQ(m.reason(), TripReason::kStaleState);
  EXPECT_TRUE(contains(m.detail(), "timeout 0.020")) << m.detail();
}

TEST(SafetyMonitor, InstabilityTripsOnAGrowingInBandOscillation) {
  SafetyMonitor m(config());
  Feeder f{m};
  const double pi = std::acos(-1.0), sigma = std::log(2.0) / 0.2;
  YokeSample s{};
  int k = 0;
  for (; k < 5000; ++k) {
    const double t = k * kDt;
    s.omega_y = 0.02 * std::exp(sigma * t) * std::sin(2.0 * pi * 17.0 * t);
    if (f.feed(s)) break;
  }
  ASSERT_EQ(m.reason(), TripReason::kInstability) << m.detail();
  // It must come before the rate limit (10 rad/s) is reached by the envelope.
  EXPECT_LT(0.02 * std::exp(sigma * k * kDt), 10.0);
  EXPECT_TRUE(contains(m.detail(), "oscillation")) << m.detail();
  // Reset is refused while the oscillation persists, accepted once it has died out.
  for (int i = 0; i < 50; ++i) {
    s.omega_y = 3.0 * std::sin(2.0 * pi * 17.0 * (k + i) * kDt);
    f.feed(s);
  }
  EXPECT_FALSE(m.reset(f.now()));
  f.quiet(500);
  EXPECT_TRUE(m.reset(f.now())) << m.resetRefusal();
}

TEST(SafetyMonitor, InstabilityCheckCanBeDisabled) {
  auto c = config();
  c.instability_enabled = false;
  SafetyMonitor m(c);
  Feeder f{m};
  const double pi = std::acos(-1.0);
  YokeSample s{};
  for (int k = 0; k < 2000; ++k) {
    s.omega_y = 8.0 * std::sin(2.0 * pi * 17.0 * k * kDt);
    ASSERT_FALSE(f.feed(s));
  }
  EXPECT_GT(m.oscillationLevel(), 1.0);  // still reported
}

namespace {

TEST(SafetyMonitorChannels, NonFiniteMotorPositionTrips) {
  SafetyMonitor m(config());
  Feeder f{m};
  f.quiet(5);
  YokeSample s;
  s.theta_m = std::nan("");
  EXPECT_TRUE(f.feed(s));
  EXPECT_EQ(m.reason(), TripReason::kNonFinite);
  EXPECT_TRUE(contains(m.detail(), "theta_m")) << m.detail();
}

TEST(SafetyMonitorChannels, SensorFaultTripsOnceItLastsLongerThanItsTime) {
  SafetyMonitorConfig c = config();
  c.sensor_fault_time = 0.01;  // 10 cycles
  SafetyMonitor m(c);
  Feeder f{m};
  f.quiet(5);
  YokeSample faulty;
  faulty.sensor_fault = true;  // finite values, flagged by the hardware (e.g. a CiA 401 input out of range)
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(f.feed(faulty)) << i;  // 0 .. 9 ms
  EXPECT_TRUE(f.feed(faulty));                                       // 10 ms
  EXPECT_EQ(m.reason(), TripReason::kSensorFault);
  EXPECT_EQ(m.tripCycle(), 15u);
  // A fault that clears before its time never trips, and the clock restarts with the next one.
  SafetyMonitor m2(c);
  Feeder g{m2};
  for (int i = 0; i < 9; ++i) g.feed(faulty);
  g.quiet(1);
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(g.feed(faulty));
  EXPECT_FALSE(m2.tripped());
}

TEST(SafetyMonitorChannels, AFlaggedDropoutIsASensorFaultTolerantForItsTimeAnUnflaggedNanIsNot) {
  SafetyMonitorConfig c = config();
  c.sensor_fault_time = 0.01;  // 10 cycles
  // theta_m lost and flagged (FAULT_SENSOR): tolerated for 10 ms, then SENSOR_FAULT, not NONFINITE.
  SafetyMonitor m(c);
  Feeder f{m};
  f.quiet(5);
  YokeSample lost;
  lost.theta_m = std::nan("");
  lost.sensor_fault = true;
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(f.feed(lost)) << i;
  EXPECT_TRUE(f.feed(lost));
  EXPECT_EQ(m.reason(), TripReason::kSensorFault) << m.detail();
  EXPECT_EQ(m.tripCycle(), 15u);
  // A flagged burst of every sensor channel shorter than its time: no trip, and no channel poisoned after it
  // (the oscillation detector and the current monitor still judge: an oscillation afterwards still trips).
  SafetyMonitor m2(c);
  Feeder g{m2};
  g.quiet(5);
  YokeSample burst;
  burst.theta_y = burst.theta_m = burst.omega_y = burst.torque_measured = std::nan("");
  burst.sensor_fault = true;
  for (int i = 0; i < 5; ++i) ASSERT_FALSE(g.feed(burst)) << i;
  g.quiet(5);
  EXPECT_FALSE(m2.tripped());
  EXPECT_TRUE(std::isfinite(m2.oscillationLevel()));
  YokeSample fast;
  fast.theta_y = 2.0 * c.theta_max;
  EXPECT_TRUE(g.feed(fast));
  EXPECT_EQ(m2.reason(), TripReason::kPositionLimit);
  // Flagged or not, a non-finite motor current (the drive's own report) trips at once; so does an unflagged NaN.
  for (const bool flagged : {true, false}) {
    SafetyMonitor m3(c);
    Feeder h{m3};
    h.quiet(5);
    YokeSample bad;
    bad.sensor_fault = flagged;
    if (flagged) bad.motor_current = std::nan("");
    else bad.torque_measured = std::nan("");
    EXPECT_TRUE(h.feed(bad)) << flagged;
    EXPECT_EQ(m3.reason(), TripReason::kNonFinite) << flagged;
  }
}

TEST(SafetyMonitorChannels, MissingCyclesHeatTheMotorToo) {
  // 9 A against Ic = 5 A: E_trip = (12^2 - 5^2) * 2 = 238 A^2 s at 56 A^2 per second: 4.25 s, i.e. cycle 4250.
  // Fed only every 10th cycle, the monitor must trip at the same time, not ten times later.
  for (std::uint64_t every : {1u, 10u}) {
    SafetyMonitor m(config());
    std::uint64_t trip = 0;
    for (std::uint64_t k = 0; k < 10000 && !trip; k += every) {
      YokeSample s;
      s.cycle = k;
      s.t = static_cast<double>(k) * kDt;
      s.motor_current = 9.0;
      if (m.update(s)) trip = k;
    }
    EXPECT_EQ(m.reason(), TripReason::kI2t) << every;
    EXPECT_NEAR(static_cast<double>(trip), 4250.0, static_cast<double>(every) + 1.0) << "fed every " << every;
  }
}

TEST(SafetyMonitorChannels, AnOlderOrRepeatedCycleIsNotJudgedAgain) {
  SafetyMonitor m(config());
  YokeSample s;
  s.motor_current = 20.0;  // above the 12 A peak: 20 samples of tolerance
  for (std::uint64_t k = 0; k < 15; ++k) {
    s.cycle = k;
    s.t = k * kDt;
    m.update(s);
  }
  // Re-sent or reordered old states must not count as more time above the peak.
  for (int i = 0; i < 100; ++i) {
    s.cycle = 3;
    s.t = 3 * kDt;
    EXPECT_FALSE(m.update(s)) << i;
  }
  EXPECT_EQ(m.lastSample().cycle, 14u);
}

}  // namespace
