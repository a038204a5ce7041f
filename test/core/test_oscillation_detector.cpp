// OscillationDetector: band-pass magnitude against the closed-form Butterworth response (pre-warped Tustin),
// no trip on normal pilot use (1-2 Hz pushes and torque steps through the reference admittance), trip on a
// growing 10-20 Hz oscillation no later than the time the envelope crosses the threshold plus one window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/safety/oscillation_detector.h"

using active_yoke::AdmittanceModel;
using active_yoke::AdmittanceParams;
using active_yoke::OscillationDetector;
using active_yoke::OscillationDetectorConfig;

namespace {

const double kPi = std::acos(-1.0);
constexpr double kDt = 0.001;

// |H(e^{j 2 pi f T})| of a 4th-order Butterworth high-pass at fl times a 2nd-order Butterworth low-pass at fh,
// each discretized by Tustin pre-warped at its own corner: the digital response at f equals the analog one at
// the warped frequency tan(pi f T) / tan(pi fc T) (normalized).
double bandGain(double f, double fl, double fh) {
  const double r_hp = std::tan(kPi * fl * kDt) / std::tan(kPi * f * kDt);
  const double r_lp = std::tan(kPi * f * kDt) / std::tan(kPi * fh * kDt);
  return 1.0 / std::sqrt(1.0 + std::pow(r_hp, 8)) / std::sqrt(1.0 + std::pow(r_lp, 4));
}

OscillationDetectorConfig defaults() {
  OscillationDetectorConfig c;
  c.sample_time = kDt;
  return c;
}

// Largest level seen while the admittance (theta_ref'' Ja + Da theta_ref' + Ka theta_ref = torque(t)) is driven
// for `duration` s; its rate omega_ref stands for the yoke rate of a yoke that tracks its reference.
template <class Torque>
double maxLevelThroughAdmittance(const AdmittanceParams& p, Torque torque, double duration, bool* tripped) {
  AdmittanceModel adm(kDt, p);
  OscillationDetector det(defaults());
  double max_level = 0.0;
  *tripped = false;
  for (int k = 0; k * kDt < duration; ++k) {
    adm.step(torque(k * kDt));
    *tripped = det.update(adm.omega()) || *tripped;
    max_level = std::max(max_level, det.level());
  }
  return max_level;
}

// First trip time of a growing oscillation x = a0 e^{sigma t} sin(2 pi f t); -1 if none within t_max.
double tripTime(OscillationDetector& det, double f, double a0, double sigma, double t_max) {
  for (int k = 0; k * kDt < t_max; ++k) {
    const double t = k * kDt;
    if (det.update(a0 * std::exp(sigma * t) * std::sin(2.0 * kPi * f * t))) return t;
  }
  return -1.0;
}

}  // namespace

TEST(OscillationDetector, RejectsBadConfig) {
  const struct {
    const char* field;
    void (*spoil)(OscillationDetectorConfig&);
  } cases[] = {
      {"sample_time", [](OscillationDetectorConfig& c) { c.sample_time = -1.0; }},
      {"band_low_hz", [](OscillationDetectorConfig& c) { c.band_low_hz = 50.0; }},  // above band_high_hz
      {"band_high_hz", [](OscillationDetectorConfig& c) { c.band_high_hz = 480.0; }},  // too close to Nyquist
      {"window", [](OscillationDetectorConfig& c) { c.window = 0.001; }},
      {"rms_threshold", [](OscillationDetectorConfig& c) { c.rms_threshold = 0.0; }},
      {"growth_ratio", [](OscillationDetectorConfig& c) { c.growth_ratio = 0.9; }},
      {"growth_min_level", [](OscillationDetectorConfig& c) { c.growth_min_level = 1.5; }},
      {"growth_blocks", [](OscillationDetectorConfig& c) { c.growth_blocks = 0; }},
  };
  for (const auto& k : cases) {
    auto c = defaults();
    k.spoil(c);
    try {
      OscillationDetector d(c);
      ADD_FAILURE() << "accepted bad " << k.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(k.field), std::string::npos) << e.what();
    }
  }
}

TEST(OscillationDetector, BandRmsMatchesTheButterworthMagnitude) {
  for (double f : {2.0, 5.0, 12.0, 17.0, 40.0, 100.0}) {
    auto c = defaults();
    c.window = 1.0;  // whole periods of every test frequency
    c.rms_threshold = 1.0;
    c.growth_ratio = 0.0;
    OscillationDetector det(c);
    const double a = 3.0;
    for (int k = 0; k < 3000; ++k) det.update(a * std::sin(2.0 * kPi * f * k * kDt));
    const double expected = a / std::sqrt(2.0) * bandGain(f, c.band_low_hz, c.band_high_hz);
    EXPECT_NEAR(det.bandRms(), expected, 0.01 * expected + 1e-6) << f << " Hz";
    EXPECT_NEAR(det.level(), expected * expected, 0.02 * expected * expected + 1e-9) << f << " Hz";
  }
}

TEST(OscillationDetector, SlowSinePushesThroughTheAdmittanceDoNotTrip) {
  // Ja = 0.1 kg.m^2 (the paper's performance objective) with a centring spring, pushes of 3 N.m.
  const AdmittanceParams p{0.1, 0.44, 10.0};
  for (double f : {1.0, 2.0}) {
    bool tripped = false;
    const double level = maxLevelThroughAdmittance(
        p, [f](double t) { return 3.0 * std::sin(2.0 * kPi * f * t); }, 10.0, &tripped);
    EXPECT_FALSE(tripped) << f << " Hz";
    EXPECT_LT(level, 0.2) << f << " Hz";
  }
}

TEST(OscillationDetector, TorqueStepsDoNotTrip) {
  // Paper's Fig. 7 admittance (Ja 0.1, Da 0.44, Ka 1) with a 0.8 N.m step (0.8 rad final angle), and a
  // stiffer feel with +-5 N.m steps every second (lightly damped, zeta = 0.22).
  bool tripped = false;
  double level = maxLevelThroughAdmittance({0.1, 0.44, 1.0}, [](double t) { return t > 0.5 ? 0.8 : 0.0; }, 10.0,
                                           &tripped);
  EXPECT_FALSE(tripped);
  EXPECT_LT(level, 0.5);
  level = maxLevelThroughAdmittance(
      {0.1, 0.44, 10.0}, [](double t) { return (static_cast<int>(t) % 2 == 0) ? 5.0 : -5.0; }, 10.0, &tripped);
  EXPECT_FALSE(tripped);
  EXPECT_LT(level, 0.5);
  // The stiffest allowed feel (Ka = 200) rings lightly damped at sqrt(Ka/Ja) = 45 rad/s = 7 Hz, inside the band:
  // each step starts a decaying in-band transient, which must not pass for a growing oscillation.
  for (double ka : {100.0, 200.0}) {
    level = maxLevelThroughAdmittance(
        {0.1, 0.44, ka}, [](double t) { return (static_cast<int>(t) % 2 == 0) ? 5.0 : -5.0; }, 10.0, &tripped);
    EXPECT_FALSE(tripped) << "Ka = " << ka;
    EXPECT_LT(level, 0.5) << "Ka = " << ka;
  }
}

TEST(OscillationDetector, SteadyInBandOscillationTripsOnlyAboveTheThreshold) {
  const auto c = defaults();
  const double g = bandGain(17.0, c.band_low_hz, c.band_high_hz);
  // Amplitude whose band RMS is sqrt(level) x threshold.
  auto amplitude = [&](double level) { return std::sqrt(level) * c.rms_threshold * std::sqrt(2.0) / g; };
  {
    OscillationDetector det(c);
    EXPECT_LT(tripTime(det, 17.0, amplitude(0.8), 0.0, 5.0), 0.0) << "tripped below the threshold";
    // The 0.1 s window holds 1.7 periods: the windowed mean square ripples by up to sin(x)/x, x = 2 pi f W.
    EXPECT_NEAR(det.level(), 0.8, 0.8 * 0.1);
  }
  {
    OscillationDetector det(c);
    const double t = tripTime(det, 17.0, amplitude(1.25), 0.0, 5.0);
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 0.2);  // filter settling + one window
    EXPECT_TRUE(det.levelTripped());
  }
}

TEST(OscillationDetector, GrowingOscillationTripsWithinABoundedTime) {
  const double sigma = std::log(2.0) / 0.2;  // amplitude doubles every 0.2 s
  for (double f : {10.0, 15.0, 17.0, 20.0}) {
    auto c = defaults();
    const double g = bandGain(f, c.band_low_hz, c.band_high_hz);
    const double a0 = 0.02;  // [rad/s]
    // Envelope reaches the threshold RMS (amplitude sqrt(2) threshold / g) at t_cross.
    const double t_cross = std::log(std::sqrt(2.0) * c.rms_threshold / (g * a0)) / sigma;
    ASSERT_GT(t_cross, 1.0);

    c.growth_ratio = 0.0;  // level criterion alone
    OscillationDetector level_only(c);
    const double t_level = tripTime(level_only, f, a0, sigma, t_cross + 2.0);
    EXPECT_GE(t_level, 0.0) << f << " Hz";
    EXPECT_LE(t_level, t_cross + c.window) << f << " Hz";

    OscillationDetector with_growth(defaults());
    const double t_growth = tripTime(with_growth, f, a0, sigma, t_cross + 2.0);
    EXPECT_GE(t_growth, 0.0) << f << " Hz";
    EXPECT_LT(t_growth, t_level) << f << " Hz: the growth criterion should fire first";
    EXPECT_TRUE(with_growth.growthTripped()) << f << " Hz";
  }
}

TEST(OscillationDetector, IgnoresNonFiniteSamples) {
  OscillationDetector det(defaults());
  for (int k = 0; k < 500; ++k) det.update(std::sin(2.0 * kPi * 17.0 * k * kDt));
  const double level = det.level();
  det.update(std::nan(""));
  EXPECT_EQ(det.level(), level);
  det.update(std::sin(2.0 * kPi * 17.0 * 500 * kDt));
  EXPECT_TRUE(std::isfinite(det.level()));
}
