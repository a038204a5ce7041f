#include "active_yoke/ros/nodelet_as_node.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <exception>
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

#include "active_yoke/ros/realtime_priority.h"

namespace active_yoke {
namespace {

// Starts roscpp's own threads (the poll thread that reads every TCP link, the XML-RPC and rosout threads) at
// SCHED_FIFO ~realtime_priority - 1, which they inherit from the calling thread, then returns the calling thread
// to normal scheduling: the nodelet's and the manager's other threads are created from it later and must not
// run above the machine's normal load (a busy normal-priority thread at SCHED_FIFO starves a core).
// Before any NodeHandle (roscpp starts its threads with the first one): ros::param talks to the master directly.
void startRosThreadsAtPriority() {
  int priority = 0;
  if (!ros::param::get("~realtime_priority", priority) || priority <= 0) {
    ros::start();
    return;
  }
  const int inherited = std::max(1, std::min(99, priority) - 1);
  std::string refused = setRealtimePriority(inherited);
  const std::string memory = lockProcessMemory();
  if (!memory.empty()) refused += (refused.empty() ? "" : "; ") + std::string("mlockall: ") + memory;
  ros::start();
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  if (!refused.empty())
    ROS_WARN("%s: cannot run roscpp's threads at SCHED_FIFO %d with locked memory: %s (normal priority)",
             ros::this_node::getName().c_str(), inherited, refused.c_str());
}

}  // namespace

int runNodeletAsNode(int argc, char** argv, const char* default_name, const char* nodelet_type) {
  ros::init(argc, argv, default_name);
  startRosThreadsAtPriority();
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
  startRosThreadsAtPriority();
  nodelet::Loader manager(true);  // load/unload services, ~num_worker_threads: the nodelet package's manager
  ros::spin();
  return 0;
}

}  // namespace active_yoke
