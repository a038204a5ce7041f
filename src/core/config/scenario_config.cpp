// The schema of config/scenarios/*.yaml: a simulated session (pilot, sensors, external torque) on top of the
// yoke and controller schemas.
#include "active_yoke/core/config/scenario_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/package_root.h"
#include "config_reader.h"

namespace active_yoke {

using namespace config_detail;  // the checked readers of config_reader.h
namespace fs = std::filesystem;

namespace {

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

// Scenario `controller`: relative to the scenario file's directory, then to the package root above it, then to
// the running program's (a scenario written outside the package, e.g. yoke_feel_test --write-scenario /tmp/plan).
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
    if (const auto own = findPackageRootOfThisProgram()) {
      const fs::path c = fs::path(*own) / p;
      if (std::find(candidates.begin(), candidates.end(), c) == candidates.end()) candidates.push_back(c);
    }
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

TruePlant readTruePlant(const Section& s) {
  TruePlant t;
  if (s.has("k")) t.k = s.number("k", positive(), "N.m/rad", 0.0);
  if (s.has("f")) t.f = s.number("f", nonNegative(), "N.m.s/rad", 0.0);
  if (s.has("Jm")) t.Jm = s.number("Jm", positive(), "kg.m^2", 0.0);
  if (s.has("Jy")) t.Jy = s.number("Jy", positive(), "kg.m^2", 0.0);
  if (s.has("coulomb_friction")) t.coulomb_friction = s.number("coulomb_friction", nonNegative(), "N.m", 0.0);
  if (s.has("torque_offset")) t.torque_offset = s.number("torque_offset", anyNumber(), "N.m", 0.0);
  if (s.has("motor_kt")) t.motor_kt = s.number("motor_kt", positive(), "N.m/A", 0.0);
  return t;
}

const std::vector<std::string> kTruePlantKeys = {"k", "f", "Jm", "Jy", "coulomb_friction", "torque_offset", "motor_kt"};

}  // namespace

TruePlant parseTruePlant(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "", {"plant", "intervals", "verdict", "identified"});
  return readTruePlant(top.child("plant", kTruePlantKeys));
}

TruePlant loadTruePlantFile(const std::string& path) { return parseTruePlant(loadYamlFile(path), path); }

void applyTruePlant(PlantSimConfig& c, const TruePlant& t) {
  if (t.k) c.plant.k = *t.k;
  if (t.f) c.plant.f = *t.f;
  if (t.Jm) c.plant.Jm = *t.Jm;
  if (t.Jy) c.plant.Jy = *t.Jy;
  if (t.coulomb_friction) c.coulomb_friction = *t.coulomb_friction;
  if (t.torque_offset) c.sensors.torque.offset = *t.torque_offset;
  if (t.motor_kt) c.true_motor_kt = *t.motor_kt;
}

void applyBlockedFixture(PlantSimConfig& c) {
  c.fixture_stiffness = 1e7;
  c.fixture_damping = 2.0 * std::sqrt(1e7 * c.plant.Jy);
}

PlantSimConfig makeScenarioPlantSimConfig(const YokeConfig& yoke, const ScenarioConfig& scenario) {
  PlantSimConfig c = makePlantSimConfig(yoke, scenario.sensors);
  applyTruePlant(c, scenario.true_plant);
  if (scenario.fixture_blocked) applyBlockedFixture(c);
  return c;
}

ScenarioConfig parseScenarioConfig(const YAML::Node& node, const std::string& source) {
  const Section top(node, source, "",
                    {"name", "description", "controller", "admittance", "duration", "pilot", "external_torque",
                     "sensors", "expected_final_theta_y", "yoke_overrides", "true_plant", "fixture"});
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
                               {"rate_hz", "command_delay", "torque_limit", "smoothing_time", "fade_in_time",
                                "compensate_yoke"});
  YokeOverrides& o = c.yoke_overrides;
  if (ov.has("rate_hz")) o.rate_hz = ov.number("rate_hz", positive(), "Hz", 0.0);
  if (ov.has("command_delay")) o.command_delay = static_cast<int>(ov.integer("command_delay", 0, 1000, "samples", 0));
  if (ov.has("torque_limit")) o.torque_limit = ov.number("torque_limit", positive(), "N.m", 0.0);
  if (ov.has("smoothing_time")) o.smoothing_time = ov.number("smoothing_time", nonNegative(), "s", 0.0);
  if (ov.has("fade_in_time")) o.fade_in_time = ov.number("fade_in_time", nonNegative(), "s", 0.0);
  if (ov.has("compensate_yoke")) o.compensate_yoke = ov.boolean("compensate_yoke", false);
  c.true_plant = readTruePlant(top.child("true_plant", kTruePlantKeys));
  c.fixture_blocked = top.choice("fixture", {"free", "blocked"}, "free") == "blocked";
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
  if (o.compensate_yoke) c.compensate_yoke = *o.compensate_yoke;
  if (c.compensate_yoke && !(c.admittance_limits.Ja_min > c.plant.Jy)) {
    throw ConfigError(source + ": yoke_overrides.compensate_yoke = true: admittance_limits.Ja_min = " +
                      formatNumber(c.admittance_limits.Ja_min) + " kg.m^2 of the yoke config must be > plant.Jy = " +
                      formatNumber(c.plant.Jy) + " kg.m^2 (with compensation every Ja is the felt inertia)");
  }
  if (!(c.torque_limit <= c.safety.hard_torque_clamp)) {
    throw ConfigError(source + ": yoke_overrides.torque_limit = " + formatNumber(c.torque_limit) +
                      ": must be a finite number <= safety.hard_torque_clamp = " +
                      formatNumber(c.safety.hard_torque_clamp) + " [N.m]");
  }
  return c;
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


}  // namespace active_yoke
