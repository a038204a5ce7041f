#include "active_yoke/core/can/virtual_drive.h"

#include <algorithm>

#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"

namespace active_yoke {
namespace can {
namespace {

PdoConfig rpdo1(std::uint8_t id) {
  return {"rpdo1", rpdoCobId(1, id), {{"controlword", "uint16", 0, 1}, {"target_torque", "int16", 2, 1}}};
}
PdoConfig tpdo1(std::uint8_t id) {
  return {"tpdo1", tpdoCobId(1, id),
          {{"statusword", "uint16", 0, 1}, {"torque_actual", "int16", 2, 1}, {"position_actual", "int32", 4, 1}}};
}
PdoConfig tpdo2(std::uint8_t id) {
  return {"tpdo2", tpdoCobId(2, id),
          {{"velocity_actual", "int32", 0, 1}, {"current_actual", "int16", 4, 1}, {"mode_display", "int8", 6, 1}}};
}

// Controlword command patterns (CiA 402 table 28): mask, value.
bool is(std::uint16_t cw, std::uint16_t mask, std::uint16_t value) { return (cw & mask) == value; }
bool shutdown(std::uint16_t cw) { return is(cw, 0x87, 0x06); }
bool switchOn(std::uint16_t cw) { return is(cw, 0x8F, 0x07); }
bool switchOnEnable(std::uint16_t cw) { return is(cw, 0x8F, 0x0F); }
bool disableVoltage(std::uint16_t cw) { return is(cw, 0x82, 0x00); }
bool quickStop(std::uint16_t cw) { return is(cw, 0x86, 0x02); }

}  // namespace

VirtualCanDrive::VirtualCanDrive(const VirtualDriveConfig& c)
    : c_(c), sdo_(c.node_id, od_), nmt_(c.node_id, od_), rpdo1_(rpdo1(c.node_id)), tpdo1_(tpdo1(c.node_id)), tpdo2_(tpdo2(c.node_id)) {
  od_.addInteger(0x1000, 0, 4, OdAccess::kConst, 0x00060192);  // CiA 402 drive
  od_.addInteger(0x1001, 0, 1, OdAccess::kReadOnly, 0);
  od_.addString(0x1008, 0, OdAccess::kConst, c.device_name);
  od_.addInteger(0x1016, 0, 1, OdAccess::kConst, 1);
  od_.addInteger(0x1018, 0, 1, OdAccess::kConst, 4);  // identity: vendor, product, revision, serial
  for (std::uint8_t sub = 1; sub <= 4; ++sub) od_.addInteger(0x1018, sub, 4, OdAccess::kReadOnly, c.identity[sub - 1]);
  od_.addInteger(0x1016, 1, 4, OdAccess::kReadWrite, 0);  // (master id << 16) | time [ms]; 0: off
  od_.addInteger(0x1017, 0, 2, OdAccess::kReadWrite, c.heartbeat_ms);
  od_.addInteger(0x1400, 5, 2, OdAccess::kReadWrite, 0);  // RPDO1 event timer: deadline monitoring [ms]; 0: off
  od_.addInteger(0x603F, 0, 2, OdAccess::kReadOnly, 0);
  od_.addInteger(0x6007, 0, 2, OdAccess::kReadWrite, abort_connection::kFault);
  od_.addInteger(0x6040, 0, 2, OdAccess::kReadWrite, 0);
  od_.addInteger(0x6041, 0, 2, OdAccess::kReadOnly, 0);
  od_.addInteger(0x6060, 0, 1, OdAccess::kReadWrite, 0);
  od_.addInteger(0x6061, 0, 1, OdAccess::kReadOnly, 0);
  od_.addInteger(0x6064, 0, 4, OdAccess::kReadOnly, 0);
  od_.addInteger(0x606C, 0, 4, OdAccess::kReadOnly, 0);
  od_.addInteger(0x6071, 0, 2, OdAccess::kReadWrite, 0);
  od_.addInteger(0x6072, 0, 2, OdAccess::kReadWrite, 3000);
  od_.addInteger(0x6073, 0, 2, OdAccess::kReadWrite, 3000);
  od_.addInteger(0x6075, 0, 4, OdAccess::kReadOnly, c.rated_current_ma);
  od_.addInteger(0x6076, 0, 4, OdAccess::kReadOnly, c.rated_torque_mnm);
  od_.addInteger(0x6077, 0, 2, OdAccess::kReadOnly, 0);
  od_.addInteger(0x6078, 0, 2, OdAccess::kReadOnly, 0);
  od_.addInteger(0x6502, 0, 4, OdAccess::kConst, 1u << 9);  // supports mode 10 only
}

std::uint16_t VirtualCanDrive::statusword() const {
  constexpr std::uint16_t kVoltage = 0x0010, kQs = 0x0020, kRemote = 0x0200;
  switch (state_) {
    case DriveState::kNotReadyToSwitchOn: return 0x0000;
    case DriveState::kSwitchOnDisabled: return 0x0040 | kVoltage | kRemote;
    case DriveState::kReadyToSwitchOn: return 0x0021 | kVoltage | kQs | kRemote;
    case DriveState::kSwitchedOn: return 0x0023 | kVoltage | kQs | kRemote;
    case DriveState::kOperationEnabled: return 0x0027 | kVoltage | kQs | kRemote;
    case DriveState::kQuickStopActive: return 0x0007 | kVoltage | kRemote;
    case DriveState::kFaultReactionActive: return 0x000F | kVoltage | kRemote;
    case DriveState::kFault: return 0x0008 | kVoltage | kRemote;
    case DriveState::kUnknown: break;
  }
  return 0;
}

void VirtualCanDrive::bootUp(double now_s, FrameSink& sink) {
  state_ = DriveState::kSwitchOnDisabled;  // transition 1 after the self-test
  applied_torque_ = 0;
  rpdo_pending_ = false;
  last_cw_ = 0;
  master_seen_ = false;
  master_lost_ = false;
  rpdo_watch_ = false;
  rpdo_timed_out_ = false;
  nmt_.bootUp(now_s, sink);
}

void VirtualCanDrive::powerOn(double now_s, FrameSink& sink) {
  powered_ = true;
  bootUp(now_s, sink);
}

void VirtualCanDrive::setFeedback(std::int32_t position_counts, std::int32_t velocity, std::int16_t current) {
  position_ = position_counts;
  velocity_ = velocity;
  current_ = current;
}

void VirtualCanDrive::sendEmcy(std::uint16_t code, std::uint8_t reg, FrameSink& sink) {
  EmcyMessage m;
  m.node_id = c_.node_id;
  m.error_code = code;
  m.error_register = reg;
  od_.set(0x1001, 0, reg);
  od_.set(0x603F, 0, code);
  sink.send(emcyFrame(m));
}

void VirtualCanDrive::enterFault(std::uint16_t code, FrameSink& sink) {
  const std::uint8_t reg = static_cast<std::uint8_t>(0x01 | ((code & 0xF000) == 0x2000 ? 0x02 : 0) |
                                                     ((code & 0xF000) == 0x3000 ? 0x04 : 0) |
                                                     ((code & 0xF000) == 0x4000 ? 0x08 : 0) |
                                                     ((code & 0xFF00) == 0x8100 ? 0x10 : 0));
  sendEmcy(code, reg, sink);
  state_ = DriveState::kFaultReactionActive;
  applied_torque_ = 0;
}

void VirtualCanDrive::injectFault(std::uint16_t error_code, double, FrameSink& sink) {
  if (!powered_) return;
  enterFault(error_code, sink);
}

void VirtualCanDrive::cutPowerStage() {
  if (!powered_) return;
  if (state_ == DriveState::kOperationEnabled || state_ == DriveState::kSwitchedOn ||
      state_ == DriveState::kReadyToSwitchOn || state_ == DriveState::kQuickStopActive)
    state_ = DriveState::kSwitchOnDisabled;
  applied_torque_ = 0;
  od_.set(0x6077, 0, 0);
  od_.set(0x6041, 0, statusword());
}

void VirtualCanDrive::applyControlword(std::uint16_t cw, FrameSink& sink) {
  const bool reset_edge = (cw & 0x80) && !(last_cw_ & 0x80);
  last_cw_ = cw;
  od_.set(0x6040, 0, cw);
  switch (state_) {
    case DriveState::kSwitchOnDisabled:
      if (shutdown(cw)) state_ = DriveState::kReadyToSwitchOn;  // 2
      break;
    case DriveState::kReadyToSwitchOn:
      if (disableVoltage(cw) || quickStop(cw)) {
        state_ = DriveState::kSwitchOnDisabled;  // 7
      } else if (switchOn(cw) || switchOnEnable(cw)) {
        state_ = DriveState::kSwitchedOn;  // 3 (then 4 at the next SYNC if bit 3 stays set)
      }
      break;
    case DriveState::kSwitchedOn:
      if (disableVoltage(cw) || quickStop(cw)) {
        state_ = DriveState::kSwitchOnDisabled;  // 10
      } else if (shutdown(cw)) {
        state_ = DriveState::kReadyToSwitchOn;  // 6
      } else if (switchOnEnable(cw)) {
        state_ = DriveState::kOperationEnabled;  // 4
      }
      break;
    case DriveState::kOperationEnabled:
      if (disableVoltage(cw)) {
        state_ = DriveState::kSwitchOnDisabled;  // 9
      } else if (quickStop(cw)) {
        state_ = DriveState::kQuickStopActive;  // 11
        quick_stop_left_ = c_.quick_stop_cycles;
      } else if (shutdown(cw)) {
        state_ = DriveState::kReadyToSwitchOn;  // 8
      } else if (switchOn(cw)) {
        state_ = DriveState::kSwitchedOn;  // 5
      }
      break;
    case DriveState::kQuickStopActive:
      if (disableVoltage(cw)) state_ = DriveState::kSwitchOnDisabled;  // 12
      break;
    case DriveState::kFault:
      if (reset_edge) {  // 15: the cause was injected and is cleared by the reset
        state_ = DriveState::kSwitchOnDisabled;
        sendEmcy(0x0000, 0x00, sink);  // error reset
      }
      break;
    default:
      break;
  }
}

void VirtualCanDrive::onSync(FrameSink& sink) {
  ++syncs_;
  // Device-internal progress of the SYNC period.
  if (state_ == DriveState::kFaultReactionActive) {
    state_ = DriveState::kFault;  // 14
  } else if (state_ == DriveState::kQuickStopActive && --quick_stop_left_ <= 0) {
    state_ = DriveState::kSwitchOnDisabled;  // 12: the quick stop is over (0x605A = 2)
  }
  // The RPDO received during the last period acts now (synchronous RPDO).
  if (rpdo_pending_) {
    rpdo_pending_ = false;
    od_.set(0x6071, 0, static_cast<std::uint16_t>(rpdo_target_));
    applyControlword(rpdo_cw_, sink);
  }
  const std::int8_t mode = static_cast<std::int8_t>(od_.get(0x6060));
  od_.set(0x6061, 0, static_cast<std::uint8_t>(mode == kModeCyclicSynchronousTorque ? mode : 0));
  if (state_ == DriveState::kOperationEnabled && mode == kModeCyclicSynchronousTorque) {
    const int limit = static_cast<int>(std::min(od_.get(0x6072), od_.get(0x6073)));
    int t = static_cast<std::int16_t>(od_.get(0x6071));
    t = t > limit ? limit : (t < -limit ? -limit : t);
    applied_torque_ = static_cast<std::int16_t>(t);
  } else {
    applied_torque_ = 0;
  }
  od_.set(0x6041, 0, statusword());
  od_.set(0x6064, 0, static_cast<std::uint32_t>(position_));
  od_.set(0x606C, 0, static_cast<std::uint32_t>(velocity_));
  od_.set(0x6077, 0, static_cast<std::uint16_t>(applied_torque_));
  od_.set(0x6078, 0, static_cast<std::uint16_t>(current_));
  if (tpdos_suppressed_) return;
  CanFrame f;
  const double t1[3] = {static_cast<double>(statusword()), static_cast<double>(applied_torque_),
                        static_cast<double>(position_)};
  if (tpdo1_.encode(t1, 3, f)) sink.send(f);
  const double t2[3] = {static_cast<double>(velocity_), static_cast<double>(current_),
                        static_cast<double>(static_cast<std::int8_t>(od_.get(0x6061)))};
  if (tpdo2_.encode(t2, 3, f)) sink.send(f);
}

void VirtualCanDrive::onFrame(const CanFrame& f, double now_s, FrameSink& sink) {
  if (!powered_ || isErrorFrame(f) || isExtended(f)) return;
  handleFrame(f, now_s, sink);
  od_.set(0x6041, 0, statusword());  // an SDO upload of 0x6041 reads the state now, SYNC or not
}

void VirtualCanDrive::handleFrame(const CanFrame& f, double now_s, FrameSink& sink) {
  const std::uint32_t id = frameId(f);
  const NmtState nmt_before = nmt_.state();
  const NmtSlave::Event e = nmt_.onFrame(f);
  if (e == NmtSlave::Event::kReset) bootUp(now_s, sink);
  if (e == NmtSlave::Event::kStateChanged && nmt_before != NmtState::kStopped &&
      nmt_.state() == NmtState::kStopped) {
    ++nmt_stop_reactions_;
    abortConnection(0, sink);  // CiA 402: NMT stopped is a communication abort
  }
  if (e != NmtSlave::Event::kNotNmt) return;
  if (nmt_.state() != NmtState::kStopped && sdo_.onFrame(f, sink)) {
    // An expedited download of the controlword acts at once (not at the next SYNC, which may never come).
    const bool cw_download = f.len == 8 && (f.data[0] & 0xE3) == 0x23 && getU16(f.data + 1) == 0x6040 &&
                             f.data[3] == 0;
    if (cw_download) {
      applyControlword(static_cast<std::uint16_t>(od_.get(0x6040)), sink);
      if (state_ != DriveState::kOperationEnabled) {
        applied_torque_ = 0;
        od_.set(0x6077, 0, 0);
      }
    }
    return;
  }
  const std::uint32_t consumer = od_.get(0x1016, 1);
  const std::uint8_t master_id = static_cast<std::uint8_t>(consumer >> 16);
  if (consumer != 0 && id == heartbeatCobId(master_id) && f.len == 1) {
    master_seen_ = true;  // the consumer starts with the first heartbeat (CiA 301)
    master_lost_ = false;
    master_last_s_ = now_s;
    return;
  }
  if (nmt_.state() != NmtState::kOperational) return;
  if (id == kSyncCobId) {
    onSync(sink);
    return;
  }
  if (f.can_id == rpdo1_.cobId()) {
    double v[2];
    if (!rpdo1_.decode(f, v, 2)) return;  // short RPDO: ignored (a real drive would send EMCY 0x8210)
    rpdo_cw_ = static_cast<std::uint16_t>(v[0]);
    rpdo_target_ = static_cast<std::int16_t>(v[1]);
    rpdo_pending_ = true;
    rpdo_watch_ = od_.get(0x1400, 5) != 0;
    rpdo_timed_out_ = false;
    rpdo_last_s_ = now_s;
  }
}

void VirtualCanDrive::abortConnection(std::uint16_t code, FrameSink& sink) {
  const std::uint16_t option = static_cast<std::uint16_t>(od_.get(0x6007));
  const bool enabled = state_ == DriveState::kOperationEnabled;
  const bool powered_stage = enabled || state_ == DriveState::kReadyToSwitchOn || state_ == DriveState::kSwitchedOn;
  if (option == abort_connection::kFault && state_ != DriveState::kFault) {
    if (code != 0) {
      enterFault(code, sink);
    } else {
      state_ = DriveState::kFault;  // stopped: no SYNC to end a fault reaction, no EMCY
    }
  } else {
    if (code != 0) sendEmcy(code, 0x11, sink);  // generic + communication
    if (enabled && option == abort_connection::kQuickStop) {
      state_ = DriveState::kQuickStopActive;  // 11, then 12 after the stop
      quick_stop_left_ = c_.quick_stop_cycles;
    } else if (powered_stage && option != abort_connection::kNoAction) {
      state_ = DriveState::kSwitchOnDisabled;
    }
  }
  if (option != abort_connection::kNoAction) {
    applied_torque_ = 0;
    od_.set(0x6077, 0, 0);  // what an SDO upload reads now, with no SYNC coming from the lost master
  }
}

void VirtualCanDrive::poll(double now_s, FrameSink& sink) {
  if (!powered_) return;
  nmt_.poll(now_s, sink, heartbeat_stopped_);
  const std::uint32_t consumer = od_.get(0x1016, 1);
  const double consumer_time = (consumer & 0xFFFF) * 1e-3;
  if (consumer_time > 0.0 && master_seen_ && !master_lost_ && now_s - master_last_s_ > consumer_time) {
    master_lost_ = true;
    ++master_losses_;
    abortConnection(0x8130, sink);  // heartbeat error
  }
  const double event_time = od_.get(0x1400, 5) * 1e-3;
  if (event_time > 0.0 && rpdo_watch_ && !rpdo_timed_out_ && now_s - rpdo_last_s_ > event_time) {
    rpdo_timed_out_ = true;
    ++rpdo_timeouts_;
    abortConnection(0x8250, sink);  // RPDO timeout (CiA 301)
  }
  od_.set(0x6041, 0, statusword());
}

}  // namespace can
}  // namespace active_yoke
