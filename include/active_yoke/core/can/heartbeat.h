// CiA 301 heartbeat: the master's own producer (so the drives' consumers, 0x1016, stop them when the master
// dies) and a consumer per node (the master stops commanding a node whose heartbeat is late). Both are polled
// with a monotonic time [s]; nothing blocks, nothing allocates.
#pragma once

#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/nmt.h"

namespace active_yoke {
namespace can {

class HeartbeatProducer {
 public:
  // node_id 1..127 (the master's own ID); period_s finite > 0 [s] (object 0x1017 of the master).
  HeartbeatProducer(std::uint8_t node_id, double period_s);
  // Sends one heartbeat when due (the first at the first call); returns true if one was sent. A late call
  // sends one frame, not a burst, and the schedule restarts from now.
  bool poll(double now_s, NmtState state, FrameSink& sink);
  double periodS() const { return period_s_; }

 private:
  std::uint8_t node_id_;
  double period_s_;
  double next_s_ = 0.0;
  bool started_ = false;
};

enum class HeartbeatStatus {
  kNotSeen,  // no heartbeat yet since construction / reset()
  kAlive,    // the last heartbeat is younger than the deadline
  kLost,     // the deadline passed without a heartbeat (stays lost until the next one arrives)
};

const char* heartbeatStatusName(HeartbeatStatus status);

class HeartbeatConsumer {
 public:
  // producer_period_s: the node's 0x1017 [s], finite > 0. deadline_s [s]: the consumer time; 0 means three
  // producer periods. Throws std::invalid_argument naming the parameter.
  HeartbeatConsumer(std::uint8_t node_id, double producer_period_s, double deadline_s = 0.0);

  // True if `frame` was this node's heartbeat (used); a malformed one (DLC != 1) is counted and ignored.
  bool onFrame(const CanFrame& frame, double now_s);
  HeartbeatStatus poll(double now_s);

  HeartbeatStatus status() const { return status_; }
  NmtState lastState() const { return state_; }
  std::uint8_t nodeId() const { return node_id_; }
  double deadlineS() const { return deadline_s_; }
  std::uint64_t bootUps() const { return boot_ups_; }    // boot-up messages seen (a node reset itself)
  std::uint64_t lostEvents() const { return lost_; }     // alive -> lost transitions
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t received() const { return received_; }  // well-formed heartbeats (and boot-ups) of this node
  // True once per boot-up seen since the last call (the caller must redo the node's configuration).
  bool takeBootUp();
  void reset();

 private:
  std::uint8_t node_id_;
  double deadline_s_;
  HeartbeatStatus status_ = HeartbeatStatus::kNotSeen;
  NmtState state_ = NmtState::kUnknown;
  double last_s_ = 0.0;
  std::uint64_t boot_ups_ = 0;
  std::uint64_t boot_ups_taken_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t malformed_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace can
}  // namespace active_yoke
