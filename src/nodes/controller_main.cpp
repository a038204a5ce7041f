// Plain-node form of active_yoke/Controller: loads the nodelet class in-process with nodelet::Loader (forwarding
// the command-line remappings), so the node and the nodelet run identical code. The node name becomes the
// nodelet name, so ~params and the private namespace are the same in both forms.
#include <exception>

#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "controller");
  nodelet::Loader loader(false);  // no load/unload services: this process hosts exactly one nodelet
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv(argv + 1, argv + argc);
  bool loaded = false;
  try {
    loaded = loader.load(ros::this_node::getName(), "active_yoke/Controller", remappings, my_argv);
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
