// A test-only fault injection of the hardware node (issue 18 item 1): the loop thread stops inside its cycle for a
// given time while the process and its other threads (the CAN master's heartbeat thread, roscpp) live on, as a
// loop held on a lock or preempted would. The fault campaign uses it to show what takes the torque off then
// (docs/safety.md section 4, rows `loop_stall*`).
//
// A bench user must not trip it by accident: it exists only when the node's `~fault_injection` is true, and
// faultInjectionRefusal() refuses that on a real CAN interface (anything but the virtual bench's unix:<path> hub).
// One stall per request: request() from any thread (the node's service) arms it, the loop's
// stallIfRequested() takes it once and sleeps on CLOCK_MONOTONIC (no allocation, no lock; a relaxed atomic
// exchange per cycle when nothing is armed).
#pragma once

#include <time.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "active_yoke/core/util/monotonic_time.h"

namespace active_yoke {

// "" when fault injection may be switched on for this backend and interface, else why not (for the error).
// backend: "sim" or "can"; can_interface: the CAN backend's interface (bench.yaml or ~can_interface).
inline std::string faultInjectionRefusal(const std::string& backend, const std::string& can_interface) {
  if (backend != "can") return "";
  if (can_interface.compare(0, 5, "unix:") == 0) return "";
  return "refused on the real CAN interface '" + can_interface +
         "': fault injection stalls the loop that commands a drive (allowed on the sim backend and on the virtual "
         "CAN bench, a unix:<path> hub)";
}

class LoopStallInjector {
 public:
  static constexpr double kMaxDurationS = 10.0;

  // [s] the length of each stall, in (0, kMaxDurationS]; throws std::invalid_argument naming it otherwise.
  explicit LoopStallInjector(double duration_s) : duration_ns_(checkedNs(duration_s)) {}

  double durationS() const { return static_cast<double>(duration_ns_) * 1e-9; }

  // Any thread: one stall from the loop's next cycle. "" when armed; the reason when refused (one is already
  // armed or running: the old request stays as it was).
  std::string request() {
    int idle = kIdle;
    if (state_.compare_exchange_strong(idle, kArmed, std::memory_order_acq_rel)) return "";
    return idle == kArmed ? "refused: a loop stall is already requested (it starts at the loop's next cycle)"
                          : "refused: the loop is stalled now (a stall of " + std::to_string(durationS()) +
                                " s is running)";
  }

  // The loop thread, once per cycle: if a stall is armed, sleeps its duration (CLOCK_MONOTONIC, absolute, so a
  // signal does not shorten it) and returns the time slept [s]; else returns 0 at once.
  double stallIfRequested() {
    if (state_.load(std::memory_order_relaxed) != kArmed) return 0.0;
    int armed = kArmed;
    if (!state_.compare_exchange_strong(armed, kStalling, std::memory_order_acq_rel)) return 0.0;
    timespec start{}, until{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    until = start;
    addNanoseconds(until, duration_ns_);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
    }
    timespec end{};
    clock_gettime(CLOCK_MONOTONIC, &end);
    stalls_.fetch_add(1, std::memory_order_relaxed);
    state_.store(kIdle, std::memory_order_release);
    return static_cast<double>(nanosecondsBetween(start, end)) * 1e-9;
  }

  bool stalling() const { return state_.load(std::memory_order_acquire) == kStalling; }
  std::uint64_t stalls() const { return stalls_.load(std::memory_order_relaxed); }  // done

 private:
  static constexpr int kIdle = 0, kArmed = 1, kStalling = 2;

  static std::int64_t checkedNs(double s) {
    if (!std::isfinite(s) || s <= 0.0 || s > kMaxDurationS)
      throw std::invalid_argument("loop stall duration = " + std::to_string(s) + " s: allowed (0, " +
                                  std::to_string(kMaxDurationS) + "] s");
    return static_cast<std::int64_t>(std::llround(s * 1e9));
  }

  const std::int64_t duration_ns_;
  std::atomic<int> state_{kIdle};
  std::atomic<std::uint64_t> stalls_{0};
};

}  // namespace active_yoke
