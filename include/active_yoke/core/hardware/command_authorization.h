// Who may command the drive, and the one rule by which that changes hands (issue 19: identification on a running
// suite). The owner is the suite's controller (~authorized_publisher); a stand-in (~handover_publisher, e.g. the
// identify node) may take the drive's commands from it and must give them back. The rule: the drive's commands
// change hands only while no torque can flow and none is about to: the drive disabled (not enabled, not in a
// fault) and no enable request pending. So a hand-over never bypasses the usual enable path: the new holder enables
// through hw/enable (refused while the yoke is held or the monitor tripped) and the fade-in, and a stop, a trip or
// a fault ends with the drive disabled, after which the owner (or the stand-in) hands the commands back.
// Not thread-safe: the caller serializes the requests (the hardware's service callbacks) and publishes holder()
// to its command filter (an atomic in the node).
#pragma once

#include <optional>
#include <string>

#include "active_yoke/core/hardware/drive_supervisor.h"

namespace active_yoke {

struct DriveView {
  DriveState state = DriveState::kDisabled;
  bool enable_pending = false;  // an enable request not yet decided by the drive's cycle
};

class CommandAuthorization {
 public:
  // `owner`: the resolved name of the controller; `stand_in`: of the one node that may take over ("" = none may).
  CommandAuthorization(std::string owner, std::string stand_in);

  // `requester` asks for the drive's commands. std::nullopt when it holds them afterwards (also when it already
  // did), else the refusal: not the configured stand-in, no stand-in configured, the drive enabled or in a fault,
  // an enable pending.
  std::optional<std::string> handOver(const std::string& requester, const DriveView& drive);
  // Back to the owner, asked by the stand-in or the owner (who reclaims them after a stand-in that died); the same
  // condition on the drive. std::nullopt when the owner holds them afterwards.
  std::optional<std::string> handBack(const std::string& requester, const DriveView& drive);

  bool standInHolds() const { return stand_in_holds_; }
  const std::string& holder() const { return stand_in_holds_ ? stand_in_ : owner_; }
  const std::string& owner() const { return owner_; }
  const std::string& standIn() const { return stand_in_; }

 private:
  std::optional<std::string> driveRefusal(const DriveView& drive) const;
  std::string owner_, stand_in_;
  bool stand_in_holds_ = false;
};

}  // namespace active_yoke
