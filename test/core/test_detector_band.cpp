// The monitor's instability-detector band (safety.oscillation of config/yoke.yaml) against the analysis: the
// modes that go unstable - the clench mode of a stiff pilot over the pilot envelope at low Ja (Fig. 7), and the
// mu peak of the (dJp, dJa) margin - computed with the core robust code, must lie inside the shipped band.
// clenchModes() itself is checked against a brute-force time simulation of the Fig. 7 clench (the nonlinear
// Simulator: frequency from zero crossings, growth from successive swing peaks).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/robust/instability_modes.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/safety/safety_monitor.h"
#include "active_yoke/core/sim/simulator.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

ay::YokeConfig shippedYoke() { return ay::loadYokeConfig(kRoot + "/config/yoke.yaml"); }

// The clench set the band is judged by: Ja from admittance_limits.Ja_min to twice the paper's objective (0.1),
// a clenched arm from Fig. 7's 100 to sec. 3.3's 400 N.m/rad, the arm inertia and damping of the pilot envelope.
ay::ClenchEnvelope clenchSet(const ay::YokeConfig& y) {
  ay::ClenchEnvelope e;
  e.Ja_lo = y.admittance_limits.Ja_min;
  e.Ja_hi = 0.2;
  e.Kp_lo = 100.0;
  e.Kp_hi = 400.0;
  e.Jp_lo = 0.0;
  e.Jp_hi = y.pilot_envelope.Jp_max;
  e.Dp_lo = y.pilot_envelope.Dp_min;
  e.Dp_hi = y.pilot_envelope.Dp_max;
  e.points = 5;
  return e;
}

struct Case {
  const char* controller;
  bool compensate;
};

}  // namespace

TEST(DetectorBand, ShippedBandCoversTheClenchModesAndTheMuPeak) {
  const ay::YokeConfig y = shippedYoke();
  const ay::OscillationDetectorConfig& band = y.safety.oscillation;
  for (const Case c : {Case{"pd", false}, Case{"pd", true}, Case{"hinf", false}, Case{"hinf", true}}) {
    SCOPED_TRACE(std::string(c.controller) + (c.compensate ? ", compensated" : ", uncompensated"));
    ay::YokeConfig yc = y;
    yc.compensate_yoke = c.compensate;
    const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/" + c.controller + ".yaml");
    const ay::YokeLoopSpec spec = ay::safeImpedanceLoop(yc, ctrl);
    const ay::ClenchModes m = ay::clenchModes(spec, clenchSet(yc));
    ASSERT_TRUE(m.any_oscillatory) << "no clench destabilizes the loop: the set no longer tests anything";
    EXPECT_EQ(m.non_oscillatory, 0) << "an unstable real mode: no band covers it";
    std::printf("%s%s: clench modes %.3f-%.3f Hz (fastest %.3f Hz, %.3f 1/s), %d of %d pilots unstable; band %g-%g Hz\n",
                c.controller, c.compensate ? " compensated" : "", m.lowest.hz, m.highest.hz, m.fastest.hz,
                m.fastest.growth, m.unstable_pilots, m.pilots, band.band_low_hz, band.band_high_hz);
    EXPECT_GE(m.lowest.hz, band.band_low_hz) << "Ja " << m.lowest.Ja << ", Kp " << m.lowest.Kp << ", Jp "
                                             << m.lowest.Jp << ", Dp " << m.lowest.Dp;
    EXPECT_LE(m.highest.hz, band.band_high_hz) << "Ja " << m.highest.Ja << ", Kp " << m.highest.Kp;

    // The mu peak at the paper's Ja0 = 1 and at its objective 0.1 (felt or internal as the spec says).
    for (double Ja0 : {1.0, 0.1}) {
      ay::YokeLoopSpec s = spec;
      s.admittance.Ja = Ja0;
      const ay::MarginResult mc = ay::continuousMargin(s);
      const ay::MarginResult md = ay::discreteMargin(s);
      for (const ay::MarginResult* r : {&mc, &md}) {
        if (!r->nominal_stable || !std::isfinite(r->margin)) continue;
        const double hz = r->crossing_frequency / (2.0 * M_PI);
        std::printf("  mu peak at Ja0 = %g: %.3f Hz (margin %.4g)\n", Ja0, hz, r->margin);
        EXPECT_GE(hz, band.band_low_hz) << "Ja0 " << Ja0;
        EXPECT_LE(hz, band.band_high_hz) << "Ja0 " << Ja0;
      }
    }
  }
}

// Brute force: the Fig. 7 loop (PD, uncompensated, Ja = 0.1, the clenched pilot Jp 0.05, Dp 5.5, Kp 100)
// simulated in time grows at the frequency and rate clenchModes() gives for that pilot.
TEST(DetectorBand, ClenchModeMatchesTheTimeSimulation) {
  ay::YokeConfig y = shippedYoke();
  y.compensate_yoke = false;
  const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  ay::ClenchEnvelope one;
  one.Ja_lo = one.Ja_hi = 0.1;
  one.Kp_lo = one.Kp_hi = 100.0;
  one.Jp_lo = one.Jp_hi = 0.05;
  one.Dp_lo = one.Dp_hi = 5.5;
  one.points = 2;
  const ay::ClenchModes m = ay::clenchModes(ay::safeImpedanceLoop(y, ctrl), one);
  ASSERT_EQ(m.pilots, 1);
  ASSERT_TRUE(m.any_oscillatory);
  ASSERT_EQ(m.modes.size(), 1u);

  // Clenched from the start (no ramp), a small push after the fade-in to excite it, no sensor noise; the run stays well inside
  // the torque clamp over the judged stretch, so the loop is the linear one.
  ay::PilotImpedance hand;
  hand.Jp = 0.05;
  hand.Dp = 5.5;
  hand.Kp = 100.0;
  ay::PilotModel pilot;
  pilot.impedance = ay::PilotImpedanceProfile(hand, {});
  ay::TorqueComponent push;
  push.shape = ay::TorqueShape::kStep;
  push.t_start = 0.6;  // after the admittance fade-in
  push.amplitude = 0.05;
  push.duration = 0.01;
  pilot.torque = ay::PilotTorqueProfile({push});
  ay::SimulatorConfig sc;
  sc.plant = ay::makePlantSimConfig(y);
  sc.control = ay::makeControlLawConfig(y);
  ay::AdmittanceParams adm{0.1, 0.44, 1.0};
  ay::Simulator sim(sc, pilot, ay::makeController(ctrl, y.samplePeriod()), adm);
  const std::vector<ay::SimSample> samples = sim.run(3.0);
  // Upward zero crossings of theta_y - its running mean is ~0 (no sustained push) - and the swing peaks.
  std::vector<double> up;
  std::vector<double> peaks;
  double peak = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].t < 0.8 || std::abs(samples[i].torque_command) > 0.5 * y.torque_limit) continue;
    peak = std::max(peak, std::abs(samples[i].theta_y));
    if (samples[i - 1].theta_y < 0.0 && samples[i].theta_y >= 0.0) {
      const double a = samples[i - 1].theta_y, b = samples[i].theta_y;
      up.push_back(samples[i - 1].t + (samples[i].t - samples[i - 1].t) * (-a / (b - a)));
      peaks.push_back(peak);
      peak = 0.0;
    }
  }
  ASSERT_GE(up.size(), 5u);
  const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  const double growth = std::log(peaks.back() / peaks[1]) / (up.back() - up[0]);
  std::printf("time simulation: %.3f Hz, growth %.3f 1/s; clenchModes: %.3f Hz, %.3f 1/s\n", 1.0 / period, growth,
              m.modes[0].hz, m.modes[0].growth);
  EXPECT_NEAR(1.0 / period, m.modes[0].hz, 0.03 * m.modes[0].hz);
  EXPECT_NEAR(growth, m.modes[0].growth, 0.15 * m.modes[0].growth);
}

TEST(DetectorBand, ClenchEnvelopeRefusesABadRange) {
  const ay::YokeConfig y = shippedYoke();
  const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  ay::ClenchEnvelope e;
  e.Kp_lo = 500.0;  // above Kp_hi
  try {
    ay::clenchModes(ay::safeImpedanceLoop(y, ctrl), e);
    FAIL() << "accepted Kp = [500, 400]";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("ClenchEnvelope.Kp = [500, 400]"), std::string::npos) << err.what();
  }
}

namespace {
// The shipped config with one key of safety.oscillation replaced; the loader's message, "" if accepted.
std::string loadWithOscillation(const std::string& key, const std::string& value) {
  YAML::Node n = YAML::LoadFile(kRoot + "/config/yoke.yaml");
  n["safety"]["oscillation"][key] = YAML::Load(value);
  try {
    ay::parseYokeConfig(n, "yoke.yaml");
  } catch (const ay::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(DetectorBand, ConfigRefusesABadBandNamingKeyValueAndRange) {
  const ay::YokeConfig y = shippedYoke();
  const ay::SafetyMonitorConfig mc = ay::makeSafetyMonitorConfig(y.safety, y.samplePeriod());
  EXPECT_EQ(mc.oscillation.band_low_hz, y.safety.oscillation.band_low_hz);  // the monitor runs the config's band
  EXPECT_EQ(mc.oscillation.window, y.safety.oscillation.window);
  EXPECT_EQ(mc.oscillation.sample_time, y.samplePeriod());

  std::string m = loadWithOscillation("band_low_hz", "50.0");
  EXPECT_NE(m.find("safety.oscillation.band_low_hz = 50"), std::string::npos) << m;
  EXPECT_NE(m.find("40"), std::string::npos) << "names the range up to band_high_hz: " << m;
  m = loadWithOscillation("band_high_hz", "600");
  EXPECT_NE(m.find("safety.oscillation.band_high_hz = 600"), std::string::npos) << m;
  EXPECT_NE(m.find("450"), std::string::npos) << "names 0.45 rate_hz: " << m;
  m = loadWithOscillation("band_high_hz", "2.0");  // below the shipped band_low_hz
  EXPECT_NE(m.find("safety.oscillation.band_low_hz"), std::string::npos) << m;
  m = loadWithOscillation("window", "10");
  EXPECT_NE(m.find("safety.oscillation.window = 10"), std::string::npos) << m;
  m = loadWithOscillation("growth_ratio", "0.9");
  EXPECT_NE(m.find("safety.oscillation.growth_ratio = 0.9"), std::string::npos) << m;
  m = loadWithOscillation("band_with_typo_hz", "3");
  EXPECT_NE(m.find("band_with_typo_hz"), std::string::npos) << m;
  EXPECT_EQ(loadWithOscillation("band_low_hz", "3.0"), "");
}
