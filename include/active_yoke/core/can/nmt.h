// CiA 301 network management: the master's NMT commands, node states as reported in heartbeats, and the
// SYNC producer (SYNC is a broadcast of the master's clock; the drives sample and answer on it).
#pragma once

#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,                // -> operational (PDOs flow)
  kStop = 0x02,                 // -> stopped
  kEnterPreOperational = 0x80,  // -> pre-operational (SDO only)
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
  kUnknown = 0xFF,  // no heartbeat seen yet, or an undefined state byte
};

// NMT command frame 000#<cs><node>; node_id 0 addresses all nodes.
CanFrame nmtFrame(NmtCommand command, std::uint8_t node_id);

const char* nmtStateName(NmtState state);

// Heartbeat / boot-up frame of node_id in `state` (700+id, 1 byte).
CanFrame heartbeatFrame(std::uint8_t node_id, NmtState state);

// True for a well-formed heartbeat (COB-ID 0x701..0x77F, DLC 1, not remote): gives node and state (the
// node-guarding toggle bit 7 masked off). A boot-up message is a heartbeat with state kBootUp.
bool decodeHeartbeat(const CanFrame& frame, std::uint8_t& node_id, NmtState& state);

// SYNC producer. counter_overflow 0: SYNC without data (DLC 0); 2..240: a 1-byte counter 1..overflow (0x1019).
class SyncProducer {
 public:
  explicit SyncProducer(std::uint8_t counter_overflow = 0, std::uint32_t cob_id = kSyncCobId);
  CanFrame next();  // the next SYNC to send (advances the counter)
  std::uint64_t produced() const { return produced_; }
  unsigned dataLength() const { return overflow_ == 0 ? 0u : 1u; }  // DLC of the SYNC frames [bytes]

 private:
  std::uint8_t overflow_;
  std::uint32_t cob_id_;
  std::uint8_t counter_ = 0;
  std::uint64_t produced_ = 0;
};

}  // namespace can
}  // namespace active_yoke
