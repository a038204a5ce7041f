// config/controllers/*.yaml: the inner position controller (PD or state space).
#pragma once

#include <string>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/control/state_space_controller.h"

namespace YAML {
class Node;
}

namespace active_yoke {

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

ControllerConfig parseControllerConfig(const YAML::Node& node, const std::string& source);
ControllerConfig loadControllerConfig(const std::string& path);

}  // namespace active_yoke
