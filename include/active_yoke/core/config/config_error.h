#pragma once

#include <stdexcept>

namespace active_yoke {

// Thrown for every invalid configuration value. what() reads like
//   "config/yoke.yaml: plant.k = -3: must be a finite number > 0 [N.m/rad]".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace active_yoke
