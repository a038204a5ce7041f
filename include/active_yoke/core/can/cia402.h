// CiA 402 drive profile, master side: the drive's state from the statusword masks, controlword commands as
// set/clear masks (so bits the profile does not own, such as halt and the mode bits, survive), and the
// per-cycle supervisor that walks the drive to "operation enabled" only on an explicit request and only in
// the confirmed mode of operation (0x6061 = 0x6060 target, 10 = cyclic synchronous torque).
#pragma once

#include <cstdint>

namespace active_yoke {
namespace can {

enum class DriveState {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  // a statusword no mask matches
};

DriveState driveStateFromStatusword(std::uint16_t statusword);
const char* driveStateName(DriveState state);

namespace statusword {
constexpr std::uint16_t kFault = 0x0008;
constexpr std::uint16_t kVoltageEnabled = 0x0010;
constexpr std::uint16_t kQuickStop = 0x0020;  // active-low: 0 = quick stop active
constexpr std::uint16_t kWarning = 0x0080;
constexpr std::uint16_t kRemote = 0x0200;
constexpr std::uint16_t kInternalLimit = 0x0800;
}  // namespace statusword

// A controlword command: new = (old & ~clear) | set.
struct ControlwordOp {
  std::uint16_t set;
  std::uint16_t clear;
  std::uint16_t apply(std::uint16_t controlword) const {
    return static_cast<std::uint16_t>((controlword & ~clear) | set);
  }
};

namespace controlword {
constexpr std::uint16_t kSwitchOnBit = 0x0001;
constexpr std::uint16_t kEnableVoltageBit = 0x0002;
constexpr std::uint16_t kQuickStopBit = 0x0004;  // active-low
constexpr std::uint16_t kEnableOperationBit = 0x0008;
constexpr std::uint16_t kFaultResetBit = 0x0080;
constexpr std::uint16_t kHaltBit = 0x0100;
// CiA 402 table of device control commands (transition numbers of the state diagram).
// Where the standard leaves a bit free ("x"), shutdown and disable voltage clear it anyway, so the
// controlword of a disabled drive never carries a stale enable-operation bit.
constexpr ControlwordOp kShutdown{0x0006, 0x0089};          // 2, 6, 8      -> ready to switch on
constexpr ControlwordOp kSwitchOn{0x0007, 0x0088};          // 3            -> switched on
constexpr ControlwordOp kDisableOperation{0x0007, 0x0088};  // 5            -> switched on
constexpr ControlwordOp kEnableOperation{0x000F, 0x0080};   // 4, 16        -> operation enabled
constexpr ControlwordOp kDisableVoltage{0x0000, 0x008F};    // 7, 9, 10, 12 -> switch on disabled
constexpr ControlwordOp kQuickStop{0x0002, 0x0084};         // 7, 10, 11    -> quick stop active
constexpr ControlwordOp kFaultReset{0x0080, 0x0000};        // 15 on the rising edge of bit 7
}  // namespace controlword

// Modes of operation (0x6060 / 0x6061).
constexpr std::int8_t kModeCyclicSynchronousTorque = 10;

// Per-cycle supervisor of one drive. update() takes what the drive reported this cycle and returns the
// controlword to send in this cycle's RPDO.
//  * It enables only after requestEnable(), one CiA 402 step per cycle, and enters operation enabled only
//    while 0x6061 reports the target mode.
//  * Fault, quick stop active, a mode change while enabled, or requestDisable() drop the enable request:
//    torque is never re-enabled by itself; a new requestEnable() is needed once the cause is gone.
//  * Any exit from operation enabled that the master did not ask for (switch on disabled after STO or an
//    E-stop that cuts only the power stage, under-voltage, another master's controlword, a quick stop the
//    drive started itself) drops the enable request and sets unexpectedExit() with the reason, until the next
//    requestEnable(): the drive is never walked back to operation enabled by itself.
//  * requestFaultReset() makes exactly one rising edge of bit 7 (bit 7 clear in the cycle before, set for one
//    cycle, clear again); it is never repeated automatically while the drive stays in fault.
class Cia402Supervisor {
 public:
  explicit Cia402Supervisor(std::int8_t target_mode = kModeCyclicSynchronousTorque);

  void requestEnable();
  void requestDisable();
  void requestQuickStop();
  void requestFaultReset();

  std::uint16_t update(std::uint16_t statusword, std::int8_t mode_display);

  DriveState state() const { return state_; }
  std::uint16_t controlword() const { return controlword_; }
  bool enableRequested() const { return want_enabled_; }
  bool modeConfirmed() const { return mode_confirmed_; }
  // The drive is in operation enabled in the target mode: the only state in which torque is commanded.
  bool torqueActive() const { return state_ == DriveState::kOperationEnabled && mode_confirmed_; }
  std::uint64_t faultsSeen() const { return faults_; }      // entries into fault / fault reaction
  std::uint64_t modeLosses() const { return mode_losses_; }  // 0x6061 left the target mode while enabled
  // The drive left operation enabled without being asked (cleared by requestEnable()); the reason names the
  // state it went to ("" when none).
  bool unexpectedExit() const { return exit_state_ != DriveState::kUnknown; }
  DriveState unexpectedExitState() const { return exit_state_; }
  const char* unexpectedExitReason() const;
  std::uint64_t unexpectedExits() const { return unexpected_exits_; }

 private:
  std::int8_t target_mode_;
  DriveState state_ = DriveState::kUnknown;
  std::uint16_t controlword_ = 0;
  bool want_enabled_ = false;
  bool want_quick_stop_ = false;
  enum class ResetPhase { kNone, kArmed, kEdgeSent };
  ResetPhase reset_phase_ = ResetPhase::kNone;
  bool mode_confirmed_ = false;
  bool in_fault_ = false;
  std::uint64_t faults_ = 0;
  std::uint64_t mode_losses_ = 0;
  DriveState exit_state_ = DriveState::kUnknown;  // kUnknown: no unexpected exit pending
  std::uint64_t unexpected_exits_ = 0;
  int enable_run_ = 0;  // consecutive cycles whose controlword was "enable operation"
};

// Unit conversion between the drive's objects and SI values at the yoke (gear output).
struct DriveScaling {
  double rated_torque = 0.0;     // 0x6076 / 1000: motor rated torque [N.m], motor side, > 0
  double rated_current = 0.0;    // 0x6075 / 1000: motor rated current [A], > 0
  double counts_per_rev = 0.0;   // position encoder counts per motor revolution [counts], > 0
  double gear_ratio = 1.0;       // motor turns per yoke turn [-], > 0 (config/yoke.yaml plant.gear_ratio)
  double velocity_per_count = 0.0;  // 0x606C unit in motor counts per second [counts/s per unit]; 0: 1
};

class DriveUnits {
 public:
  // Throws std::invalid_argument naming the field, its value and the allowed range.
  explicit DriveUnits(const DriveScaling& scaling);

  // Target torque 0x6071 [per mille of rated torque] for a torque at the yoke [N.m] (motor torque = yoke
  // torque / gear ratio); rounded, saturated to int16 (*saturated set). Non-finite input gives 0 and sets
  // *saturated.
  std::int16_t targetTorque(double yoke_torque, bool* saturated = nullptr) const;
  double torqueFromDrive(std::int16_t per_mille) const;  // 0x6077 / 0x6074 -> torque at the yoke [N.m]
  double currentFromDrive(std::int16_t per_mille) const;  // 0x6078 -> motor current [A]
  double positionFromDrive(std::int32_t counts) const;    // 0x6064 -> yoke angle [rad]
  double velocityFromDrive(std::int32_t value) const;     // 0x606C -> yoke rate [rad/s]
  // 0x6072 max torque [per mille] for a limit at the yoke [N.m]; 0x6073 max current [per mille] for [A];
  // rounded down, so the drive never allows more than the limit. Throw std::invalid_argument if the limit
  // is not finite, <= 0, or beyond 65535 per mille.
  std::uint16_t maxTorque(double yoke_torque_limit) const;
  std::uint16_t maxCurrent(double current_limit) const;

  const DriveScaling& scaling() const { return s_; }

 private:
  DriveScaling s_;
  double rad_per_count_;
};

}  // namespace can
}  // namespace active_yoke
