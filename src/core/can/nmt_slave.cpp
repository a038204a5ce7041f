#include "active_yoke/core/can/nmt_slave.h"

#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {

void NmtSlave::bootUp(double now_s, FrameSink& sink) {
  sink.send(heartbeatFrame(node_id_, NmtState::kBootUp));
  state_ = NmtState::kPreOperational;
  next_s_ = now_s + od_.get(0x1017) * 1e-3;
  booted_ = true;
}

NmtSlave::Event NmtSlave::onFrame(const CanFrame& f) {
  if (isErrorFrame(f) || isExtended(f) || isRemote(f) || frameId(f) != kNmtCobId || f.len != 2) return Event::kNotNmt;
  if (f.data[1] != 0 && f.data[1] != node_id_) return Event::kStateChanged;  // for another node: nothing to do
  switch (f.data[0]) {
    case 0x01: state_ = NmtState::kOperational; break;
    case 0x02: state_ = NmtState::kStopped; break;
    case 0x80: state_ = NmtState::kPreOperational; break;
    case 0x81:
    case 0x82: return Event::kReset;
    default: break;
  }
  return Event::kStateChanged;
}

void NmtSlave::poll(double now_s, FrameSink& sink, bool silent) {
  if (!booted_) return;
  const double period = od_.get(0x1017) * 1e-3;
  if (period <= 0.0 || now_s < next_s_) return;
  if (!silent) sink.send(heartbeatFrame(node_id_, state_));
  next_s_ = now_s >= next_s_ + period ? now_s + period : next_s_ + period;
}

}  // namespace can
}  // namespace active_yoke
