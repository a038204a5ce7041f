#include "active_yoke/core/can/cia402.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace can {

DriveState driveStateFromStatusword(std::uint16_t sw) {
  // CiA 402 table 30: bits 0, 1, 2, 3, 5, 6 (bit 5, quick stop, only where it tells states apart).
  switch (sw & 0x4F) {
    case 0x00: return DriveState::kNotReadyToSwitchOn;
    case 0x40: return DriveState::kSwitchOnDisabled;
    case 0x0F: return DriveState::kFaultReactionActive;
    case 0x08: return DriveState::kFault;
    default: break;
  }
  switch (sw & 0x6F) {
    case 0x21: return DriveState::kReadyToSwitchOn;
    case 0x23: return DriveState::kSwitchedOn;
    case 0x27: return DriveState::kOperationEnabled;
    case 0x07: return DriveState::kQuickStopActive;
    default: break;
  }
  return DriveState::kUnknown;
}

const char* driveStateName(DriveState state) {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn: return "not ready to switch on";
    case DriveState::kSwitchOnDisabled: return "switch on disabled";
    case DriveState::kReadyToSwitchOn: return "ready to switch on";
    case DriveState::kSwitchedOn: return "switched on";
    case DriveState::kOperationEnabled: return "operation enabled";
    case DriveState::kQuickStopActive: return "quick stop active";
    case DriveState::kFaultReactionActive: return "fault reaction active";
    case DriveState::kFault: return "fault";
    case DriveState::kUnknown: break;
  }
  return "unknown";
}

Cia402Supervisor::Cia402Supervisor(std::int8_t target_mode) : target_mode_(target_mode) {}

void Cia402Supervisor::requestEnable() {
  want_enabled_ = true;
  want_quick_stop_ = false;
  exit_state_ = DriveState::kUnknown;
}

const char* Cia402Supervisor::unexpectedExitReason() const {
  switch (exit_state_) {
    case DriveState::kSwitchOnDisabled:
      return "the drive left operation enabled by itself to switch on disabled (STO, a power stage cut, "
             "under-voltage or another master's controlword)";
    case DriveState::kReadyToSwitchOn:
    case DriveState::kSwitchedOn:
      return "the drive left operation enabled by itself to ready to switch on / switched on (another master's "
             "controlword?)";
    case DriveState::kQuickStopActive:
      return "the drive started a quick stop by itself (its quick stop input or 0x6007)";
    case DriveState::kNotReadyToSwitchOn:
      return "the drive left operation enabled by itself to not ready to switch on (power loss or a reset)";
    case DriveState::kFault:
    case DriveState::kFaultReactionActive:
      return "the drive left operation enabled into fault";
    case DriveState::kUnknown:
    case DriveState::kOperationEnabled:
      break;
  }
  return "";
}

void Cia402Supervisor::requestDisable() {
  want_enabled_ = false;
  want_quick_stop_ = false;
}

void Cia402Supervisor::requestQuickStop() {
  want_enabled_ = false;
  want_quick_stop_ = true;
}

void Cia402Supervisor::requestFaultReset() { reset_phase_ = ResetPhase::kArmed; }

std::uint16_t Cia402Supervisor::update(std::uint16_t statusword, std::int8_t mode_display) {
  using namespace controlword;
  const DriveState previous = state_;
  state_ = driveStateFromStatusword(statusword);
  const bool mode_ok = mode_display == target_mode_;
  if (mode_confirmed_ && !mode_ok && want_enabled_ && previous == DriveState::kOperationEnabled) {
    ++mode_losses_;
    want_enabled_ = false;
  }
  mode_confirmed_ = mode_ok;

  const bool faulted = state_ == DriveState::kFault || state_ == DriveState::kFaultReactionActive;
  if (faulted && !in_fault_) {
    ++faults_;
    want_enabled_ = false;  // a fault drops the request: never re-enabled by itself
    want_quick_stop_ = false;
  }
  in_fault_ = faulted;
  // An exit from operation enabled the master did not ask for (it still wanted the drive enabled, and no quick
  // stop of its own): the request is dropped and the reason kept until a new requestEnable().
  // The statusword answers the controlword of the previous cycle (one more under a late TPDO): only an exit after
  // two cycles of "enable operation" sent is the drive's own, not the answer to a disable the master just sent.
  if (previous == DriveState::kOperationEnabled && state_ != DriveState::kOperationEnabled && want_enabled_ &&
      !want_quick_stop_ && state_ != DriveState::kUnknown && enable_run_ >= 2) {
    want_enabled_ = false;
    exit_state_ = state_;
    ++unexpected_exits_;
  }
  if (state_ == DriveState::kQuickStopActive && previous != DriveState::kQuickStopActive) want_enabled_ = false;

  // Fault reset: one rising edge of bit 7. Every command below clears bit 7, so the previous controlword
  // has it clear unless it carried the edge itself.
  bool edge_now = false;
  if (reset_phase_ == ResetPhase::kEdgeSent) {
    reset_phase_ = ResetPhase::kNone;  // bit 7 falls in this cycle; no second edge without a new request
  } else if (reset_phase_ == ResetPhase::kArmed) {
    if (state_ == DriveState::kFault && (controlword_ & kFaultResetBit) == 0) {
      edge_now = true;
      reset_phase_ = ResetPhase::kEdgeSent;
    } else if (state_ != DriveState::kFault && state_ != DriveState::kFaultReactionActive) {
      reset_phase_ = ResetPhase::kNone;  // nothing to reset
    }
  }

  std::uint16_t cw = controlword_;
  switch (state_) {
    case DriveState::kSwitchOnDisabled:
      cw = (want_enabled_ ? kShutdown : kDisableVoltage).apply(cw);
      break;
    case DriveState::kReadyToSwitchOn:
      cw = (want_enabled_ ? kSwitchOn : kDisableVoltage).apply(cw);
      break;
    case DriveState::kSwitchedOn:
      cw = (!want_enabled_ ? kDisableVoltage : mode_ok ? kEnableOperation : kSwitchOn).apply(cw);
      break;
    case DriveState::kOperationEnabled:
      if (want_quick_stop_) {
        cw = kQuickStop.apply(cw);
      } else {
        cw = (want_enabled_ && mode_ok ? kEnableOperation : kDisableVoltage).apply(cw);
      }
      break;
    case DriveState::kQuickStopActive:
      // Hold quick stop until the drive ends it by itself (its 0x605A option), then disable voltage.
      cw = kQuickStop.apply(cw);
      break;
    default:  // not ready, fault reaction, fault, unknown: power stage off
      cw = kDisableVoltage.apply(cw);
      break;
  }
  if (state_ != DriveState::kOperationEnabled && state_ != DriveState::kQuickStopActive) want_quick_stop_ = false;
  if (edge_now) cw = kFaultReset.apply(cw);
  enable_run_ = (cw & 0x008F) == 0x000F ? enable_run_ + 1 : 0;
  controlword_ = cw;
  return cw;
}

namespace {

void positive(double v, const char* name, const char* unit) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("drive ") + name + " = " + std::to_string(v) + " " + unit +
                                ": must be finite and > 0");
  }
}

}  // namespace

DriveUnits::DriveUnits(const DriveScaling& s) : s_(s) {
  positive(s.rated_torque, "rated_torque", "N.m");
  positive(s.rated_current, "rated_current", "A");
  positive(s.counts_per_rev, "counts_per_rev", "counts");
  positive(s.gear_ratio, "gear_ratio", "");
  if (!std::isfinite(s.velocity_per_count) || s.velocity_per_count < 0.0) {
    throw std::invalid_argument("drive velocity_per_count = " + std::to_string(s.velocity_per_count) +
                                " counts/s: must be finite and >= 0 (0: the 0x606C unit is counts/s)");
  }
  if (s_.velocity_per_count == 0.0) s_.velocity_per_count = 1.0;
  rad_per_count_ = 2.0 * M_PI / (s.counts_per_rev * s.gear_ratio);
}

std::int16_t DriveUnits::targetTorque(double yoke_torque, bool* saturated) const {
  if (saturated != nullptr) *saturated = false;
  if (!std::isfinite(yoke_torque)) {
    if (saturated != nullptr) *saturated = true;
    return 0;
  }
  const double per_mille = std::nearbyint(1000.0 * yoke_torque / (s_.gear_ratio * s_.rated_torque));
  if (per_mille > 32767.0 || per_mille < -32768.0) {
    if (saturated != nullptr) *saturated = true;
    return per_mille > 0 ? 32767 : -32768;
  }
  return static_cast<std::int16_t>(per_mille);
}

double DriveUnits::torqueFromDrive(std::int16_t per_mille) const {
  return per_mille * 1e-3 * s_.rated_torque * s_.gear_ratio;
}

double DriveUnits::currentFromDrive(std::int16_t per_mille) const { return per_mille * 1e-3 * s_.rated_current; }

double DriveUnits::positionFromDrive(std::int32_t counts) const { return counts * rad_per_count_; }

double DriveUnits::velocityFromDrive(std::int32_t value) const {
  return value * s_.velocity_per_count * rad_per_count_;
}

std::uint16_t DriveUnits::maxTorque(double yoke_torque_limit) const {
  positive(yoke_torque_limit, "torque limit", "N.m");
  // Rounded down: the drive never allows more than the configured limit.
  const double pm = std::floor(1000.0 * yoke_torque_limit / (s_.gear_ratio * s_.rated_torque) + 1e-9);
  if (pm > 65535.0) {
    throw std::invalid_argument("drive torque limit = " + std::to_string(yoke_torque_limit) +
                                " N.m: beyond 65535 per mille of the rated torque (0x6072 is UNSIGNED16)");
  }
  if (pm < 1.0) {  // 0x6072 = 0 would be no torque at all on some drives and no limit on others
    throw std::invalid_argument("drive torque limit = " + std::to_string(yoke_torque_limit) +
                                " N.m: rounds down to 0 per mille of the rated torque (0x6072); the smallest is " +
                                std::to_string(s_.gear_ratio * s_.rated_torque / 1000.0) + " N.m");
  }
  return static_cast<std::uint16_t>(pm);
}

std::uint16_t DriveUnits::maxCurrent(double current_limit) const {
  positive(current_limit, "current limit", "A");
  const double pm = std::floor(1000.0 * current_limit / s_.rated_current + 1e-9);
  if (pm > 65535.0) {
    throw std::invalid_argument("drive current limit = " + std::to_string(current_limit) +
                                " A: beyond 65535 per mille of the rated current (0x6073 is UNSIGNED16)");
  }
  if (pm < 1.0) {
    throw std::invalid_argument("drive current limit = " + std::to_string(current_limit) +
                                " A: rounds down to 0 per mille of the rated current (0x6073); the smallest is " +
                                std::to_string(s_.rated_current / 1000.0) + " A");
  }
  return static_cast<std::uint16_t>(pm);
}

}  // namespace can
}  // namespace active_yoke
