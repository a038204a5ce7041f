#include "active_yoke/ros/nodelet_as_node.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <exception>
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

#include "active_yoke/core/util/realtime_priority.h"

namespace active_yoke {
namespace {

// Real time (~realtime_priority P > 0): locks the process's memory and starts roscpp's own threads (the poll
// thread that reads every TCP link, the XML-RPC and rosout threads) at SCHED_FIFO P - 1, which they inherit from
// the calling thread. Every thread of the process that may publish must stay above the machine's normal load:
// roscpp's publish holds one process-wide lock (TopicManager's advertised_topics_mutex_) while it serializes and
// writes to the sockets, so a normal-priority publisher preempted by a build holds a 1 kHz thread up for
// milliseconds (priority inversion). Hence `ProcessThreads`: the nodelet workers (diagnostics, reconfigure,
// timers, services) are created at P - 1 too; the main thread then returns to normal scheduling. Never below the
// poll thread: a worker answering a service call (hw/enable) wakes the poll thread from inside roscpp's
// Connection::write, and on the yoke's one CPU a poll thread above it preempted it there and spun on the socket's
// write event the worker had not finished arming, with the worker never scheduled again (seen in real time with
// plain nodes: hw/enable answered after minutes, the yoke not recoverable; scripts/fault_campaign_realtime). At
// equal SCHED_FIFO priority the woken poll thread waits until the worker blocks.
// Before any NodeHandle (roscpp starts its threads with the first one): ros::param talks to the master directly.
class ProcessThreads {
 public:
  ProcessThreads() {
    if (!ros::param::get("~realtime_priority", priority_) || priority_ <= 0) {
      priority_ = 0;
      ros::start();
      return;
    }
    priority_ = std::min(99, priority_);
    std::string refused = setRealtimePriority(std::max(1, priority_ - 1));
    // ~cpu (a yoke's process: its plain nodes or its own manager): roscpp's threads on the yoke's CPU too, so a
    // message that comes over TCP is read and handed to the loop on that CPU, with no other CPU to wake.
    bool lockstep = false;
    ros::param::get("/active_yoke/lockstep", lockstep);
    if (!lockstep && ros::param::get("~cpu", cpu_) && cpu_ >= 0) {
      CPU_ZERO(&all_);
      sched_getaffinity(0, sizeof(all_), &all_);
      const std::string pinned = pinThisThread(cpu_);
      if (!pinned.empty()) {
        ROS_WARN("%s: ~cpu = %d: %s (roscpp's threads run on any CPU)", ros::this_node::getName().c_str(), cpu_,
                 pinned.c_str());
        cpu_ = -1;
      }
    } else {
      cpu_ = -1;
    }
    const std::string memory = lockProcessMemory();
    if (!memory.empty()) refused += (refused.empty() ? "" : "; ") + std::string("mlockall: ") + memory;
    ros::start();
    // (the threads created from here on, the nodelet workers among them, inherit P - 1: see above)
    startTimerThreads();
    if (!refused.empty())
      ROS_WARN("%s: cannot run roscpp's threads at SCHED_FIFO %d with locked memory: %s (normal priority)",
               ros::this_node::getName().c_str(), priority_ - 1, refused.c_str());
  }
  // roscpp's three timer threads (ROS, wall and steady time) start with the first timer of their kind, from the
  // thread that creates it. In a manager that is the main thread at normal priority serving load_nodelet (onInit
  // runs there): the timer threads then ran at SCHED_OTHER, and each holds its TimerManager's locks while it queues a
  // timer's callback, locks the real-time threads take when they run it (the monitor's 5 ms staleness check, a
  // steady timer served by the monitor's thread). Preempted on the yoke's CPU with the locks held and starved by
  // the machine's normal load, such a thread stopped the monitor for 34 ms (perf sched trace of identify.launch in
  // real time: the monitor blocked on a futex from 36014.478 s until the steady timer thread ran again at .512 s)
  // and the hardware cut the drive on a stale verdict. Started here, at P - 1 and on the yoke's CPU, they inherit both.
  static void startTimerThreads() {
    ros::NodeHandle nh;  // ros::start() was called: the last NodeHandle going does not shut roscpp down
    ros::WallTimer wall = nh.createWallTimer(ros::WallDuration(3600.0), [](const ros::WallTimerEvent&) {}, true);
    ros::SteadyTimer steady =
        nh.createSteadyTimer(ros::WallDuration(3600.0), [](const ros::SteadyTimerEvent&) {}, true);
    ros::Timer ros_time = nh.createTimer(ros::Duration(3600.0), [](const ros::TimerEvent&) {}, true);
    wall.stop();
    steady.stop();
    ros_time.stop();
  }
  // Once the nodelet loader (and its worker threads) exist.
  void mainThreadToNormal() const {
    if (priority_ <= 0) return;
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    if (cpu_ >= 0) pthread_setaffinity_np(pthread_self(), sizeof(all_), &all_);
  }

 private:
  int priority_ = 0;
  int cpu_ = -1;
  cpu_set_t all_{};  // the process's CPUs before pinning, given back to the main thread
};

}  // namespace

int runNodeletAsNode(int argc, char** argv, const char* default_name, const char* nodelet_type) {
  ros::init(argc, argv, default_name);
  const ProcessThreads threads;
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
  threads.mainThreadToNormal();  // after onInit, which ran here and started the nodelet's own threads
  ros::spin();  // the nodelet's own queues are served by the loader's threads; this serves the global queue
  return 0;
}

int runNodeletManager(int argc, char** argv, const char* default_name) {
  ros::init(argc, argv, default_name);
  const ProcessThreads threads;
  nodelet::Loader manager(true);  // load/unload services, ~num_worker_threads: the nodelet package's manager
  threads.mainThreadToNormal();
  ros::spin();
  return 0;
}

}  // namespace active_yoke
