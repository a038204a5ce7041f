#include "active_yoke/core/hardware/command_authorization.h"

#include <utility>

namespace active_yoke {

CommandAuthorization::CommandAuthorization(std::string owner, std::string stand_in)
    : owner_(std::move(owner)), stand_in_(std::move(stand_in)) {}

std::optional<std::string> CommandAuthorization::driveRefusal(const DriveView& drive) const {
  if (drive.state == DriveState::kEnabled)
    return std::string("the drive is enabled: disable it first (torque never changes hands while it can flow)");
  if (drive.state == DriveState::kFault) return std::string("the drive is in a fault: clear it and leave it disabled");
  if (drive.enable_pending) return std::string("an enable request is pending: wait for the drive to decide it");
  return std::nullopt;
}

std::optional<std::string> CommandAuthorization::handOver(const std::string& requester, const DriveView& drive) {
  if (stand_in_.empty())
    return "hand-over to '" + requester + "' refused: no stand-in is configured (~handover_publisher)";
  if (requester != stand_in_)
    return "hand-over to '" + requester + "' refused: only '" + stand_in_ + "' may take the drive's commands";
  if (stand_in_holds_) return std::nullopt;
  if (auto why = driveRefusal(drive)) return "hand-over to '" + requester + "' refused: " + *why;
  stand_in_holds_ = true;
  return std::nullopt;
}

std::optional<std::string> CommandAuthorization::handBack(const std::string& requester, const DriveView& drive) {
  if (requester != owner_ && (stand_in_.empty() || requester != stand_in_))
    return "hand-back asked by '" + requester + "' refused: only '" + owner_ + "' or '" + stand_in_ + "' may ask";
  if (!stand_in_holds_) return std::nullopt;
  if (auto why = driveRefusal(drive)) return "hand-back to '" + owner_ + "' refused: " + *why;
  stand_in_holds_ = false;
  return std::nullopt;
}

}  // namespace active_yoke
