// Reading node parameters with the same validation as the core loader, and failing loudly.
//
// The configuration files themselves are read by config_params.h through the core's schema, so a bad value
// fails identically in the offline tools and on the bench. Errors are thrown as ParamError whose message names the node, the
// parameter, the value and the allowed range; the caller logs it with ROS_FATAL (see reportFatal) and stops
// (plain node: ros::shutdown + non-zero exit; nodelet: rethrow from onInit - the manager's load fails and the
// launch file marks the loader required, so the whole suite stops).
//
// Not for the real-time path (allocates, reads the parameter server).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/ros.h>


namespace active_yoke {
namespace params {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "/pilot/hardware/config_file" for messages.
inline std::string fullName(const ros::NodeHandle& nh, const std::string& name) { return nh.resolveName(name); }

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

// The suite's one clock-mode switch, /active_yoke/lockstep (sim.launch and the tests set it): true = every node
// follows /clock from lockstep_clock; false = real time.
inline bool lockstepMode(const ros::NodeHandle& nh) { return getBool(nh, "/active_yoke/lockstep", false); }

// ~cpu: the CPU a yoke's real-time threads (hardware loop, controller, monitor, their telemetry) are pinned to,
// -1 = any. Only in real time with SCHED_FIFO (`realtime_priority` > 0): at normal scheduling a pinned thread
// could not escape a busy CPU, and lockstep needs no deadline. Returns the CPU to pin to, or -1.
inline int realtimeCpu(const ros::NodeHandle& pnh, int realtime_priority, bool lockstep) {
  const int cpu = getInt(pnh, "cpu", -1, -1, 1023, "CPU index for the yoke's real-time threads, -1 = any");
  return realtime_priority > 0 && !lockstep ? cpu : -1;
}

// A list of strings given as a YAML list or as one space-separated string (what a launch-file arg can carry).
inline std::vector<std::string> getStringList(const ros::NodeHandle& nh, const std::string& name,
                                              std::vector<std::string> fallback) {
  std::vector<std::string> list;
  if (nh.getParam(name, list)) return list;
  std::string text;
  if (nh.getParam(name, text)) {
    std::istringstream words(text);
    for (std::string w; words >> w;) list.push_back(w);
    return list;
  }
  if (nh.hasParam(name)) throw ParamError(nh.resolveName(name) + ": must be a list of strings");
  return fallback;
}

// Logs a start-up failure the same way in every node.
inline void reportFatal(const std::string& who, const std::exception& e) {
  ROS_FATAL("%s: cannot start: %s", who.c_str(), e.what());
}

}  // namespace params
}  // namespace active_yoke
