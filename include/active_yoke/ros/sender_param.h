// Reads a "who may speak" parameter (~authorized_publisher, ~monitor_publisher, ~controller_publisher): a node
// or nodelet name, relative names resolved in the yoke's namespace, into the core rule SenderIdentity.
#pragma once

#include <string>

#include <ros/names.h>
#include <ros/node_handle.h>
#include <ros/this_node.h>

#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {
namespace params {

inline SenderIdentity senderIdentityParam(const ros::NodeHandle& pnh, const std::string& yoke_namespace,
                                          const std::string& param) {
  std::string name = getString(pnh, param, "");
  if (!name.empty() && name.front() != '/') name = ros::names::append(yoke_namespace, name);
  return SenderIdentity(name, ros::this_node::getName());
}

}  // namespace params
}  // namespace active_yoke
