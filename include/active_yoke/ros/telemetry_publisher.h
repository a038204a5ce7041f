// Telemetry off the control path, in the manner of realtime_tools' RealtimePublisher but without its lock: the
// 1 kHz thread copies a message into a single-producer/single-consumer ring (wait-free, no allocation once the
// slots hold strings and arrays of the message's size) and a lower-priority thread publishes it. roscpp's publish
// serializes and writes to a socket for every TCP subscriber (a recorder, rostopic): not in the cycle.
//
// The publishing thread publishes each as a message of its own pool (zero copy to a subscriber in the same process).
// Every message is published, in order, unless the ring is full (the publishing thread descheduled for a whole
// ring): then the newest is dropped and counted. `direct` (lockstep) publishes from the caller's thread, so the
// recorded order of a deterministic run does not depend on a second thread.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <ros/ros.h>

#include "active_yoke/core/util/message_pool.h"
#include "active_yoke/core/util/spsc_ring.h"
#include "active_yoke/core/util/realtime_priority.h"

namespace active_yoke {

// The priority of a thread that takes messages from roscpp's queues without publishing (the recorder's writer, the
// bridge's data thread) for a node at ~realtime_priority P: P - 2 (below the loops, the monitor and the coupling
// loop), 0 (normal) when P is 0.
inline int telemetryPriority(int realtime_priority) {
  return realtime_priority > 0 ? (realtime_priority > 3 ? realtime_priority - 2 : 1) : 0;
}

// The priority of a thread that publishes through roscpp (TelemetryPublisher's) for a node at ~realtime_priority P:
// P - 1, the priority of roscpp's poll thread (src/nodes/common/nodelet_as_node.cpp), never below it. A publish to a
// subscriber in another process arms the socket's write event (TransportTCP::enableWrite: epoll_ctl with POLLOUT,
// then `expecting_write_ = true`). A poll thread above the publisher, on the same CPU (a yoke's threads are pinned
// to its CPU), is woken by the epoll_ctl and preempts the publisher between the two: it sees POLLOUT, which its
// transport does not expect yet and ignores, and polls again at once (level-triggered), for ever, the publisher never
// scheduled to finish: a livelock that took the yoke's CPU (the hardware node's service worker was caught in it,
// docs/safety.md section 4). At equal SCHED_FIFO priority the woken poll thread waits until the publisher sleeps.
// 0 (normal) when P is 0.
inline int publisherPriority(int realtime_priority) {
  return realtime_priority > 0 ? (realtime_priority > 2 ? realtime_priority - 1 : 1) : 0;
}

template <class Msg>
class TelemetryPublisher {
 public:
  TelemetryPublisher() = default;
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;
  ~TelemetryPublisher() { stop(); }

  // `prototype` sizes the slots (its strings and arrays as long as the messages will be). `capacity` messages
  // are held while the publishing thread is behind.
  // `priority` > 0: the publishing thread runs at SCHED_FIFO `priority` (publisherPriority: below the loops, with
  // roscpp's poll thread): roscpp's publish holds
  // a process-wide lock that the 1 kHz threads take too, so a publisher preempted by the machine's normal load
  // would hold them up (priority inversion); 0 = normal scheduling.
  // `poll_period`: how often the publishing thread wakes to publish what came (a wake-up costs more than a
  // message: a recorder does not need them sooner); `capacity` must hold what comes in that time, with margin.
  void start(const ros::Publisher& pub, bool direct, std::size_t capacity = 1024, const Msg& prototype = Msg(),
             int priority = 0, double poll_period = 0.005) {
    stop();
    priority_ = priority;
    poll_ns_ = static_cast<long>(poll_period * 1e9);
    if (poll_ns_ < 100000 || poll_ns_ >= 1000000000L) poll_ns_ = 5000000;
    pub_ = pub;
    direct_ = direct;
    ring_.reset(capacity, prototype);
    if (direct_) return;
    pool_ = std::make_unique<MessagePool<Msg>>(256, prototype);
    running_.store(true);
    thread_ = std::thread([this] { run(); });
  }

  // The publishing thread's name (nameThisThread); before start().
  void setThreadName(const std::string& name) { name_ = name; }
  // The CPU the publishing thread is pinned to (pinThisThread; -1 = free, a refusal leaves it free); before start().
  void setCpu(int cpu) { cpu_ = cpu; }

  void stop() {
    running_.store(false);
    if (thread_.joinable()) thread_.join();
  }

  // Loop thread. False: the ring was full, `m` was dropped.
  bool publish(const Msg& m) {
    if (direct_) {
      pub_.publish(m);
      return true;
    }
    if (ring_.push(m)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t published() const { return published_.load(std::memory_order_relaxed); }

 private:
  void run() {
    if (!name_.empty()) nameThisThread(name_);
    pinThisThread(cpu_);
    sched_param sp{};
    sp.sched_priority = priority_;
    if (priority_ <= 0 || pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
      sp.sched_priority = 0;
      pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
    }
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (running_.load(std::memory_order_relaxed)) {
      drain();
      next.tv_nsec += poll_ns_;
      if (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) next = now;
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
    drain();
  }

  void drain() {
    // Published as a pooled message, not by reference: roscpp then hands it to a subscriber in the same process
    // (the in-process recorder) as it is, where a publish by reference would serialize it for that subscriber,
    // inside roscpp's process-wide publish lock that the 1 kHz threads take too.
    while (ring_.pop([this](const Msg& m) {
      const boost::shared_ptr<Msg> out = pool_->acquire();
      *out = m;
      pub_.publish(out);
    }))
      published_.fetch_add(1, std::memory_order_relaxed);
  }

  long poll_ns_ = 5000000;
  std::string name_;
  int cpu_ = -1;
  ros::Publisher pub_;
  bool direct_ = true;
  int priority_ = 0;
  SpscRing<Msg> ring_;
  std::unique_ptr<MessagePool<Msg>> pool_;  // the publishing thread's only
  std::atomic<std::uint64_t> dropped_{0}, published_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace active_yoke
