// CLOCK_MONOTONIC in integer nanoseconds and absolute-deadline arithmetic on timespec, for the real-time loops
// (the hardware loop, the loop benchmark's baseline): clock_nanosleep(TIMER_ABSTIME) takes a timespec.
#pragma once

#include <time.h>

#include <cstdint>

namespace active_yoke {

inline std::int64_t monotonicNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

inline void addNanoseconds(timespec& t, std::int64_t ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

inline std::int64_t nanosecondsBetween(const timespec& from, const timespec& to) {
  return (static_cast<std::int64_t>(to.tv_sec) - from.tv_sec) * 1000000000LL + (to.tv_nsec - from.tv_nsec);
}

}  // namespace active_yoke
