#include "active_yoke/core/can/nmt.h"

#include <stdexcept>
#include <string>

namespace active_yoke {
namespace can {

CanFrame nmtFrame(NmtCommand command, std::uint8_t node_id) {
  return makeFrame(kNmtCobId, {static_cast<std::uint8_t>(command), node_id});
}

const char* nmtStateName(NmtState state) {
  switch (state) {
    case NmtState::kBootUp: return "boot-up";
    case NmtState::kStopped: return "stopped";
    case NmtState::kOperational: return "operational";
    case NmtState::kPreOperational: return "pre-operational";
    case NmtState::kUnknown: break;
  }
  return "unknown";
}

CanFrame heartbeatFrame(std::uint8_t node_id, NmtState state) {
  return makeFrame(heartbeatCobId(node_id), {static_cast<std::uint8_t>(state)});
}

bool decodeHeartbeat(const CanFrame& frame, std::uint8_t& node_id, NmtState& state) {
  if (isErrorFrame(frame) || isExtended(frame) || isRemote(frame)) return false;
  const std::uint32_t id = frameId(frame);
  if (functionCode(id) != kHeartbeatBase || !validNodeId(nodeIdOf(id)) || frame.len != 1) return false;
  node_id = nodeIdOf(id);
  switch (frame.data[0] & 0x7F) {
    case 0x00: state = NmtState::kBootUp; break;
    case 0x04: state = NmtState::kStopped; break;
    case 0x05: state = NmtState::kOperational; break;
    case 0x7F: state = NmtState::kPreOperational; break;
    default: state = NmtState::kUnknown; break;
  }
  return true;
}

SyncProducer::SyncProducer(std::uint8_t counter_overflow, std::uint32_t cob_id)
    : overflow_(counter_overflow), cob_id_(cob_id) {
  if (counter_overflow == 1 || counter_overflow > 240) {
    throw std::invalid_argument("sync counter_overflow = " + std::to_string(counter_overflow) +
                                ": allowed 0 (no counter) or 2..240 (CiA 301 object 0x1019)");
  }
  if (cob_id > 0x7FF) {
    throw std::invalid_argument("sync cob_id = " + std::to_string(cob_id) + ": allowed 0x000..0x7FF");
  }
}

CanFrame SyncProducer::next() {
  ++produced_;
  if (overflow_ == 0) return makeFrame(cob_id_, nullptr, 0);
  counter_ = counter_ >= overflow_ ? 1 : static_cast<std::uint8_t>(counter_ + 1);
  return makeFrame(cob_id_, {counter_});
}

}  // namespace can
}  // namespace active_yoke
