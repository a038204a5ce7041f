// Hardware-side defence in depth for the motor torque command, independent of the controller and monitor:
// NaN/Inf rejection, a hard torque clamp and a command watchdog. Pure logic, ROS-free, so the mock hardware
// and the real CAN hardware node share it (the ROS layer adds the authorized-publisher check and the
// thread hand-off: include/active_yoke/ros/hardware_guard.h).
//
// Timing convention: a command answers the hardware sample (cycle) it was computed from. At hardware cycle
// k (just before the plant/drive advances from sample k to k + 1) the ideal command is the one for cycle k;
// its age is k - command.cycle. The last accepted command is held while its age < watchdog_cycles; from
// age watchdog_cycles on (or if no command came since the guard was armed) the torque is zero and
// kFaultCommandTimeout is raised.
#pragma once

#include <cstdint>

namespace active_yoke {

// Same values as active_yoke/YokeState FAULT_* (checked by a static_assert in the ROS layer).
namespace fault {
constexpr std::uint32_t kCommandTimeout = 1;
constexpr std::uint32_t kNonfiniteCommand = 2;
constexpr std::uint32_t kUnauthorizedCommand = 4;
constexpr std::uint32_t kTorqueClamped = 8;
constexpr std::uint32_t kSafetyTrip = 16;
constexpr std::uint32_t kSensor = 32;
constexpr std::uint32_t kDrive = 64;
constexpr std::uint32_t kVerdictStale = 128;
}  // namespace fault

struct CommandGuardConfig {
  double hard_torque_clamp = 25.0;  // |torque| limit on any command [N.m], finite > 0
  int watchdog_cycles = 5;          // command age at which the torque is forced to zero [cycles], >= 1
};

// One received command after screening, as stored for the control cycle.
struct CommandSample {
  double torque = 0.0;      // [N.m], always finite
  std::uint64_t cycle = 0;  // the hardware cycle it answers
  bool valid = false;       // false: nothing received yet
};

struct GuardOutput {
  double torque = 0.0;          // torque to apply this cycle [N.m]
  std::uint32_t fault_bits = 0;  // fault:: bits raised this cycle
};

class CommandGuard {
 public:
  // Throws std::invalid_argument naming the field, value and allowed range.
  explicit CommandGuard(const CommandGuardConfig& config);

  // At reception (any thread: no state touched). A non-finite torque becomes a zero-torque command for
  // that cycle (it is not merely dropped: the controller asked for something unusable, so the safe answer
  // is no torque rather than the previous command) and returns kNonfiniteCommand; otherwise 0.
  static std::uint32_t screen(double torque, std::uint64_t cycle, CommandSample& out);

  // The newest cycle wins: a command for a cycle older than one already taken (a late duplicate, a delivery out
  // of order) is dropped, so the guard never goes back to an older answer. `newest_taken` < 0: none taken yet.
  // A command for a cycle the hardware has not produced yet (`produced`: its newest published cycle) is refused
  // too: taken, it would become the newest and silence every later, real one (issue 18, minor).
  static bool supersedes(std::uint64_t cycle, std::int64_t newest_taken, std::uint64_t produced) {
    if (cycle > produced) return false;
    return newest_taken < 0 || cycle >= static_cast<std::uint64_t>(newest_taken);
  }

  // Once per hardware cycle (real-time: no allocation). `latest` is the newest screened command,
  // `reception_faults` the bits screen()/the ROS layer raised since the previous call. With the drive
  // disabled the torque is zero and the watchdog is not evaluated.
  GuardOutput apply(std::uint64_t cycle, const CommandSample& latest, bool drive_enabled,
                    std::uint32_t reception_faults);

  // Restarts the watchdog's grace period at `cycle` (drive (re)enabled): commands older than it are stale.
  void arm(std::uint64_t cycle);

  const CommandGuardConfig& config() const { return config_; }
  std::uint64_t timeoutCycles() const { return timeout_cycles_; }  // cycles spent in watchdog timeout
  std::uint64_t clampedCycles() const { return clamped_cycles_; }

 private:
  CommandGuardConfig config_;
  std::uint64_t armed_cycle_ = 0;
  std::uint64_t timeout_cycles_ = 0;
  std::uint64_t clamped_cycles_ = 0;
};

}  // namespace active_yoke
