// Reading node parameters with the same validation as the core loader, and failing loudly.
//
// Every node reads ~config_file through active_yoke::loadYokeConfig, so a bad value fails identically in
// the offline tools and on the bench. Errors are thrown as ParamError whose message names the node, the
// parameter, the value and the allowed range; the caller logs it with ROS_FATAL (see reportFatal) and stops
// (plain node: ros::shutdown + non-zero exit; nodelet: rethrow from onInit - the manager's load fails and the
// launch file marks the loader required, so the whole suite stops).
//
// Not for the real-time path (allocates, reads the parameter server).
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <ros/ros.h>

#include "active_yoke/core/config.h"

namespace active_yoke {
namespace params {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "/pilot/hardware/config_file" for messages.
inline std::string fullName(const ros::NodeHandle& nh, const std::string& name) { return nh.resolveName(name); }

inline bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

// The package source/share directory: the ROS_PACKAGE_PATH entry holding this package, else the tree this
// header lives in (devel builds). Throws ParamError when neither is found.
inline std::string packageDir() {
  const char* rpp = std::getenv("ROS_PACKAGE_PATH");
  if (rpp) {
    std::stringstream ss(rpp);
    std::string entry;
    while (std::getline(ss, entry, ':')) {
      if (entry.empty()) continue;
      for (const std::string& dir : {entry, entry + "/active_yoke"}) {
        std::ifstream manifest(dir + "/package.xml");
        if (!manifest) continue;
        std::stringstream text;
        text << manifest.rdbuf();
        if (text.str().find("<name>active_yoke</name>") != std::string::npos) return dir;
      }
    }
  }
  std::string here = __FILE__;  // <pkg>/include/active_yoke/ros/param_helpers.h
  for (int i = 0; i < 4; ++i) {
    const auto slash = here.find_last_of('/');
    if (slash == std::string::npos) break;
    here.erase(slash);
  }
  if (!here.empty() && fileExists(here + "/package.xml")) return here;
  throw ParamError("active_yoke: cannot locate the package directory (not on ROS_PACKAGE_PATH); pass "
                   "absolute paths for ~config_file, ~controller_file and ~scenario_file");
}

// Absolute paths and paths that exist relative to the working directory are kept; other relative paths
// are taken relative to the package directory ("config/yoke.yaml").
inline std::string resolvePackagePath(const std::string& path) {
  if (path.empty() || path.front() == '/' || fileExists(path)) return path;
  return packageDir() + "/" + path;
}

inline std::string getString(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback) {
  std::string value;
  if (!nh.hasParam(name)) return fallback;
  if (!nh.getParam(name, value))
    throw ParamError(fullName(nh, name) + ": must be a string");
  return value;
}

inline bool getBool(const ros::NodeHandle& nh, const std::string& name, bool fallback) {
  if (!nh.hasParam(name)) return fallback;
  bool value = fallback;
  if (!nh.getParam(name, value)) {
    // roslaunch passes <param value="true"/> as bool, but an <arg> forwarded as a string stays a string.
    std::string text;
    if (nh.getParam(name, text) && (text == "true" || text == "false")) return text == "true";
    throw ParamError(fullName(nh, name) + ": must be a boolean (true|false)");
  }
  return value;
}

// A finite double in [min, max]; ints are accepted. `unit` goes into the message, e.g. "kg.m^2".
inline double getDouble(const ros::NodeHandle& nh, const std::string& name, double fallback, double min,
                        double max, const std::string& unit) {
  double value = fallback;
  if (nh.hasParam(name)) {
    int as_int = 0;
    if (nh.getParam(name, value)) {
    } else if (nh.getParam(name, as_int)) {
      value = as_int;
    } else {
      throw ParamError(fullName(nh, name) + ": must be a number [" + unit + "]");
    }
  }
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream msg;
    msg << fullName(nh, name) << " = " << value << ": must be a finite number in [" << min << ", " << max
        << "] [" << unit << "]";
    throw ParamError(msg.str());
  }
  return value;
}

inline int getInt(const ros::NodeHandle& nh, const std::string& name, int fallback, int min, int max,
                  const std::string& unit) {
  int value = fallback;
  if (nh.hasParam(name) && !nh.getParam(name, value))
    throw ParamError(fullName(nh, name) + ": must be an integer [" + unit + "]");
  if (value < min || value > max) {
    std::ostringstream msg;
    msg << fullName(nh, name) << " = " << value << ": must be an integer in [" << min << ", " << max << "] ["
        << unit << "]";
    throw ParamError(msg.str());
  }
  return value;
}

// ~config_file (default <pkg>/config/yoke.yaml) through loadYokeConfig, then the optional launch overrides
// ~Ja [kg.m^2], ~Da [N.m.s/rad], ~Ka [N.m/rad] of the start-up impedance, checked against the config's
// admittance_limits. A negative override value means "not given" (roslaunch args cannot be absent).
inline YokeConfig loadYokeConfigParam(const ros::NodeHandle& pnh) {
  const std::string path = resolvePackagePath(getString(pnh, "config_file", "config/yoke.yaml"));
  YokeConfig config;
  try {
    config = loadYokeConfig(path);
  } catch (const std::exception& e) {
    throw ParamError(fullName(pnh, "config_file") + " = '" + path + "': " + e.what());
  }
  AdmittanceParams adm = config.admittance;
  const auto overrideValue = [&pnh](const char* name, double& target) {
    if (!pnh.hasParam(name)) return;
    const double v = getDouble(pnh, name, -1.0, -1.0, 1e9, "SI");
    if (v >= 0.0) target = v;
  };
  overrideValue("Ja", adm.Ja);
  overrideValue("Da", adm.Da);
  overrideValue("Ka", adm.Ka);
  if (const auto why = checkAdmittance(adm, config.admittance_limits))
    throw ParamError(pnh.getNamespace() + ": start-up impedance (~Ja, ~Da, ~Ka or admittance in " + path +
                     "): " + *why);
  config.admittance = adm;
  return config;
}

// ~controller_file (default <pkg>/config/controllers/pd.yaml) through loadControllerConfig.
inline ControllerConfig loadControllerConfigParam(const ros::NodeHandle& pnh) {
  const std::string path = resolvePackagePath(getString(pnh, "controller_file", "config/controllers/pd.yaml"));
  try {
    return loadControllerConfig(path);
  } catch (const std::exception& e) {
    throw ParamError(fullName(pnh, "controller_file") + " = '" + path + "': " + e.what());
  }
}

// ~scenario_file: "" (default) means none.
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

// Logs a start-up failure the same way in every node.
inline void reportFatal(const std::string& who, const std::exception& e) {
  ROS_FATAL("%s: cannot start: %s", who.c_str(), e.what());
}

}  // namespace params
}  // namespace active_yoke
