// Loading and validating the YAML configuration (yaml-cpp). One loader for every tool and node, so a value
// is checked the same way everywhere. Every error names the key, the value and what is allowed.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "active_yoke/core/admittance_model.h"
#include "active_yoke/core/control_law.h"
#include "active_yoke/core/pd_controller.h"
#include "active_yoke/core/pilot_model.h"
#include "active_yoke/core/position_controller.h"
#include "active_yoke/core/sensor_model.h"
#include "active_yoke/core/state_space_controller.h"
#include "active_yoke/core/yoke_plant.h"
#include "active_yoke/core/yoke_plant_sim.h"

namespace YAML {
class Node;
}

namespace active_yoke {

// Thrown for every invalid configuration value. what() reads like
//   "config/yoke.yaml: plant.k = -3: must be a finite number > 0 [N.m/rad]".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bounds on the impedance a user may request (live or at start-up), on top of checkAdmittance().
struct AdmittanceLimits {
  double Ja_min = 0.02, Ja_max = 10.0;  // [kg.m^2]
  double Da_min = 0.0, Da_max = 50.0;   // [N.m.s/rad]
  double Ka_min = 0.0, Ka_max = 200.0;  // [N.m/rad]
};
// Why `p` is refused (non-physical or outside `limits`), naming the parameter, value and range.
std::optional<std::string> checkAdmittance(const AdmittanceParams& p, const AdmittanceLimits& limits);

// Limits enforced by the monitor and the hardware side.
struct SafetyLimits {
  double peak_current = 12.0;          // [A]
  double peak_tolerance_time = 0.02;   // time |i| may stay above peak_current [s]
  double continuous_current = 5.0;     // I2t model threshold [A]
  double i2t_time_constant = 2.0;      // [s]: (i^2 - Ic^2) integrated, trips at (Ipeak^2 - Ic^2) * this
  double torque_sensor_max = 40.0;     // torque-sensor overload [N.m]
  double theta_max = 1.0;              // |theta_y| limit [rad]
  double omega_max = 10.0;             // |omega_y| limit [rad/s]
  double state_timeout = 0.02;         // hardware state older than this is stale [s]
  int deadline_miss_cycles = 10;       // consecutive cycles without a command before a trip [-]
  int watchdog_cycles = 5;             // hardware side: cycles without a fresh command -> zero torque [-]
  double hard_torque_clamp = 25.0;     // hardware-side clamp on any command [N.m]
};

// Pilot envelope used by the safe-impedance check (issue: robustness).
struct PilotEnvelope {
  double Jp_max = 0.06;       // [kg.m^2]
  double Kp_max = 0.0;        // [N.m/rad]
  double Dp_min = 0.0, Dp_max = 0.0;  // [N.m.s/rad]
  double margin_factor = 1.2;  // required robust margin safety factor [-], >= 1
};

// config/yoke.yaml. Required keys: plant.{k, f, Jm, Jy, gear_ratio}, rate_hz, motor_kt (the identified bench
// itself must never silently fall back to defaults); everything else is optional.
struct YokeConfig {
  YokePlantParams plant;
  double rate_hz = 1000.0;                 // [Hz]
  int command_delay = 1;                   // [samples]
  double motor_kt = 0.1;                   // [N.m/A], motor side
  double torque_limit = 20.0;              // controller clamp on C_m [N.m]
  double smoothing_time = 0.2;             // [s]
  double fade_in_time = 0.5;               // [s]
  bool tare_on_start = false;              // subtract the torque reading taken at start-up from C_mes
  AdmittanceParams admittance;             // start-up impedance
  AdmittanceLimits admittance_limits;
  SafetyLimits safety;
  PilotEnvelope pilot_envelope;
  double samplePeriod() const { return 1.0 / rate_hz; }
};

// config/controllers/*.yaml (required: type, and its section: pd.{Kp, Kv} or state_space.{A, B, C, D, domain},
// plus state_space.sample_time when the domain is discrete): `type: pd` with `pd: {Kp, Kv, tau_v}`, or `type: state_space` with
// `state_space: {A, B, C, D, domain: continuous|discrete, sample_time, input_scale, output_scale, prewarp_rad_s}`.
struct ControllerConfig {
  enum class Type { kPd, kStateSpace };
  Type type = Type::kPd;
  std::string name = "pd";
  std::string description;
  PdGains pd;
  StateSpaceControllerSpec state_space;
};

// Yoke-config items a scenario may override (scenario key `yoke_overrides`); unset = keep the yoke config's.
struct YokeOverrides {
  std::optional<double> rate_hz;         // [Hz]
  std::optional<int> command_delay;      // [samples]
  std::optional<double> torque_limit;    // [N.m]
  std::optional<double> smoothing_time;  // [s]
  std::optional<double> fade_in_time;    // [s]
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
};

// `yoke` with the scenario's overrides applied; re-checks the cross-field rules (throws ConfigError).
YokeConfig applyOverrides(const YokeConfig& yoke, const YokeOverrides& overrides, const std::string& source);

// The nearest directory at or above `start` (a file or a directory) that holds config/yoke.yaml: the package
// root used to resolve controller references and to find the default yoke config.
std::optional<std::string> findPackageRoot(const std::string& start);

YokeConfig parseYokeConfig(const YAML::Node& node, const std::string& source);
YokeConfig loadYokeConfig(const std::string& path);
ControllerConfig parseControllerConfig(const YAML::Node& node, const std::string& source);
ControllerConfig loadControllerConfig(const std::string& path);
ScenarioConfig parseScenarioConfig(const YAML::Node& node, const std::string& source);
ScenarioConfig loadScenarioConfig(const std::string& path);

// Builds the inner controller at the given period (throws ConfigError on an inconsistent config).
std::unique_ptr<PositionController> makeController(const ControllerConfig& config, double sample_time);
// The plant-simulation settings implied by a yoke config (and a scenario's sensors).
PlantSimConfig makePlantSimConfig(const YokeConfig& yoke, const SensorModelSpec& sensors = {});
ControlLawConfig makeControlLawConfig(const YokeConfig& yoke);

}  // namespace active_yoke
