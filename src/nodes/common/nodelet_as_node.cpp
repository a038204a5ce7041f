#include "active_yoke/ros/nodelet_as_node.h"

#include <algorithm>
#include <exception>
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

#include "active_yoke/ros/realtime_priority.h"

namespace active_yoke {
namespace {

// Before any NodeHandle (roscpp starts its threads with the first one): ros::param talks to the master directly.
void applyProcessPriority() {
  int priority = 0;
  if (!ros::param::get("~realtime_priority", priority) || priority <= 0) return;
  const int inherited = std::max(1, std::min(99, priority) - 1);
  std::string refused = setRealtimePriority(inherited);
  const std::string memory = lockProcessMemory();
  if (!memory.empty()) refused += (refused.empty() ? "" : "; ") + std::string("mlockall: ") + memory;
  if (!refused.empty())
    ROS_WARN("%s: cannot run the process at SCHED_FIFO %d with locked memory: %s (normal priority)",
             ros::this_node::getName().c_str(), inherited, refused.c_str());
}

}  // namespace

int runNodeletAsNode(int argc, char** argv, const char* default_name, const char* nodelet_type) {
  ros::init(argc, argv, default_name);
  applyProcessPriority();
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

int runNodeletManager(int argc, char** argv, const char* default_name) {
  ros::init(argc, argv, default_name);
  applyProcessPriority();
  nodelet::Loader manager(true);  // load/unload services, ~num_worker_threads: the nodelet package's manager
  ros::spin();
  return 0;
}

}  // namespace active_yoke
