// The schemas of config/yoke.yaml, config/controllers/*.yaml and config/scenarios/*.yaml. The generic
// checking (types, bounds, unknown keys, message format) lives in config_reader.cpp.
#include "active_yoke/core/config.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config_reader.h"

namespace active_yoke {

using config_detail::anyNumber;
using config_detail::atLeast;
using config_detail::Bound;
using config_detail::closed;
using config_detail::formatNumber;
using config_detail::nonNegative;
using config_detail::positive;
using config_detail::Section;
namespace fs = std::filesystem;

namespace {

YAML::Node loadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": YAML syntax error: " + e.what());
  }
}

// Fails unless `value` (of `key`) <= `limit` (of `limit_key`): a cross-field rule.
void requireAtMost(const Section& s, const std::string& key, double value, const std::string& limit_key,
                   double limit, const std::string& unit) {
  if (!(value <= limit)) {
    s.fail(s.keyPath(key) + " = " + formatNumber(value) + ": must be a finite number <= " + limit_key + " = " +
           formatNumber(limit) + " [" + unit + "]");
  }
}

std::optional<std::string> checkOne(const char* name, double v, const Bound& b, const char* unit) {
  if (b.contains(v)) return std::nullopt;
  return std::string(name) + " = " + formatNumber(v) + ": must be " + b.describe() + " [" + unit + "]";
}

AdmittanceParams readAdmittance(const Section& s, AdmittanceParams p) {
  p.Ja = s.number("Ja", positive(), "kg.m^2", p.Ja);
  p.Da = s.number("Da", nonNegative(), "N.m.s/rad", p.Da);
  p.Ka = s.number("Ka", nonNegative(), "N.m/rad", p.Ka);
  return p;
}

SensorChannelSpec readChannel(const Section& parent, const std::string& key, const std::string& unit) {
  const Section s = parent.child(key, {"offset", "noise_std", "quantum"});
  SensorChannelSpec c;
  c.offset = s.number("offset", anyNumber(), unit, c.offset);
  c.noise_std = s.number("noise_std", nonNegative(), unit, c.noise_std);
  c.quantum = s.number("quantum", nonNegative(), unit, c.quantum);
  return c;
}

const std::vector<std::string> kShapeNames = {"none", "step", "ramp_hold", "sine", "chirp", "bursts"};
const std::vector<TorqueShape> kShapes = {TorqueShape::kNone, TorqueShape::kStep,  TorqueShape::kRampHold,
                                          TorqueShape::kSine, TorqueShape::kChirp, TorqueShape::kBursts};

PilotTorqueProfile readTorqueProfile(const Section& parent, const std::string& key) {
  std::vector<TorqueComponent> components;
  for (const Section& s : parent.list(key, {"shape", "t_start", "duration", "amplitude", "ramp_time", "frequency_hz",
                                            "frequency_end_hz", "period", "burst_on"})) {
    TorqueComponent c;
    const std::string shape = s.requiredChoice("shape", kShapeNames);
    for (std::size_t i = 0; i < kShapeNames.size(); ++i) {
      if (kShapeNames[i] == shape) c.shape = kShapes[i];
    }
    c.t_start = s.number("t_start", nonNegative(), "s", c.t_start);
    c.duration = s.number("duration", nonNegative(), "s", c.duration);
    c.amplitude = s.number("amplitude", anyNumber(), "N.m", c.amplitude);
    c.ramp_time = s.number("ramp_time", nonNegative(), "s", c.ramp_time);
    c.frequency_hz = s.number("frequency_hz", positive(), "Hz", c.frequency_hz);
    c.frequency_end_hz = s.number("frequency_end_hz", positive(), "Hz", c.frequency_end_hz);
    c.period = s.number("period", positive(), "s", c.period);
    c.burst_on = s.number("burst_on", positive(), "s", c.burst_on);
    if (c.shape == TorqueShape::kChirp) {
      s.requireKey("duration", "a finite number > 0 [s] for a chirp");
      if (!(c.duration > 0.0)) s.failValue("duration", "a finite number > 0 for a chirp [s]");
    }
    if (c.shape == TorqueShape::kBursts) {
      requireAtMost(s, "burst_on", c.burst_on, s.keyPath("period"), c.period, "s");
    }
    components.push_back(c);
  }
  try {
    return PilotTorqueProfile(std::move(components));
  } catch (const std::invalid_argument& e) {
    parent.fail(parent.keyPath(key) + ": " + e.what());
  }
}

PilotModel readPilot(const Section& top) {
  const Section s = top.child("pilot", {"impedance", "events", "torque"});
  const Section imp = s.child("impedance", {"Jp", "Dp", "Kp"});
  PilotImpedance initial;
  initial.Jp = imp.number("Jp", nonNegative(), "kg.m^2", 0.0);
  initial.Dp = imp.number("Dp", nonNegative(), "N.m.s/rad", 0.0);
  initial.Kp = imp.number("Kp", nonNegative(), "N.m/rad", 0.0);

  // An event's Jp, Dp or Kp left out keeps the value in force before it, so events are in time order.
  std::vector<ImpedanceEvent> events;
  PilotImpedance previous = initial;
  double previous_t = 0.0;
  std::string previous_key;
  for (const Section& e : s.list("events", {"type", "t", "rise_time", "Jp", "Dp", "Kp"})) {
    e.requiredChoice("type", {"clench"});
    const double t = e.requiredNumber("t", nonNegative(), "s");
    if (!previous_key.empty() && t < previous_t) {
      e.failValue("t", "a finite number >= " + previous_key + " = " + formatNumber(previous_t) +
                           " (events in time order) [s]");
    }
    PilotImpedance target;
    target.Jp = e.number("Jp", nonNegative(), "kg.m^2", previous.Jp);
    target.Dp = e.number("Dp", nonNegative(), "N.m.s/rad", previous.Dp);
    target.Kp = e.number("Kp", nonNegative(), "N.m/rad", previous.Kp);
    events.push_back(PilotImpedanceProfile::clench(t, target, e.number("rise_time", nonNegative(), "s", 0.2)));
    previous = target;
    previous_t = t;
    previous_key = e.keyPath("t");
  }
  PilotModel pilot;
  try {
    pilot.impedance = PilotImpedanceProfile(initial, std::move(events));
  } catch (const std::invalid_argument& ex) {
    s.fail(s.path() + ": " + ex.what());
  }
  pilot.torque = readTorqueProfile(s, "torque");
  return pilot;
}

// Scenario `controller`: relative to the scenario file's directory, then to the package root.
std::string resolveControllerFile(const Section& top) {
  const std::string ref = top.requiredString("controller");
  const fs::path p(ref);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    fs::path dir = fs::path(top.source()).parent_path();
    if (dir.empty()) dir = ".";
    candidates.push_back(dir / p);
    if (const auto root = findPackageRoot(dir.string())) candidates.push_back(fs::path(*root) / p);
  }
  std::string looked;
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
    looked += (looked.empty() ? "" : ", ") + c.lexically_normal().string();
  }
  top.failValue("controller", "an existing controller YAML file, relative to the scenario's directory or to the "
                              "package root (looked for: " + looked + ")");
}

}  // namespace

std::optional<std::string> checkAdmittance(const AdmittanceParams& p, const AdmittanceLimits& l) {
  if (auto e = checkOne("Ja", p.Ja, positive(), "kg.m^2")) return e;
  if (auto e = checkOne("Da", p.Da, nonNegative(), "N.m.s/rad")) return e;
  if (auto e = checkOne("Ka", p.Ka, nonNegative(), "N.m/rad")) return e;
  if (auto e = checkOne("Ja", p.Ja, closed(l.Ja_min, l.Ja_max), "kg.m^2")) return e;
  if (auto e = checkOne("Da", p.Da, closed(l.Da_min, l.Da_max), "N.m.s/rad")) return e;
  if (auto e = checkOne("Ka", p.Ka, closed(l.Ka_min, l.Ka_max), "N.m/rad")) return e;
  return std::nullopt;
}

YokeConfig parseYokeConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "",
                    {"plant", "rate_hz", "command_delay", "motor_kt", "torque_limit", "smoothing_time",
                     "fade_in_time", "tare_on_start", "admittance", "admittance_limits", "safety",
                     "pilot_envelope"});
  YokeConfig c;
  const Section plant = top.child("plant", {"k", "f", "Jm", "Jy", "gear_ratio"});
  c.plant.k = plant.requiredNumber("k", positive(), "N.m/rad");
  c.plant.f = plant.requiredNumber("f", nonNegative(), "N.m.s/rad");
  c.plant.Jm = plant.requiredNumber("Jm", positive(), "kg.m^2");
  c.plant.Jy = plant.requiredNumber("Jy", positive(), "kg.m^2");
  c.plant.gear_ratio = plant.requiredNumber("gear_ratio", positive(), "-");

  c.rate_hz = top.requiredNumber("rate_hz", positive(), "Hz");
  c.command_delay = static_cast<int>(top.integer("command_delay", 0, 1000, "samples", c.command_delay));
  c.motor_kt = top.requiredNumber("motor_kt", positive(), "N.m/A");
  c.torque_limit = top.number("torque_limit", positive(), "N.m", c.torque_limit);
  c.smoothing_time = top.number("smoothing_time", nonNegative(), "s", c.smoothing_time);
  c.fade_in_time = top.number("fade_in_time", nonNegative(), "s", c.fade_in_time);
  c.tare_on_start = top.boolean("tare_on_start", c.tare_on_start);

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

  const Section adm = top.child("admittance", {"Ja", "Da", "Ka"});
  c.admittance = readAdmittance(adm, c.admittance);
  if (auto why = checkAdmittance(c.admittance, L)) top.fail("admittance." + *why + " (admittance_limits)");

  const Section s = top.child("safety", {"peak_current", "peak_tolerance_time", "continuous_current",
                                         "i2t_time_constant", "torque_sensor_max", "theta_max", "omega_max",
                                         "state_timeout", "deadline_miss_cycles", "watchdog_cycles",
                                         "hard_torque_clamp"});
  SafetyLimits& S = c.safety;
  S.peak_current = s.number("peak_current", positive(), "A", S.peak_current);
  S.peak_tolerance_time = s.number("peak_tolerance_time", nonNegative(), "s", S.peak_tolerance_time);
  S.continuous_current = s.number("continuous_current", positive(), "A", S.continuous_current);
  S.i2t_time_constant = s.number("i2t_time_constant", positive(), "s", S.i2t_time_constant);
  S.torque_sensor_max = s.number("torque_sensor_max", positive(), "N.m", S.torque_sensor_max);
  S.theta_max = s.number("theta_max", positive(), "rad", S.theta_max);
  S.omega_max = s.number("omega_max", positive(), "rad/s", S.omega_max);
  S.state_timeout = s.number("state_timeout", positive(), "s", S.state_timeout);
  S.deadline_miss_cycles = static_cast<int>(s.integer("deadline_miss_cycles", 1, 100000, "cycles", S.deadline_miss_cycles));
  S.watchdog_cycles = static_cast<int>(s.integer("watchdog_cycles", 1, 100000, "cycles", S.watchdog_cycles));
  S.hard_torque_clamp = s.number("hard_torque_clamp", positive(), "N.m", S.hard_torque_clamp);
  requireAtMost(s, "continuous_current", S.continuous_current, s.keyPath("peak_current"), S.peak_current, "A");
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

ControllerConfig parseControllerConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "", {"type", "name", "description", "pd", "state_space"});
  ControllerConfig c;
  const std::string type = top.requiredChoice("type", {"pd", "state_space"});
  c.type = type == "pd" ? ControllerConfig::Type::kPd : ControllerConfig::Type::kStateSpace;
  c.name = top.string("name", type);
  c.description = top.string("description", "");
  const std::string other = type == "pd" ? "state_space" : "pd";
  if (top.has(other)) {
    top.fail("key '" + other + "' given but type = " + type + ": remove it or set type: " + other);
  }
  top.requireKey(type, "the " + type + " controller's parameters");

  if (c.type == ControllerConfig::Type::kPd) {
    const Section pd = top.child("pd", {"Kp", "Kv", "tau_v"});
    c.pd.Kp = pd.requiredNumber("Kp", nonNegative(), "N.m/rad");
    c.pd.Kv = pd.requiredNumber("Kv", nonNegative(), "N.m.s/rad");
    c.pd.tau_v = pd.number("tau_v", positive(), "s", c.pd.tau_v);
    return c;
  }

  const Section ss = top.child("state_space", {"A", "B", "C", "D", "domain", "sample_time", "input_scale",
                                               "output_scale", "prewarp_rad_s"});
  const Eigen::MatrixXd A = ss.requiredMatrix("A");
  const Eigen::MatrixXd B = ss.requiredMatrix("B");
  const Eigen::MatrixXd C = ss.requiredMatrix("C");
  const Eigen::MatrixXd D = ss.requiredMatrix("D");
  const long n = static_cast<long>(A.rows());
  auto shape = [](const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + " x " + std::to_string(m.cols()); };
  const std::string why_n = " (n = " + std::to_string(n) + " states from A; inputs theta_ref - theta_y, theta_m, C_mes)";
  if (A.cols() != n) ss.fail(ss.keyPath("A") + " = <" + shape(A) + " matrix>: must be square, n x n");
  if (B.rows() != n || B.cols() != 3) {
    ss.fail(ss.keyPath("B") + " = <" + shape(B) + " matrix>: must be " + std::to_string(n) + " x 3" + why_n);
  }
  if (C.rows() != 1 || C.cols() != n) {
    ss.fail(ss.keyPath("C") + " = <" + shape(C) + " matrix>: must be 1 x " + std::to_string(n) + why_n);
  }
  if (D.rows() != 1 || D.cols() != 3) ss.fail(ss.keyPath("D") + " = <" + shape(D) + " matrix>: must be 1 x 3" + why_n);

  const std::string domain = ss.requiredChoice("domain", {"continuous", "discrete"});
  double ts = 0.0;
  if (domain == "discrete") {
    ts = ss.requiredNumber("sample_time", positive(), "s");
  } else if (ss.has("sample_time")) {
    ss.failValue("sample_time", "absent when domain = continuous (the loop period is used) [s]");
  }
  StateSpaceControllerSpec& spec = c.state_space;
  spec.name = c.name;
  spec.system = StateSpace(A, B, C, D, ts);
  spec.input_scale = ss.vector("input_scale", 3, Eigen::Vector3d::Ones(), "-");
  spec.output_scale = ss.number("output_scale", anyNumber(), "-", 1.0);
  spec.prewarp_rad_s = ss.number("prewarp_rad_s", nonNegative(), "rad/s", 0.0);
  if (domain == "discrete" && spec.prewarp_rad_s != 0.0) {
    ss.failValue("prewarp_rad_s", "0 when domain = discrete (nothing is discretized) [rad/s]");
  }
  return c;
}

ControllerConfig loadControllerConfig(const std::string& path) {
  return parseControllerConfig(loadYamlFile(path), path);
}

ScenarioConfig parseScenarioConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "",
                    {"name", "description", "controller", "admittance", "duration", "pilot", "external_torque",
                     "sensors", "expected_final_theta_y", "yoke_overrides"});
  ScenarioConfig c;
  c.name = top.requiredString("name");
  c.description = top.string("description", "");
  c.controller_file = resolveControllerFile(top);
  c.controller = loadControllerConfig(c.controller_file);
  c.duration = top.requiredNumber("duration", positive(), "s");

  const Section adm = top.child("admittance", {"Ja", "Da", "Ka", "mode"});
  c.admittance = readAdmittance(adm, c.admittance);
  c.admittance_mode =
      adm.choice("mode", {"normal", "minimal"}, "normal") == "minimal" ? AdmittanceMode::kMinimal : AdmittanceMode::kNormal;

  c.pilot = readPilot(top);
  c.external_torque = readTorqueProfile(top, "external_torque");

  const Section sen = top.child("sensors", {"seed", "theta_y", "theta_m", "torque"});
  c.sensors.seed = static_cast<std::uint64_t>(
      sen.integer("seed", 0, std::numeric_limits<long long>::max(), "-", static_cast<long long>(c.sensors.seed)));
  c.sensors.theta_y = readChannel(sen, "theta_y", "rad");
  c.sensors.theta_m = readChannel(sen, "theta_m", "rad");
  c.sensors.torque = readChannel(sen, "torque", "N.m");

  c.expected_final_theta_y = top.number("expected_final_theta_y", anyNumber(), "rad", c.expected_final_theta_y);

  const Section ov = top.child("yoke_overrides",
                               {"rate_hz", "command_delay", "torque_limit", "smoothing_time", "fade_in_time"});
  YokeOverrides& o = c.yoke_overrides;
  if (ov.has("rate_hz")) o.rate_hz = ov.number("rate_hz", positive(), "Hz", 0.0);
  if (ov.has("command_delay")) o.command_delay = static_cast<int>(ov.integer("command_delay", 0, 1000, "samples", 0));
  if (ov.has("torque_limit")) o.torque_limit = ov.number("torque_limit", positive(), "N.m", 0.0);
  if (ov.has("smoothing_time")) o.smoothing_time = ov.number("smoothing_time", nonNegative(), "s", 0.0);
  if (ov.has("fade_in_time")) o.fade_in_time = ov.number("fade_in_time", nonNegative(), "s", 0.0);
  return c;
}

ScenarioConfig loadScenarioConfig(const std::string& path) { return parseScenarioConfig(loadYamlFile(path), path); }

YokeConfig applyOverrides(const YokeConfig& yoke, const YokeOverrides& o, const std::string& source) {
  YokeConfig c = yoke;
  if (o.rate_hz) c.rate_hz = *o.rate_hz;
  if (o.command_delay) c.command_delay = *o.command_delay;
  if (o.torque_limit) c.torque_limit = *o.torque_limit;
  if (o.smoothing_time) c.smoothing_time = *o.smoothing_time;
  if (o.fade_in_time) c.fade_in_time = *o.fade_in_time;
  if (!(c.torque_limit <= c.safety.hard_torque_clamp)) {
    throw ConfigError(source + ": yoke_overrides.torque_limit = " + formatNumber(c.torque_limit) +
                      ": must be a finite number <= safety.hard_torque_clamp = " +
                      formatNumber(c.safety.hard_torque_clamp) + " [N.m]");
  }
  return c;
}

std::optional<std::string> findPackageRoot(const std::string& start) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(start.empty() ? "." : start), ec);
  if (ec) return std::nullopt;
  if (!fs::is_directory(p, ec)) p = p.parent_path();
  for (;;) {
    if (fs::is_regular_file(p / "config" / "yoke.yaml", ec)) return p.lexically_normal().string();
    if (p == p.parent_path() || p.empty()) return std::nullopt;
    p = p.parent_path();
  }
}

std::unique_ptr<PositionController> makeController(const ControllerConfig& config, double sample_time) {
  const std::string who = "controller '" + config.name + "'";
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    throw ConfigError(who + ": sample_time = " + formatNumber(sample_time) + ": must be a finite number > 0 [s]");
  }
  try {
    if (config.type == ControllerConfig::Type::kPd) {
      return std::make_unique<PdController>(config.pd, sample_time, config.name);
    }
    const StateSpace& sys = config.state_space.system;
    if (sys.isDiscrete() && std::abs(sys.sample_time - sample_time) > 1e-9 * sample_time) {
      throw ConfigError(who + ": state_space.sample_time = " + formatNumber(sys.sample_time) +
                        ": must equal the loop period " + formatNumber(sample_time) + " [s]");
    }
    return std::make_unique<StateSpaceController>(config.state_space, sample_time);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(who + ": " + e.what());
  }
}

PlantSimConfig makePlantSimConfig(const YokeConfig& yoke, const SensorModelSpec& sensors) {
  PlantSimConfig c;
  c.plant = yoke.plant;
  c.rate_hz = yoke.rate_hz;
  c.command_delay = yoke.command_delay;
  c.motor_kt = yoke.motor_kt;
  c.sensors = sensors;
  return c;
}

ControlLawConfig makeControlLawConfig(const YokeConfig& yoke) {
  ControlLawConfig c;
  c.sample_time = yoke.samplePeriod();
  c.torque_limit = yoke.torque_limit;
  c.fade_in_time = yoke.fade_in_time;
  c.smoothing_time = yoke.smoothing_time;
  c.tare_on_start = yoke.tare_on_start;
  return c;
}

}  // namespace active_yoke
