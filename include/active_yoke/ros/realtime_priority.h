// SCHED_FIFO for the calling thread: the 1 kHz threads (mock hardware loop, controller) use it so that the rest
// of a busy machine (recorder, coupling node, robot_state_publisher) cannot delay them by tens of milliseconds,
// which the monitor rightly counts as deadline misses or a stale hardware.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <string>

namespace active_yoke {

// priority 0 = leave the thread as it is. Returns "" on success, else why it was refused (no CAP_SYS_NICE or
// rtprio limit): the caller warns and runs at normal priority.
inline std::string setRealtimePriority(int priority) {
  if (priority <= 0) return "";
  sched_param sp{};
  sp.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  return err ? std::string(std::strerror(err)) : std::string();
}

}  // namespace active_yoke
