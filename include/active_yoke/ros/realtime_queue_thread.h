// One thread serving a ros::CallbackQueue, at SCHED_FIFO when asked (realtime_priority.h): the control-path
// callbacks of a node (hardware commands and verdicts, the controller's states, the monitor's states) run there,
// not on roscpp's or the nodelet manager's normal-priority threads, which a busy machine delays by milliseconds.
// ros::AsyncSpinner cannot set its thread's priority, hence this.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "active_yoke/core/util/realtime_priority.h"

namespace active_yoke {

class RealtimeQueueThread {
 public:
  RealtimeQueueThread() = default;
  RealtimeQueueThread(const RealtimeQueueThread&) = delete;
  RealtimeQueueThread& operator=(const RealtimeQueueThread&) = delete;
  ~RealtimeQueueThread() { stop(); }

  // Starts serving `queue`. `on_refused(why)` is called from the new thread when the priority (or the memory
  // lock) was refused, so the node can warn once; priority 0 = normal scheduling, nothing locked.
  // `name`: the thread's name (nameThisThread); `cpu` >= 0: pinned there (pinThisThread), when refused said as
  // the priority is.
  void start(ros::CallbackQueue* queue, int priority, std::function<void(const std::string&)> on_refused,
             const std::string& name, int cpu = -1) {
    running_.store(true);
    thread_ = std::thread([this, queue, priority, on_refused, name, cpu] {
      nameThisThread(name);
      const std::string refused = enterRealtime(priority, cpu);
      if (!refused.empty() && on_refused) on_refused(refused);
      while (running_.load(std::memory_order_relaxed) && ros::ok()) queue->callAvailable(ros::WallDuration(0.01));
    });
  }

  void stop() {
    running_.store(false);
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace active_yoke
