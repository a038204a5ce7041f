// config/scenarios/*.yaml: a simulated session (controller, impedance, pilot, sensors, external torque). The
// only schema that needs the simulation types; the nodes of the control path do not include it.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/model/pilot_model.h"
#include "active_yoke/core/sim/sensor_model.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace active_yoke {

// Yoke-config items a scenario may override (scenario key `yoke_overrides`); unset = keep the yoke config's.
struct YokeOverrides {
  std::optional<double> rate_hz;         // [Hz]
  std::optional<int> command_delay;      // [samples]
  std::optional<double> torque_limit;    // [N.m]
  std::optional<double> smoothing_time;  // [s]
  std::optional<double> fade_in_time;    // [s]
  // admittance.compensate_yoke: the Fig. 7 scenario runs without (the paper's Ja is the admittance model's).
  std::optional<bool> compensate_yoke;   // [-]
};

// The plant a simulation simulates when it differs from the configured one (issue 19: identification is proved
// on a truth the suite is not configured with). Sim-only: the controller, the monitor and the analysis keep the
// yoke config's plant. Any subset of the keys; unset = the configured value. A YAML `plant:` section (scenario
// key `true_plant`, or a file of its own: loadTruePlantFile).
struct TruePlant {
  std::optional<double> k, f, Jm, Jy;       // [N.m/rad], [N.m.s/rad], [kg.m^2], [kg.m^2]
  std::optional<double> coulomb_friction;   // motor-side Coulomb friction [N.m]
  std::optional<double> torque_offset;      // torque-sensor offset [N.m] (replaces sensors.torque.offset)
  std::optional<double> motor_kt;           // the drive's true torque constant [N.m/A], motor side
};

// config/scenarios/*.yaml. Required keys: name, controller, duration; everything else is optional.
struct ScenarioConfig {
  std::string name;
  std::string description;
  std::string controller_file;        // resolved relative to the scenario file's directory, then the package
  AdmittanceParams admittance;
  AdmittanceMode admittance_mode = AdmittanceMode::kNormal;
  double duration = 10.0;             // [s]
  PilotModel pilot;
  PilotTorqueProfile external_torque;  // added at the admittance input (sec. 3.2 step test)
  SensorModelSpec sensors;
  double expected_final_theta_y = std::numeric_limits<double>::quiet_NaN();  // [rad], for the summary
  ControllerConfig controller;        // the file at controller_file, loaded and checked with the scenario
  YokeOverrides yoke_overrides;
  TruePlant true_plant;               // scenario key `true_plant` (sim only)
  bool fixture_blocked = false;       // scenario key `fixture: blocked` (the identification fixture holds the yoke)
};

// `plant:` of a true-plant YAML file (docs/identification.md); throws ConfigError naming key, value and range.
TruePlant parseTruePlant(const YAML::Node& plant, const std::string& source);
TruePlant loadTruePlantFile(const std::string& path);
// Applies a true plant to a simulation's settings (plant keys, coulomb_friction, true_motor_kt, the torque
// sensor's offset).
void applyTruePlant(PlantSimConfig& sim, const TruePlant& truth);
// The blocked-yoke fixture on a simulation: a 1e7 N.m/rad spring (critically damped on Jy) from the yoke to the
// frame, theta_y within 1e-6 rad at 10 N.m.
void applyBlockedFixture(PlantSimConfig& sim);
// makePlantSimConfig with the scenario's sensors, true plant and fixture.
PlantSimConfig makeScenarioPlantSimConfig(const YokeConfig& yoke, const ScenarioConfig& scenario);

// `yoke` with the scenario's overrides applied; re-checks the cross-field rules (throws ConfigError).
YokeConfig applyOverrides(const YokeConfig& yoke, const YokeOverrides& overrides, const std::string& source);

ScenarioConfig parseScenarioConfig(const YAML::Node& node, const std::string& source);
ScenarioConfig loadScenarioConfig(const std::string& path);

// The plant-simulation settings implied by a yoke config (and a scenario's sensors).
PlantSimConfig makePlantSimConfig(const YokeConfig& yoke, const SensorModelSpec& sensors = {});

}  // namespace active_yoke
