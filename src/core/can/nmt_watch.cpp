#include "active_yoke/core/can/nmt_watch.h"

#include <cstdio>

#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {

namespace {

const char* commandName(std::uint8_t cs) {
  switch (cs) {
    case 0x01: return "start";
    case 0x02: return "stop";
    case 0x80: return "enter pre-operational";
    case 0x81: return "reset node";
    case 0x82: return "reset communication";
    default: return "unknown";
  }
}

}  // namespace

NmtWatch::NmtWatch(std::uint8_t node_id, bool take_down, double restart_interval_s)
    : node_id_(node_id), take_down_(take_down), restart_interval_s_(restart_interval_s) {}

bool NmtWatch::onFrame(const CanFrame& f) {
  if (isErrorFrame(f) || isExtended(f) || isRemote(f) || frameId(f) != kNmtCobId || f.len != 2) return false;
  if (f.data[1] != 0 && f.data[1] != node_id_) return true;
  ++foreign_;
  const std::uint8_t cs = f.data[0];
  if (cs == 0x02 || cs == 0x80 || cs == 0x81 || cs == 0x82) pending_cmd_ = cs;
  return true;
}

bool NmtWatch::update(const HeartbeatConsumer& hb, bool may_restart, double now_s, FrameSink& sink) {
  const NmtState st = hb.lastState();
  const bool fresh = hb.received() > armed_count_;
  if (fresh && st == NmtState::kOperational) confirmed_ = true;
  // Pre-operational right after the start is a heartbeat that crossed the master's NMT start on the bus.
  const bool starting = !confirmed_ && st == NmtState::kPreOperational && now_s < confirm_deadline_s_;
  const bool hb_out = fresh && !starting &&
                      (st == NmtState::kStopped || st == NmtState::kPreOperational || st == NmtState::kBootUp);
  if (!lost_ && (pending_cmd_ != 0 || hb_out)) {
    lost_ = true;
    restart_sent_ = false;
    ++events_;
    const char* done = take_down_ ? ": torque off by NMT pre-operational and SDO 0x6040 = 0 (disable voltage)" : "";
    if (pending_cmd_ != 0)
      std::snprintf(text_, sizeof text_, "node %u: NMT %s (0x%02X) from another master on the bus%s", node_id_,
                    commandName(pending_cmd_), pending_cmd_, done);
    else if (!confirmed_ && st == NmtState::kPreOperational)
      std::snprintf(text_, sizeof text_, "node %u did not report NMT operational after the master's start: its "
                    "heartbeat says %s%s", node_id_, nmtStateName(st), done);
    else
      std::snprintf(text_, sizeof text_, "node %u left NMT operational: its heartbeat says %s%s", node_id_,
                    nmtStateName(st), done);
    if (take_down_) {
      sink.send(nmtFrame(NmtCommand::kEnterPreOperational, node_id_));
      sink.send(makeFrame(sdoRequestCobId(node_id_), {0x2B, 0x40, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
    }
  }
  pending_cmd_ = 0;
  if (!lost_) return false;
  if (restart_sent_ && hb.received() > restart_hb_count_ && st == NmtState::kOperational) {
    lost_ = false;  // back in operational after the master's own start
    armed_count_ = restart_hb_count_;
    text_[0] = '\0';
    return false;
  }
  if (may_restart && now_s >= next_restart_s_) {
    sink.send(nmtFrame(NmtCommand::kStart, node_id_));
    restart_sent_ = true;
    restart_hb_count_ = hb.received();
    next_restart_s_ = now_s + restart_interval_s_;
  }
  return true;
}

}  // namespace can
}  // namespace active_yoke
