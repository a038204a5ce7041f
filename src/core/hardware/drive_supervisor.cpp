#include "active_yoke/core/hardware/drive_supervisor.h"

#include "active_yoke/core/safety/command_guard.h"

namespace active_yoke {

DriveDecision DriveSupervisor::update(const DriveCycleInput& in) {
  DriveDecision d;
  const DriveState before = state_;
  EnableRequest request = in.request;
  // The start-up enable is one request, taken at the first cycle that has a fresh verdict.
  if (auto_enable_pending_ && (in.verdict_fresh || had_fresh_verdict_)) {
    if (request == EnableRequest::kNone) request = EnableRequest::kEnable;
    auto_enable_pending_ = false;
  }
  had_fresh_verdict_ = had_fresh_verdict_ || in.verdict_fresh;

  if (in.drive_fault) {
    state_ = DriveState::kFault;
    d.fault_bits |= fault::kDrive;
  } else if (state_ == DriveState::kFault) {
    // The cause is gone: disabled (no torque until an enable), no longer "faulted". A latched DRIVE_FAULT after
    // its cause made the monitor's reset say "the drive still reports a fault" (issue 18 item 8): the recovery
    // is one sequence, safety/reset then hw/enable true.
    state_ = DriveState::kDisabled;
  }
  if (in.tripped) {
    if (state_ == DriveState::kEnabled) state_ = DriveState::kDisabled;
    d.fault_bits |= fault::kSafetyTrip;
  }
  if (!in.verdict_fresh) {
    if (state_ == DriveState::kEnabled) state_ = DriveState::kDisabled;
    d.fault_bits |= fault::kVerdictStale;
  }
  if (request == EnableRequest::kDisable) {
    if (state_ != DriveState::kFault || !in.drive_fault) state_ = DriveState::kDisabled;
  } else if (request == EnableRequest::kEnable && !in.tripped && !in.drive_fault && in.verdict_fresh) {
    if (state_ != DriveState::kEnabled && in.torque_held) d.enable_refused_held = true;  // no tare of a held yoke
    else state_ = DriveState::kEnabled;
  }
  d.state = state_;
  d.armed_now = state_ == DriveState::kEnabled && before != DriveState::kEnabled;
  return d;
}

const char* DriveSupervisor::enableRefusal(bool tripped, bool drive_fault, bool torque_held, bool verdict_fresh) const {
  if (!verdict_fresh) return "refused: no fresh verdict from the monitor (not running, not judging, or late)";
  if (tripped) return "refused: the monitor is tripped; call safety/reset first (once the cause is cleared)";
  if (drive_fault) return "refused: the drive reports a fault; clear its cause first";
  if (torque_held) return "refused: the yoke is held (|C_mes| above enable_torque_max); release it, then enable";
  return "";
}

}  // namespace active_yoke
