// The NMT slave side of a virtual CANopen device: boot-up message, NMT commands addressed to the node (or to
// all), and the heartbeat producer with the period of its object 0x1017 [ms].
#pragma once

#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/object_dictionary.h"

namespace active_yoke {
namespace can {

class NmtSlave {
 public:
  enum class Event { kNotNmt, kStateChanged, kReset };

  // od must hold 0x1017 (UNSIGNED16, producer heartbeat time [ms]).
  NmtSlave(std::uint8_t node_id, const ObjectDictionary& od) : node_id_(node_id), od_(od) {}

  // Sends the boot-up message; the node is then pre-operational.
  void bootUp(double now_s, FrameSink& sink);
  // kReset: a reset node / reset communication command; the device resets itself and calls bootUp().
  Event onFrame(const CanFrame& frame);
  // Heartbeat when due (unless `silent`: fault injection).
  void poll(double now_s, FrameSink& sink, bool silent = false);
  NmtState state() const { return state_; }

 private:
  std::uint8_t node_id_;
  const ObjectDictionary& od_;
  NmtState state_ = NmtState::kBootUp;
  double next_s_ = 0.0;
  bool booted_ = false;
};

}  // namespace can
}  // namespace active_yoke
