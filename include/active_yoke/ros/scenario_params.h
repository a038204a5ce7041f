// ~scenario_file of the simulated hardware: the pilot model and sensor noise of a scenario YAML.
#pragma once

#include <optional>
#include <string>

#include <ros/ros.h>

#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {
namespace params {

// "" (default) means none.
inline std::optional<ScenarioConfig> loadScenarioConfigParam(const ros::NodeHandle& pnh,
                                                             const std::string& name = "scenario_file") {
  const std::string given = getString(pnh, name, "");
  if (given.empty()) return std::nullopt;
  const std::string path = resolvePackagePath(given);
  try {
    return loadScenarioConfig(path);
  } catch (const std::exception& e) {
    throw ParamError(fullName(pnh, name) + " = '" + path + "': " + e.what());
  }
}

}  // namespace params
}  // namespace active_yoke
