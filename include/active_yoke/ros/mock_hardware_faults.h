// Fault injection of the mock hardware (for tests), read from ~faults/ (times in sim seconds, i.e. plant
// sample time k T, the same in realtime and lockstep):
//   current_spike:    {t_start [s], duration [s], amplitude [A]}  added to the reported motor current
//   sensor_dropout:   {t_start [s], duration [s]}  theta_y, theta_m, torque_measured reported NaN
//   stuck_sensor:     {t_start [s], channel: theta_y|theta_m|torque, duration [s] (optional, default forever)}
//                     the channel keeps the value it had at t_start
//   stale_publishing: {t_start [s], duration [s]}  hw/state and /joint_states not published, plant keeps running
// A missing group is off. Unknown groups/keys and bad values are fatal errors naming the parameter.
#pragma once

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <ros/ros.h>

#include "active_yoke/core/command_guard.h"
#include "active_yoke/core/yoke_plant_sim.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {

struct FaultWindow {
  bool enabled = false;
  double t_start = 0.0;                                   // [s]
  double duration = std::numeric_limits<double>::infinity();  // [s]
  bool contains(double t) const { return enabled && t >= t_start && t < t_start + duration; }
};

struct MockFaults {
  enum class Channel { kThetaY, kThetaM, kTorque };
  FaultWindow current_spike;
  double spike_amplitude = 0.0;  // [A]
  FaultWindow sensor_dropout;
  FaultWindow stuck_sensor;
  Channel stuck_channel = Channel::kThetaY;
  FaultWindow stale_publishing;

  // Real-time state of the stuck channel.
  bool stuck_captured = false;
  double stuck_value = 0.0;

  // Applies the measurement faults at sample time t; returns fault bits (FAULT_SENSOR). No allocation.
  std::uint32_t apply(double t, PlantMeasurement& m) {
    std::uint32_t bits = 0;
    if (current_spike.contains(t)) m.motor_current += spike_amplitude;
    if (stuck_sensor.contains(t)) {
      double& channel = stuck_channel == Channel::kThetaY   ? m.theta_y
                        : stuck_channel == Channel::kThetaM ? m.theta_m
                                                            : m.torque_measured;
      if (!stuck_captured) {
        stuck_value = channel;
        stuck_captured = true;
      }
      channel = stuck_value;
    }
    if (sensor_dropout.contains(t)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      m.theta_y = nan;
      m.theta_m = nan;
      m.torque_measured = nan;
      bits |= fault::kSensor;
    }
    return bits;
  }
  bool suppressPublishing(double t) const { return stale_publishing.contains(t); }
};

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

}  // namespace detail

// `nh` is the private node handle; the groups live under ~faults/.
inline MockFaults readMockFaults(const ros::NodeHandle& nh) {
  MockFaults f;
  if (!nh.hasParam("faults")) return f;
  detail::checkKeys(nh, "faults", {"current_spike", "sensor_dropout", "stuck_sensor", "stale_publishing"});
  if (detail::readWindow(nh, "faults/current_spike", f.current_spike, true)) {
    detail::checkKeys(nh, "faults/current_spike", {"t_start", "duration", "amplitude"});
    if (!nh.hasParam("faults/current_spike/amplitude"))
      throw params::ParamError(nh.resolveName("faults/current_spike/amplitude") + ": required [A]");
    f.spike_amplitude = params::getDouble(nh, "faults/current_spike/amplitude", 0.0, -1e6, 1e6, "A");
  }
  if (detail::readWindow(nh, "faults/sensor_dropout", f.sensor_dropout, true))
    detail::checkKeys(nh, "faults/sensor_dropout", {"t_start", "duration"});
  if (detail::readWindow(nh, "faults/stuck_sensor", f.stuck_sensor, false)) {
    detail::checkKeys(nh, "faults/stuck_sensor", {"t_start", "duration", "channel"});
    const std::string ch = params::getString(nh, "faults/stuck_sensor/channel", "");
    if (ch == "theta_y") f.stuck_channel = MockFaults::Channel::kThetaY;
    else if (ch == "theta_m") f.stuck_channel = MockFaults::Channel::kThetaM;
    else if (ch == "torque") f.stuck_channel = MockFaults::Channel::kTorque;
    else
      throw params::ParamError(nh.resolveName("faults/stuck_sensor/channel") + " = '" + ch +
                               "': must be one of theta_y, theta_m, torque");
  }
  if (detail::readWindow(nh, "faults/stale_publishing", f.stale_publishing, true))
    detail::checkKeys(nh, "faults/stale_publishing", {"t_start", "duration"});
  return f;
}

}  // namespace active_yoke
