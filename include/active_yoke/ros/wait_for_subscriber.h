// Start-up gate: has a given node (e.g. the rosbag recorder) subscribed to every topic of a list?
// Used so that a recorded session starts at cycle 0 instead of losing the seconds the recorder needs to start.
// Asks the master (getSystemState); call it off the real-time path, before the loop starts.
#pragma once

#include <string>
#include <vector>

#include <ros/master.h>
#include <ros/names.h>
#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace active_yoke {

// A recorder loaded into the yokes' own manager (RecorderNodelet, node /record) says it with its parameter
// ~recording instead: the master lists the manager as the subscriber, as it does for the controller. roslaunch
// clears the node's private parameters (clear_params) so a stale value of an earlier run does not count.
inline bool nodeSubscribesAll(const std::string& node, const std::vector<std::string>& topics) {
  bool recording = false;
  if (ros::param::get(ros::names::resolve(node) + "/recording", recording)) return recording;
  // The console's bridge, in the manager too, says it likewise with ~subscribed (every yoke's hw/state subscribed
  // for a client).
  bool subscribed = false;
  if (ros::param::get(ros::names::resolve(node) + "/subscribed", subscribed)) return subscribed;
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 2) return false;
  XmlRpc::XmlRpcValue& subscribers = payload[1];  // [[topic, [node, ...]], ...]
  const std::string wanted = ros::names::resolve(node);
  for (const auto& topic : topics) {
    const std::string resolved = ros::names::resolve(topic);
    bool found = false;
    for (int i = 0; i < subscribers.size() && !found; ++i) {
      if (static_cast<std::string>(subscribers[i][0]) != resolved) continue;
      for (int j = 0; j < subscribers[i][1].size(); ++j)
        if (static_cast<std::string>(subscribers[i][1][j]) == wanted) found = true;
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace active_yoke
