#include "active_yoke/ros/nodelet_as_node.h"

#include <exception>

#include <nodelet/loader.h>
#include <ros/ros.h>

namespace active_yoke {

int runNodeletAsNode(int argc, char** argv, const char* default_name, const char* nodelet_type) {
  ros::init(argc, argv, default_name);
  nodelet::Loader loader(false);  // no load/unload services: this process hosts exactly one nodelet
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv(argv + 1, argv + argc);
  bool loaded = false;
  try {
    loaded = loader.load(ros::this_node::getName(), nodelet_type, remappings, my_argv);
  } catch (const std::exception& e) {
    // onInit() already logged the reason with ROS_FATAL.
    ROS_FATAL("%s: stopping: %s", ros::this_node::getName().c_str(), e.what());
  }
  if (!loaded) {
    ros::shutdown();
    return 1;
  }
  ros::spin();  // the nodelet's own queues are served by the loader's threads; this serves the global queue
  return 0;
}

}  // namespace active_yoke
