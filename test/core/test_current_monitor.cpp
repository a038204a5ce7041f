// CurrentMonitor: discrete-time edges of the peak tolerance, I2t trip time against the closed form
// t = tau (Ip^2 - Ic^2) / (i^2 - Ic^2), cooling, windowed RMS against sinusoid/DC closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "active_yoke/core/safety/current_monitor.h"

using active_yoke::CurrentCondition;
using active_yoke::CurrentMonitor;
using active_yoke::CurrentMonitorConfig;

namespace {

CurrentMonitorConfig baseConfig() {
  CurrentMonitorConfig c;
  c.sample_time = 0.001;
  c.peak_current = 12.0;
  c.peak_tolerance_time = 0.02;
  c.continuous_current = 5.0;
  c.i2t_time_constant = 2.0;
  c.rms_window = 0.1;
  return c;
}

// Peak tests use a huge thermal time constant so that the I2t model cannot interfere.
CurrentMonitorConfig peakOnlyConfig() {
  CurrentMonitorConfig c = baseConfig();
  c.i2t_time_constant = 1.0e6;
  return c;
}

void expectRefused(const CurrentMonitorConfig& c, const std::string& field) {
  try {
    CurrentMonitor m(c);
    FAIL() << "accepted bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(CurrentMonitor, RejectsBadConfig) {
  auto c = baseConfig();
  c.sample_time = 0.0;
  expectRefused(c, "sample_time");
  c = baseConfig();
  c.peak_current = -1.0;
  expectRefused(c, "peak_current");
  c = baseConfig();
  c.continuous_current = 12.0;  // must stay below the peak limit or E_trip would be <= 0
  expectRefused(c, "continuous_current");
  c = baseConfig();
  c.i2t_time_constant = std::nan("");
  expectRefused(c, "i2t_time_constant");
  c = baseConfig();
  c.peak_tolerance_time = -0.001;
  expectRefused(c, "peak_tolerance_time");
  c = baseConfig();
  c.rms_window = 100.0;  // 100000 samples, beyond the fixed buffer
  expectRefused(c, "rms_window");
}

TEST(CurrentMonitor, PeakTripsOnTheFirstSampleBeyondTheTolerance) {
  CurrentMonitor m(peakOnlyConfig());
  // 0.02 s at 1 kHz = 20 samples may be above the limit ("longer than" the tolerance trips).
  ASSERT_EQ(m.toleranceSamples(), 20u);
  for (int k = 1; k <= 20; ++k) {
    EXPECT_EQ(m.update(13.0), CurrentCondition::kOk) << "sample " << k;
  }
  EXPECT_NEAR(m.overPeakTime(), 0.020, 1e-12);
  EXPECT_EQ(m.update(13.0), CurrentCondition::kPeak);
  EXPECT_TRUE(m.peakExceeded());
}

TEST(CurrentMonitor, PeakToleranceNotAMultipleOfThePeriodRoundsDown) {
  auto c = peakOnlyConfig();
  c.peak_tolerance_time = 0.0205;  // 20.5 samples: the 21st sample is already longer than the tolerance
  CurrentMonitor m(c);
  for (int k = 1; k <= 20; ++k) ASSERT_EQ(m.update(-13.0), CurrentCondition::kOk) << k;  // sign does not matter
  EXPECT_EQ(m.update(-13.0), CurrentCondition::kPeak);
}

TEST(CurrentMonitor, ZeroToleranceTripsOnTheFirstSampleAbove) {
  auto c = peakOnlyConfig();
  c.peak_tolerance_time = 0.0;
  CurrentMonitor m(c);
  EXPECT_EQ(m.update(12.0), CurrentCondition::kOk);  // at the limit is not above it
  EXPECT_EQ(m.update(12.01), CurrentCondition::kPeak);
}

TEST(CurrentMonitor, SpikesShorterThanTheToleranceDoNotTrip) {
  CurrentMonitor m(peakOnlyConfig());
  // Bursts of 20 samples at 40 A separated by a single sample at the limit: each restarts the count.
  for (int burst = 0; burst < 50; ++burst) {
    for (int k = 0; k < 20; ++k) ASSERT_EQ(m.update(40.0), CurrentCondition::kOk);
    ASSERT_EQ(m.update(12.0), CurrentCondition::kOk);
    EXPECT_EQ(m.overPeakSamples(), 0u);
  }
}

TEST(CurrentMonitor, ShortPeakBelowTheLimitDoesNotTripI2t) {
  CurrentMonitor m(baseConfig());
  // 11.9 A for 1 s: E = (11.9^2 - 25) * 1 = 116.6 A^2.s < E_trip = (144 - 25) * 2 = 238 A^2.s.
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(m.update(11.9), CurrentCondition::kOk) << k;
  EXPECT_NEAR(m.i2tFraction(), (11.9 * 11.9 - 25.0) * 1.0 / 238.0, 1e-9);
}

TEST(CurrentMonitor, SustainedOverCurrentTripsAtThePredictedTime) {
  for (double i : {6.0, 8.0, 10.0, 12.0}) {
    CurrentMonitor m(baseConfig());
    const double predicted = 2.0 * (144.0 - 25.0) / (i * i - 25.0);  // [s]
    int k = 0;
    while (m.update(i) == CurrentCondition::kOk && k < 100000) ++k;
    ++k;  // the sample that tripped
    ASSERT_EQ(m.condition(), CurrentCondition::kI2t) << "i = " << i;
    EXPECT_LE(std::fabs(k * 0.001 - predicted), 0.001) << "i = " << i << " A tripped at sample " << k;
    EXPECT_GE(m.i2tFraction(), 1.0);
  }
}

TEST(CurrentMonitor, CurrentAtTheContinuousLimitNeverHeats) {
  CurrentMonitor m(baseConfig());
  for (int k = 0; k < 20000; ++k) ASSERT_EQ(m.update(5.0), CurrentCondition::kOk);
  EXPECT_EQ(m.i2tEnergy(), 0.0);
}

TEST(CurrentMonitor, CoolsAtIcSquaredPerSecondAndClampsAtZero) {
  CurrentMonitor m(baseConfig());
  for (int k = 0; k < 2000; ++k) m.update(10.0);  // E = (100 - 25) * 2 = 150 A^2.s
  ASSERT_NEAR(m.i2tEnergy(), 150.0, 1e-9);
  for (int k = 0; k < 1000; ++k) m.update(0.0);  // -25 A^2.s per second
  EXPECT_NEAR(m.i2tEnergy(), 125.0, 1e-9);
  for (int k = 0; k < 10000; ++k) m.update(0.0);
  EXPECT_EQ(m.i2tEnergy(), 0.0);
  // Clamped at zero: heating again starts from a cold model, not from a negative credit.
  for (int k = 0; k < 1000; ++k) m.update(10.0);
  EXPECT_NEAR(m.i2tEnergy(), 75.0, 1e-9);
}

TEST(CurrentMonitor, RmsOverTheWindowMatchesClosedForms) {
  CurrentMonitor m(baseConfig());  // 100-sample window
  const double pi = std::acos(-1.0);
  // 50 Hz at 1 kHz: 20 samples per period, 5 whole periods per window -> mean of sin^2 is exactly 1/2.
  for (int k = 0; k < 1000; ++k) m.update(8.0 * std::sin(2.0 * pi * 50.0 * k * 0.001 + 0.3));
  EXPECT_NEAR(m.rms(), 8.0 / std::sqrt(2.0), 1e-9);
  // A DC level replaces the whole window after exactly 100 samples; one sample before, the oldest sine
  // sample (k = 999) is still in it.
  for (int k = 0; k < 99; ++k) m.update(-3.0);
  const double oldest = 8.0 * std::sin(2.0 * pi * 50.0 * 999 * 0.001 + 0.3);
  EXPECT_NEAR(m.rms(), std::sqrt((99.0 * 9.0 + oldest * oldest) / 100.0), 1e-9);
  m.update(-3.0);
  EXPECT_NEAR(m.rms(), 3.0, 1e-9);
}

TEST(CurrentMonitor, IgnoresNonFiniteSamples) {
  CurrentMonitor m(baseConfig());
  for (int k = 0; k < 10; ++k) m.update(10.0);
  const double e = m.i2tEnergy();
  m.update(std::nan(""));
  m.update(INFINITY);
  EXPECT_EQ(m.i2tEnergy(), e);
  EXPECT_EQ(m.lastCurrent(), 10.0);
  EXPECT_TRUE(std::isfinite(m.rms()));
}
