// config/yoke.yaml: the bench's plant, loop, impedance, safety limits and pilot envelope. Every error names the
// key, the value and what is allowed (ConfigError).
#pragma once

#include <string>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/control/admittance_limits.h"
#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/model/pilot_envelope.h"
#include "active_yoke/core/model/yoke_plant.h"
#include "active_yoke/core/safety/safety_limits.h"

namespace YAML {
class Node;
}

namespace active_yoke {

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
  double enable_torque_max = 1.0;          // no enable (and no tare) while |C_mes| is above this [N.m]
  double resume_time = 0.05;               // command ramp after an enable or a rejected input [s]
  AdmittanceParams admittance;             // start-up impedance
  // admittance.compensate_yoke: every Ja (start-up, limits, requests) is the FELT inertia and the loop removes the
  // yoke's own (ControlLawConfig::compensate_yoke); then admittance.Ja and admittance_limits.Ja_min must exceed
  // plant.Jy.
  bool compensate_yoke = false;  // off when the key is absent; the shipped config/yoke.yaml turns it on
  AdmittanceLimits admittance_limits;
  SafetyLimits safety;
  PilotEnvelope pilot_envelope;
  double samplePeriod() const { return 1.0 / rate_hz; }
};

YokeConfig parseYokeConfig(const YAML::Node& node, const std::string& source);
YokeConfig loadYokeConfig(const std::string& path);

}  // namespace active_yoke
