// Plain-node form of a suite nodelet: loads the nodelet class in-process with nodelet::Loader (forwarding the
// command-line remappings), so the node and the nodelet run identical code. The node name becomes the nodelet
// name, so ~params and the private namespace are the same in both forms.
#pragma once

namespace active_yoke {

// ros::init with `default_name`, load `nodelet_type` (e.g. "active_yoke/Controller"), spin. Returns the process
// exit code: 1 if the nodelet could not be loaded (its onInit() has already said why with ROS_FATAL).
int runNodeletAsNode(int argc, char** argv, const char* default_name, const char* nodelet_type);

}  // namespace active_yoke
