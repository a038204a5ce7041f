// A CiA 402 servo drive simulated on the CAN level, for the virtual CAN bench and the tests: NMT slave with
// boot-up, SDO server over a small object dictionary, the device-side CiA 402 state machine driven by the
// controlword, cyclic synchronous torque (mode 10), PDOs on SYNC (the mapping of docs/can.md), heartbeat
// producer (0x1017) and consumer of the master (0x1016:1), the 0x6007 reaction to a lost master, EMCY.
// Deadline monitoring of RPDO1 (CiA 301 0x1400:05 event timer [ms], 0 = off): armed by the first RPDO after
// the timer is set, an RPDO missing for longer sends EMCY 0x8250 (RPDO timeout) and applies the 0x6007
// reaction, so a master whose loop stalls cannot leave the last target torque in effect. A controlword written
// by SDO (0x6040:00) acts at once, as on a real drive (the master's loop watchdog disables the drive that way).
// NMT stop from operational applies the 0x6007 reaction too (CiA 402 lists it), without EMCY (a stopped node
// sends only its heartbeat); a stopped node answers no SDO and takes no PDO or SYNC.
// The plant is outside: setFeedback() gives position, velocity and current, appliedTorque() is the torque
// in effect. Single-threaded; feed it every bus frame and poll it with a monotonic time [s].
#pragma once

#include <cstdint>
#include <string>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/identity.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/nmt_slave.h"
#include "active_yoke/core/can/object_dictionary.h"
#include "active_yoke/core/can/pdo_mapping.h"
#include "active_yoke/core/can/sdo_server.h"

namespace active_yoke {
namespace can {

struct VirtualDriveConfig {
  std::uint8_t node_id = 1;
  std::string device_name = "active_yoke virtual CiA 402 drive";
  std::uint32_t rated_torque_mnm = 320;    // 0x6076 [mN.m]
  std::uint32_t rated_current_ma = 3000;   // 0x6075 [mA]
  std::uint16_t heartbeat_ms = 100;        // 0x1017 at power-on [ms]
  int quick_stop_cycles = 5;               // SYNC cycles the quick stop takes before switch on disabled
  // 0x1018 identity: vendor ID, product code, revision number, serial number (config/bench.yaml
  // drive.identity and config/eds/virtual_cia402_drive.eds give the first three).
  std::uint32_t identity[4] = {kVirtualVendorId, 0x00000192, 0x00010000, 0x00000001};
};

// 0x6007 abort connection option codes.
namespace abort_connection {
constexpr std::uint16_t kNoAction = 0;
constexpr std::uint16_t kFault = 1;
constexpr std::uint16_t kDisableVoltage = 2;
constexpr std::uint16_t kQuickStop = 3;
}  // namespace abort_connection

class VirtualCanDrive {
 public:
  explicit VirtualCanDrive(const VirtualDriveConfig& config = VirtualDriveConfig());

  // Power on: boot-up message, then pre-operational.
  void powerOn(double now_s, FrameSink& sink);
  void onFrame(const CanFrame& frame, double now_s, FrameSink& sink);
  void poll(double now_s, FrameSink& sink);

  void setFeedback(std::int32_t position_counts, std::int32_t velocity, std::int16_t current_per_mille);
  // Torque in effect [per mille of rated torque]: the latched target in operation enabled and mode 10,
  // clamped to 0x6072/0x6073; zero otherwise.
  std::int16_t appliedTorque() const { return applied_torque_; }

  // Fault injection.
  void injectFault(std::uint16_t error_code, double now_s, FrameSink& sink);  // EMCY, fault reaction, fault
  // STO / an E-stop that cuts only the power stage: operation enabled -> switch on disabled, no fault, no EMCY.
  void cutPowerStage();
  void setHeartbeatStopped(bool stopped) { heartbeat_stopped_ = stopped; }
  void setTpdosSuppressed(bool suppressed) { tpdos_suppressed_ = suppressed; }
  SdoServer& sdoServer() { return sdo_; }

  DriveState state() const { return state_; }
  NmtState nmtState() const { return nmt_.state(); }
  std::uint16_t statusword() const;
  ObjectDictionary& od() { return od_; }
  const ObjectDictionary& od() const { return od_; }
  std::uint64_t syncs() const { return syncs_; }
  std::uint64_t masterHeartbeatLosses() const { return master_losses_; }
  std::uint64_t rpdoTimeouts() const { return rpdo_timeouts_; }
  std::uint64_t nmtStopReactions() const { return nmt_stop_reactions_; }

 private:
  void bootUp(double now_s, FrameSink& sink);
  void handleFrame(const CanFrame& frame, double now_s, FrameSink& sink);
  void onSync(FrameSink& sink);
  void applyControlword(std::uint16_t cw, FrameSink& sink);
  void sendEmcy(std::uint16_t code, std::uint8_t reg, FrameSink& sink);
  void enterFault(std::uint16_t code, FrameSink& sink);
  // The 0x6007 abort-connection reaction (lost master, RPDO timeout, NMT stop): EMCY `code`, then the option.
  // code 0: no EMCY (a stopped node sends none).
  void abortConnection(std::uint16_t code, FrameSink& sink);

  VirtualDriveConfig c_;
  ObjectDictionary od_;
  SdoServer sdo_;
  NmtSlave nmt_;
  PdoCodec rpdo1_, tpdo1_, tpdo2_;
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  bool powered_ = false;
  std::uint16_t last_cw_ = 0;
  bool rpdo_pending_ = false;
  std::uint16_t rpdo_cw_ = 0;
  std::int16_t rpdo_target_ = 0;
  std::int16_t applied_torque_ = 0;
  int quick_stop_left_ = 0;
  std::int32_t position_ = 0;
  std::int32_t velocity_ = 0;
  std::int16_t current_ = 0;
  bool heartbeat_stopped_ = false;
  bool tpdos_suppressed_ = false;
  bool master_seen_ = false;
  bool master_lost_ = false;
  double master_last_s_ = 0.0;
  std::uint64_t master_losses_ = 0;
  bool rpdo_watch_ = false;      // the event timer is armed (an RPDO arrived since it was set)
  bool rpdo_timed_out_ = false;  // until the next RPDO
  double rpdo_last_s_ = 0.0;
  std::uint64_t rpdo_timeouts_ = 0;
  std::uint64_t nmt_stop_reactions_ = 0;
  std::uint64_t syncs_ = 0;
};

}  // namespace can
}  // namespace active_yoke
