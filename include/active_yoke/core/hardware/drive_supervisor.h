// The drive's state as every hardware backend must handle it: when torque may flow, what a trip, a drive fault
// or an enable request does, and which fault bits a cycle carries. One decision per cycle, taken by the thread
// that owns the cycle, before the command is applied.
#pragma once

#include <cstdint>

namespace active_yoke {

// Same values as msg/YokeState.msg DRIVE_*.
enum class DriveState : std::uint8_t { kDisabled = 0, kEnabled = 1, kFault = 2 };

enum class EnableRequest : std::int8_t { kNone = -1, kDisable = 0, kEnable = 1 };

struct DriveCycleInput {
  bool tripped = false;      // the monitor's verdict in force, or a trip seen since the last cycle
  EnableRequest request = EnableRequest::kNone;
  bool drive_fault = false;  // the backend reports a fault this cycle (FAULT_DRIVE)
  bool verdict_fresh = true;  // the monitor's newest verdict judged a real sample and is recent enough
  // |C_mes| above enable_torque_max (or not finite) this cycle: someone holds the yoke. Only an enable is refused
  // (the controller would tare the push); a running drive is not disturbed by it.
  bool torque_held = false;
};

struct DriveDecision {
  DriveState state = DriveState::kDisabled;
  bool enabled() const { return state == DriveState::kEnabled; }
  bool armed_now = false;        // the drive was enabled this cycle: the command watchdog starts afresh
  bool enable_refused_held = false;  // an enable (the start-up one included) was refused: the yoke is held
  std::uint32_t fault_bits = 0;  // fault::kSafetyTrip, fault::kDrive, fault::kVerdictStale
};

// Rules: a trip disables the drive in the cycle it is seen, and so does a drive fault (state kFault while the
// backend reports it, then kDisabled: torque needs an explicit enable after the fault is gone) and a missing or stale monitor verdict (no torque without a live
// monitor). Torque never comes back by itself: only an enable request, refused while tripped, faulted or without
// a fresh verdict or while the yoke is held. The start-up auto-enable waits for the first fresh verdict; if the
// yoke is held then, it is refused and dropped (an explicit enable is needed). A disable request always wins.
class DriveSupervisor {
 public:
  explicit DriveSupervisor(bool auto_enable = false) : auto_enable_pending_(auto_enable) {}

  DriveDecision update(const DriveCycleInput& in);

  DriveState state() const { return state_; }
  // The start-up enable not taken yet (a pending enable for the hand-over rule, command_authorization.h).
  bool autoEnablePending() const { return auto_enable_pending_; }
  // Why an enable request would be refused now ("" = it would be taken). `torque_held`: |C_mes| is above
  // enable_torque_max, someone holds the yoke (the controller would tare that torque and the yoke would run away
  // toward -tare on release).
  const char* enableRefusal(bool tripped, bool drive_fault, bool torque_held = false, bool verdict_fresh = true) const;

 private:
  DriveState state_ = DriveState::kDisabled;
  bool auto_enable_pending_;
  bool had_fresh_verdict_ = false;
};

}  // namespace active_yoke
