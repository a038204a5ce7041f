// The schema of config/yoke.yaml. The generic checking (types, bounds, unknown keys, message format) lives in
// config_reader.cpp.
#include "active_yoke/core/config/yoke_config.h"

#include <yaml-cpp/yaml.h>

#include "active_yoke/core/control/impedance_request.h"
#include "config_reader.h"

namespace active_yoke {

using namespace config_detail;  // the checked readers of config_reader.h

namespace {

// safety.oscillation: the detector's settings, each checked here against the loop rate so that a bad band is
// a configuration error naming the key, not an exception of the monitor at start-up.
void readOscillationDetector(const Section& o, double rate_hz, OscillationDetectorConfig& d) {
  d.sample_time = 1.0 / rate_hz;
  // The low-pass corner must stay clear of Nyquist for its Tustin pre-warp (0.45 of the rate).
  d.band_high_hz = o.number("band_high_hz", Bound{0.0, 0.45 * rate_hz, true, true}, "Hz", d.band_high_hz);
  d.band_low_hz = o.number("band_low_hz", Bound{0.0, d.band_high_hz, true, true}, "Hz", d.band_low_hz);
  if (!(d.band_low_hz < d.band_high_hz))
    o.fail(o.keyPath("band_low_hz") + " = " + formatNumber(d.band_low_hz) + " (default): must be < " +
           o.keyPath("band_high_hz") + " = " + formatNumber(d.band_high_hz) + " [Hz]");
  d.window = o.number("window", closed(2.0 / rate_hz, static_cast<double>(OscillationDetector::kMaxWindowSamples) / rate_hz),
                      "s", d.window);
  d.rms_threshold = o.number("rms_threshold", positive(), "rad/s", d.rms_threshold);
  d.growth_ratio = o.number("growth_ratio", nonNegative(), "-", d.growth_ratio);
  if (d.growth_ratio != 0.0 && !(d.growth_ratio > 1.0))
    o.failValue("growth_ratio", "0 (growth criterion off) or a finite number > 1 [-]");
  d.growth_min_level = o.number("growth_min_level", Bound{0.0, 1.0, true, true}, "-", d.growth_min_level);
  d.growth_blocks = static_cast<int>(o.integer("growth_blocks", 1, 1000, "-", d.growth_blocks));
}

}  // namespace

YokeConfig parseYokeConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "",
                    {"plant", "rate_hz", "command_delay", "motor_kt", "torque_limit", "smoothing_time",
                     "fade_in_time", "tare_on_start", "enable_torque_max", "resume_time", "admittance", "admittance_limits", "safety",
                     "pilot_envelope"});
  YokeConfig c;
  const Section plant = top.child("plant", {"k", "f", "Jm", "Jy", "gear_ratio"});
  c.plant.k = plant.requiredNumber("k", positive(), "N.m/rad");
  c.plant.f = plant.requiredNumber("f", nonNegative(), "N.m.s/rad");
  c.plant.Jm = plant.requiredNumber("Jm", positive(), "kg.m^2");
  c.plant.Jy = plant.requiredNumber("Jy", positive(), "kg.m^2");
  c.plant.gear_ratio = plant.requiredNumber("gear_ratio", positive(), "-");

  c.rate_hz = top.requiredNumber("rate_hz", closed(100.0, 10000.0), "Hz");
  c.command_delay = static_cast<int>(top.integer("command_delay", 0, 1000, "samples", c.command_delay));
  c.motor_kt = top.requiredNumber("motor_kt", positive(), "N.m/A");
  c.torque_limit = top.number("torque_limit", positive(), "N.m", c.torque_limit);
  // The same floor as a live request (impedance_request.h): a start-up 0 would make the first live change a step.
  c.smoothing_time = top.number("smoothing_time", closed(kMinLiveSmoothingTime, 10.0), "s", c.smoothing_time);
  c.fade_in_time = top.number("fade_in_time", nonNegative(), "s", c.fade_in_time);
  c.tare_on_start = top.boolean("tare_on_start", c.tare_on_start);
  c.enable_torque_max = top.number("enable_torque_max", positive(), "N.m", c.enable_torque_max);
  c.resume_time = top.number("resume_time", closed(0.0, 1.0), "s", c.resume_time);

  const Section lim = top.child("admittance_limits", {"Ja_min", "Ja_max", "Da_min", "Da_max", "Ka_min", "Ka_max"});
  AdmittanceLimits& L = c.admittance_limits;
  L.Ja_min = lim.number("Ja_min", positive(), "kg.m^2", L.Ja_min);
  L.Ja_max = lim.number("Ja_max", positive(), "kg.m^2", L.Ja_max);
  L.Da_min = lim.number("Da_min", nonNegative(), "N.m.s/rad", L.Da_min);
  L.Da_max = lim.number("Da_max", nonNegative(), "N.m.s/rad", L.Da_max);
  L.Ka_min = lim.number("Ka_min", nonNegative(), "N.m/rad", L.Ka_min);
  L.Ka_max = lim.number("Ka_max", nonNegative(), "N.m/rad", L.Ka_max);
  requireAtMost(lim, "Ja_min", L.Ja_min, lim.keyPath("Ja_max"), L.Ja_max, "kg.m^2");
  requireAtMost(lim, "Da_min", L.Da_min, lim.keyPath("Da_max"), L.Da_max, "N.m.s/rad");
  requireAtMost(lim, "Ka_min", L.Ka_min, lim.keyPath("Ka_max"), L.Ka_max, "N.m/rad");

  const Section adm = top.child("admittance", {"Ja", "Da", "Ka", "compensate_yoke"});
  c.admittance = readAdmittance(adm, c.admittance);
  c.compensate_yoke = adm.boolean("compensate_yoke", c.compensate_yoke);
  if (auto why = checkAdmittance(c.admittance, L)) top.fail("admittance." + *why + " (admittance_limits)");
  if (c.compensate_yoke) {
    // With the yoke compensated the pilot feels at least the yoke: no Ja at or below plant.Jy can be rendered.
    const std::string why = " kg.m^2: must be > plant.Jy = " + formatNumber(c.plant.Jy) +
                            " kg.m^2 with admittance.compensate_yoke: true (Ja is the felt inertia, the yoke's own "
                            "is the least the pilot can feel); allowed range (" + formatNumber(c.plant.Jy) +
                            ", inf) kg.m^2";
    if (!(L.Ja_min > c.plant.Jy)) top.fail("admittance_limits.Ja_min = " + formatNumber(L.Ja_min) + why);
    if (!(c.admittance.Ja > c.plant.Jy)) top.fail("admittance.Ja = " + formatNumber(c.admittance.Ja) + why);
  }

  const Section s = top.child("safety", {"peak_current", "peak_tolerance_time", "continuous_current",
                                         "i2t_time_constant", "torque_sensor_max", "theta_max", "omega_max",
                                         "state_timeout", "deadline_miss_cycles", "watchdog_cycles",
                                         "hard_torque_clamp", "sensor_fault_time", "verdict_timeout", "oscillation",
                                         "plausibility"});
  SafetyLimits& S = c.safety;
  // Upper bounds too (issue 18, minor): a limit set absurdly high is no limit. A peak current may last at most
  // 0.1 s; the I2t time constant of a motor winding is seconds to a minute; the angle stays within half a turn.
  const Bound above_zero_to = {0.0, 0.0, true, false};
  auto upTo = [&](double hi) { Bound b = above_zero_to; b.hi = hi; return b; };
  S.peak_current = s.number("peak_current", upTo(100.0), "A", S.peak_current);
  S.peak_tolerance_time = s.number("peak_tolerance_time", closed(0.0, 0.1), "s", S.peak_tolerance_time);
  S.continuous_current = s.number("continuous_current", upTo(100.0), "A", S.continuous_current);
  S.i2t_time_constant = s.number("i2t_time_constant", upTo(60.0), "s", S.i2t_time_constant);
  S.torque_sensor_max = s.number("torque_sensor_max", upTo(500.0), "N.m", S.torque_sensor_max);
  S.theta_max = s.number("theta_max", upTo(3.2), "rad", S.theta_max);
  S.omega_max = s.number("omega_max", upTo(50.0), "rad/s", S.omega_max);
  // A stale state must be judged within a few cycles, and never before two periods have passed.
  S.state_timeout = s.number("state_timeout", closed(2.0 / c.rate_hz, 0.1), "s", S.state_timeout);
  // Both bound how long torque may be held without a fresh command: at most 100 ms / 50 ms at any rate.
  S.deadline_miss_cycles = static_cast<int>(s.integer("deadline_miss_cycles", 1, static_cast<long long>(0.1 * c.rate_hz),
                                                      "cycles", S.deadline_miss_cycles));
  S.watchdog_cycles = static_cast<int>(s.integer("watchdog_cycles", 1, static_cast<long long>(0.05 * c.rate_hz),
                                                 "cycles", S.watchdog_cycles));
  S.sensor_fault_time = s.number("sensor_fault_time", closed(0.0, 0.1), "s", S.sensor_fault_time);
  // A few cycles, never seconds: torque must not outlive its monitor by more than this.
  S.verdict_timeout = s.number("verdict_timeout", closed(2.0 / c.rate_hz, 0.1), "s", S.verdict_timeout);
  S.hard_torque_clamp = s.number("hard_torque_clamp", upTo(100.0), "N.m", S.hard_torque_clamp);
  requireAtMost(s, "continuous_current", S.continuous_current, s.keyPath("peak_current"), S.peak_current, "A");
  readOscillationDetector(s.child("oscillation", {"band_low_hz", "band_high_hz", "window", "rms_threshold",
                                                  "growth_ratio", "growth_min_level", "growth_blocks"}),
                          c.rate_hz, S.oscillation);
  {
    const Section p = s.child("plausibility", {"enabled", "torque_tolerance", "relative_tolerance", "sample_skew",
                                               "time", "frozen_time", "frozen_travel"});
    SensorPlausibilityConfig& P = S.plausibility;
    P.stiffness = c.plant.k;  // the torque sensor is the plant's spring
    P.sample_time = 1.0 / c.rate_hz;
    P.enabled = p.boolean("enabled", P.enabled);
    P.torque_tolerance = p.number("torque_tolerance", Bound{0.0, 40.0, true, false}, "N.m", P.torque_tolerance);
    P.relative_tolerance = p.number("relative_tolerance", closed(0.0, 1.0), "-", P.relative_tolerance);
    P.sample_skew = p.number("sample_skew", closed(0.0, 0.01), "s", P.sample_skew);
    P.time = p.number("time", Bound{0.0, 0.1, true, false}, "s", P.time);
    P.frozen_time = p.number("frozen_time", Bound{0.0, 0.5, true, false}, "s", P.frozen_time);
    P.frozen_travel = p.number("frozen_travel", Bound{0.0, 0.2, true, false}, "rad", P.frozen_travel);
  }
  // The controller's own clamp must act before the hardware's last-resort one.
  requireAtMost(top, "torque_limit", c.torque_limit, s.keyPath("hard_torque_clamp"), S.hard_torque_clamp, "N.m");

  const Section pe = top.child("pilot_envelope", {"Jp_max", "Kp_max", "Dp_min", "Dp_max", "margin_factor"});
  PilotEnvelope& P = c.pilot_envelope;
  P.Jp_max = pe.number("Jp_max", nonNegative(), "kg.m^2", P.Jp_max);
  P.Kp_max = pe.number("Kp_max", nonNegative(), "N.m/rad", P.Kp_max);
  P.Dp_min = pe.number("Dp_min", nonNegative(), "N.m.s/rad", P.Dp_min);
  P.Dp_max = pe.number("Dp_max", nonNegative(), "N.m.s/rad", P.Dp_max);
  P.margin_factor = pe.number("margin_factor", atLeast(1.0), "-", P.margin_factor);
  requireAtMost(pe, "Dp_min", P.Dp_min, pe.keyPath("Dp_max"), P.Dp_max, "N.m.s/rad");
  return c;
}

YokeConfig loadYokeConfig(const std::string& path) { return parseYokeConfig(loadYamlFile(path), path); }

}  // namespace active_yoke
