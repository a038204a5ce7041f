// ~faults/ of the simulated hardware backend into the core FaultInjection (core/sim/fault_injection.h lists the
// groups). A missing group is off. Unknown groups/keys and bad values are fatal errors naming the parameter.
#pragma once

#include <set>
#include <string>

#include <ros/ros.h>

#include "active_yoke/core/sim/fault_injection.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {

namespace detail {

inline void checkKeys(const ros::NodeHandle& nh, const std::string& group, const std::set<std::string>& allowed) {
  XmlRpc::XmlRpcValue value;
  nh.getParam(group, value);
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw params::ParamError(nh.resolveName(group) + ": must be a dictionary");
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!allowed.count(it->first)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw params::ParamError(nh.resolveName(group + "/" + it->first) + ": unknown key (allowed: " + list + ")");
    }
  }
}

inline bool readWindow(const ros::NodeHandle& nh, const std::string& group, FaultWindow& w,
                       bool duration_required) {
  if (!nh.hasParam(group)) return false;
  w.enabled = true;
  w.t_start = params::getDouble(nh, group + "/t_start", 0.0, 0.0, 1e9, "s");
  if (duration_required && !nh.hasParam(group + "/duration"))
    throw params::ParamError(nh.resolveName(group + "/duration") + ": required [s]");
  if (nh.hasParam(group + "/duration")) w.duration = params::getDouble(nh, group + "/duration", 0.0, 0.0, 1e9, "s");
  return true;
}

inline FaultInjection::Channel channel(const ros::NodeHandle& nh, const std::string& param, const std::string& ch) {
  if (ch == "theta_y") return FaultInjection::Channel::kThetaY;
  if (ch == "theta_m") return FaultInjection::Channel::kThetaM;
  if (ch == "torque") return FaultInjection::Channel::kTorque;
  throw params::ParamError(nh.resolveName(param) + " = '" + ch + "': must be one of theta_y, theta_m, torque" +
                           (param.find("dropout") != std::string::npos ? ", all" : ""));
}

}  // namespace detail

// `nh` is the private node handle; the groups live under ~faults/.
inline FaultInjection readFaultInjection(const ros::NodeHandle& nh) {
  FaultInjection f;
  if (!nh.hasParam("faults")) return f;
  detail::checkKeys(nh, "faults", {"current_spike", "sensor_dropout", "stuck_sensor", "stale_publishing"});
  if (detail::readWindow(nh, "faults/current_spike", f.current_spike, true)) {
    detail::checkKeys(nh, "faults/current_spike", {"t_start", "duration", "amplitude"});
    if (!nh.hasParam("faults/current_spike/amplitude"))
      throw params::ParamError(nh.resolveName("faults/current_spike/amplitude") + ": required [A]");
    f.spike_amplitude = params::getDouble(nh, "faults/current_spike/amplitude", 0.0, -1e6, 1e6, "A");
  }
  if (detail::readWindow(nh, "faults/sensor_dropout", f.sensor_dropout, true)) {
    detail::checkKeys(nh, "faults/sensor_dropout", {"t_start", "duration", "channel"});
    const std::string ch = params::getString(nh, "faults/sensor_dropout/channel", "all");
    if (ch == "all") f.dropout_channel = FaultInjection::Channel::kAll;
    else f.dropout_channel = detail::channel(nh, "faults/sensor_dropout/channel", ch);
  }
  if (detail::readWindow(nh, "faults/stuck_sensor", f.stuck_sensor, false)) {
    detail::checkKeys(nh, "faults/stuck_sensor", {"t_start", "duration", "channel"});
    f.stuck_channel = detail::channel(nh, "faults/stuck_sensor/channel",
                                      params::getString(nh, "faults/stuck_sensor/channel", ""));
  }
  if (detail::readWindow(nh, "faults/stale_publishing", f.stale_publishing, true))
    detail::checkKeys(nh, "faults/stale_publishing", {"t_start", "duration"});
  return f;
}

}  // namespace active_yoke
