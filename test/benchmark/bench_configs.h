// The shipped configuration the benchmarks measure: config/yoke.yaml and config/controllers/<name>.yaml.
#pragma once

#include <string>

#include "active_yoke/core/config/config.h"

namespace active_yoke {
namespace bench {

inline const std::string& sourceRoot() {
  static const std::string root = ACTIVE_YOKE_SOURCE_DIR;
  return root;
}

inline const YokeConfig& yoke() {
  static const YokeConfig y = loadYokeConfig(sourceRoot() + "/config/yoke.yaml");
  return y;
}

inline ControllerConfig controller(const std::string& name) {
  return loadControllerConfig(sourceRoot() + "/config/controllers/" + name + ".yaml");
}

}  // namespace bench
}  // namespace active_yoke
