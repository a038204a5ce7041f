// ROS side of the hardware defence in depth, shared by the mock hardware and (later) the real CAN node:
// the authorized-publisher check and the thread hand-off around the ROS-free core CommandGuard
// (clamp, NaN/Inf rejection, watchdog: include/active_yoke/core/safety/command_guard.h).
//
// Threads: onCommand() runs in a subscriber callback (any thread); step()/arm() in the ONE thread that
// owns the drive cycle (realtime loop thread, or the lockstep callback thread). The hand-off is a
// wait-free TripleBuffer plus atomics, so step() never blocks.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include <ros/message_event.h>

#include "active_yoke/MotorCommand.h"
#include "active_yoke/core/safety/command_guard.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/core/util/triple_buffer.h"

namespace active_yoke {

class HardwareGuard {
 public:
  // `authorized`: the controller's resolved nodelet/node name (e.g. "/pilot/controller") with the rule of
  // core/safety/sender_identity.h; an open identity accepts every publisher (the caller warns).
  // Throws std::invalid_argument on a bad CommandGuardConfig.
  HardwareGuard(const CommandGuardConfig& config, SenderIdentity authorized);
  // Issue 19: with a stand-in (~handover_publisher, e.g. the identify node; "" = none), the command answering
  // state k is taken only from the holder that state k named (YokeState.command_holder, setProduced). A command
  // of the other party is refused and counted (notHolderCount), not flagged as an intruder's.
  HardwareGuard(const CommandGuardConfig& config, SenderIdentity authorized, SenderIdentity stand_in);

  // Subscriber callback side. Returns false if the command was ignored (unauthorized publisher): it is
  // counted and flagged FAULT_UNAUTHORIZED_COMMAND on the next step(); the caller warns (throttled).
  // A non-finite torque is accepted as a zero-torque command and flagged FAULT_NONFINITE_COMMAND.
  bool onCommand(const ros::MessageEvent<const MotorCommand>& event);

  // Cycle-owner side, once per drive cycle (wait-free, no allocation): the torque to apply when advancing
  // from sample `cycle`, and the fault bits of this cycle.
  GuardOutput step(std::uint64_t cycle, bool drive_enabled);
  void arm(std::uint64_t cycle) { guard_.arm(cycle); }
  // The newest cycle the hardware has published (any thread): commands for later cycles are refused.
  // `holder`: YokeState.command_holder of that state (COMMANDS_OWNER 0, COMMANDS_STAND_IN 1).
  void setProduced(std::uint64_t cycle, std::uint8_t holder = 0) {
    holders_[cycle % kHolderRing].store(holder, std::memory_order_relaxed);
    produced_.store(cycle, std::memory_order_release);
  }
  std::uint64_t futureCount() const { return future_.load(std::memory_order_relaxed); }

  // Any thread.
  std::int64_t latestCommandCycle() const { return latest_cycle_.load(std::memory_order_acquire); }
  std::uint64_t olderCount() const { return older_.load(std::memory_order_relaxed); }
  std::uint64_t unauthorizedCount() const { return unauthorized_.load(std::memory_order_relaxed); }
  std::uint64_t notHolderCount() const { return not_holder_.load(std::memory_order_relaxed); }
  // Steady-clock time [ns] of the newest command taken from the stand-in (0: none yet).
  std::int64_t lastStandInCommandNs() const { return stand_in_last_ns_.load(std::memory_order_relaxed); }
  const std::string& standInPublisher() const { return stand_in_.allowed(); }
  std::uint64_t nonfiniteCount() const { return nonfinite_.load(std::memory_order_relaxed); }
  std::uint64_t timeoutCycles() const { return timeout_cycles_.load(std::memory_order_relaxed); }
  std::uint64_t clampedCycles() const { return clamped_cycles_.load(std::memory_order_relaxed); }
  const std::string& authorizedPublisher() const { return authorized_.allowed(); }
  bool open() const { return authorized_.open(); }
  const CommandGuardConfig& config() const { return guard_.config(); }

 private:
  CommandGuard guard_;
  const SenderIdentity authorized_;
  const SenderIdentity stand_in_;  // allowed() empty: no stand-in (never open here)
  static constexpr std::size_t kHolderRing = 1024;
  std::array<std::atomic<std::uint8_t>, kHolderRing> holders_{};  // command_holder of each produced state
  std::atomic<std::uint64_t> not_holder_{0};
  std::atomic<std::int64_t> stand_in_last_ns_{0};
  TripleBuffer<CommandSample> latest_;
  std::atomic<std::uint32_t> pending_faults_{0};
  std::atomic<std::int64_t> latest_cycle_{-1};
  std::atomic<std::uint64_t> older_{0};  // commands dropped for answering an older cycle than one taken
  std::atomic<std::uint64_t> produced_{0};
  std::atomic<std::uint64_t> future_{0};  // commands refused for a cycle not yet produced
  std::atomic<std::uint64_t> unauthorized_{0};
  std::atomic<std::uint64_t> nonfinite_{0};
  std::atomic<std::uint64_t> timeout_cycles_{0};  // mirrors of the core counters, readable from any thread
  std::atomic<std::uint64_t> clamped_cycles_{0};
};

}  // namespace active_yoke
