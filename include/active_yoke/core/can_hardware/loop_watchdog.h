// The master's heartbeat, tied to the progress of the control loop (issue 18 item 1).
//
// A heartbeat produced by a thread of its own proves that the process lives, not that the 1 kHz loop runs: a
// stalled loop thread would leave the drive at its last target torque for as long as the process lives. Here
// the loop counts its cycles (beat(), one relaxed atomic add: lock-free, allocation-free) and the heartbeat
// thread polls the watchdog every few milliseconds:
//  * while the loop advanced within `stall_timeout_s`, the master's heartbeat is produced as usual;
//  * once the loop has not advanced for longer than that, the heartbeat is suppressed (so the drive's own
//    consumer 0x1016 fires, with its 0x6007 reaction), and the watchdog itself takes the drive down by SDO:
//    an expedited download of 0x6040:00 = 0x0000 (disable voltage, CiA 402 transitions 7/9/10/12), repeated
//    every heartbeat period while the stall lasts (an SDO may be lost; disable voltage is idempotent). SDO
//    works in pre-operational and operational, where PDOs of a stalled master no longer come.
//  * when the loop advances again, the heartbeat resumes; the loop sees trips() grow and raises FAULT_DRIVE,
//    so the drive comes back only through a new enable.
// Before arm() (start-up, when the loop does not run yet) and with stall_timeout_s = 0 (lockstep: the loop
// legitimately waits for /clock for as long as the clock source likes) the heartbeat is not tied to the loop.
#pragma once

#include <atomic>
#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/heartbeat.h"

namespace active_yoke {

struct LoopWatchdogConfig {
  std::uint8_t master_node_id = 0x7F;
  double heartbeat_period_s = 0.05;  // [s] the master's 0x1017
  std::uint8_t drive_node_id = 1;
  double stall_timeout_s = 0.0;      // [s] the loop missing this long takes the drive down; 0 = not tied (lockstep)
};

class LoopWatchdog {
 public:
  // Throws std::invalid_argument naming the field (node IDs 1..127, period finite > 0, timeout finite >= 0).
  explicit LoopWatchdog(const LoopWatchdogConfig& config);

  // The loop thread, once per cycle.
  void beat() { progress_.fetch_add(1, std::memory_order_relaxed); }
  // The loop thread, once start-up is over: from now on the heartbeat needs loop progress.
  void arm() { armed_.store(true, std::memory_order_release); }
  // The heartbeat thread, every few milliseconds: sends the master's heartbeat or, in a stall, the SDO.
  void poll(double now_s, can::FrameSink& sink);

  // Any thread.
  std::uint64_t trips() const { return trips_.load(std::memory_order_acquire); }  // stalls that took the drive down
  bool stalled() const { return stalled_.load(std::memory_order_acquire); }
  double lastStallS() const { return last_stall_s_.load(std::memory_order_acquire); }  // [s] the last stall's length so far
  const LoopWatchdogConfig& config() const { return c_; }

  // The frame the watchdog sends: SDO expedited download 0x6040:00 = 0x0000 to `drive_node_id`.
  static can::CanFrame disableVoltageSdo(std::uint8_t drive_node_id);

 private:
  LoopWatchdogConfig c_;
  can::HeartbeatProducer producer_;
  std::atomic<std::uint64_t> progress_{0};
  std::atomic<bool> armed_{false};
  std::atomic<std::uint64_t> trips_{0};
  std::atomic<bool> stalled_{false};
  std::atomic<double> last_stall_s_{0.0};
  // Heartbeat thread only.
  bool armed_seen_ = false;
  std::uint64_t seen_ = 0;
  double last_progress_s_ = 0.0;
  double next_sdo_s_ = 0.0;
};

}  // namespace active_yoke
