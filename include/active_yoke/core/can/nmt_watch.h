// Watches that a node the master put in NMT operational stays there (issue 18 items 3 and 4).
//
// An NMT stop (000#0201 from any tool) leaves a CiA 402 drive in its last CiA 402 state: a stopped node takes
// no PDO, so the master's zero-torque RPDO is ignored. The watch sees it two ways: an NMT command on the bus
// (the master never receives its own frames, so every one seen came from someone else) addressed to the node,
// and the NMT state in each of the node's heartbeats (stopped, pre-operational, boot-up). Then the node is
// "lost" (a fault of that node) and, for a drive, the watch takes the torque off by what a non-operational
// node obeys: NMT enter pre-operational (a stopped node takes that) and an SDO download of 0x6040:00 = 0x0000
// (disable voltage; SDO works in pre-operational). Recovery: once the node has dropped its enable wish, the
// watch sends NMT start (at most every `restart_interval_s`) and clears when a heartbeat received after it
// reports operational. Never restarted after a boot-up (the node lost its configuration): the caller passes
// may_restart = false then. Allocation-free; polled by the cycle.
#pragma once

#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/heartbeat.h"
#include "active_yoke/core/can/nmt.h"

namespace active_yoke {
namespace can {

class NmtWatch {
 public:
  // take_down: send NMT pre-operational and the SDO disable voltage when the node is lost (a drive).
  NmtWatch(std::uint8_t node_id, bool take_down, double restart_interval_s = 0.2);

  // After the master's own NMT start: only heartbeats received from now on count (the node's last one may still
  // say pre-operational from before the start). A heartbeat the node sent while the start was on its way still
  // says pre-operational and can arrive after this call: pre-operational is taken until the node's first
  // operational heartbeat, for at most confirm_s after now_s (then "did not report operational" makes it lost).
  void arm(const HeartbeatConsumer& hb, double now_s = 0.0, double confirm_s = 0.0) {
    armed_count_ = hb.received();
    confirmed_ = false;
    confirm_deadline_s_ = now_s + confirm_s;
  }
  // Any frame the master received; true if it was an NMT command (COB-ID 0, DLC 2). One addressed to this node
  // (or to all) that leaves operational (stop, pre-operational, reset) makes it lost at the next update().
  bool onFrame(const CanFrame& frame);
  // Once per cycle after start-up. may_restart: the node dropped its enable wish and the node did not reboot.
  // Returns true while the node is lost.
  bool update(const HeartbeatConsumer& hb, bool may_restart, double now_s, FrameSink& sink);

  bool lost() const { return lost_; }
  // Why (valid while lost(); names the node, the state or the command, and what was done).
  const char* text() const { return text_; }
  std::uint64_t events() const { return events_; }
  std::uint64_t foreignCommands() const { return foreign_; }

 private:
  std::uint8_t node_id_;
  bool take_down_;
  double restart_interval_s_;
  std::uint64_t armed_count_ = 0;
  bool confirmed_ = false;          // an operational heartbeat came after arm()
  double confirm_deadline_s_ = 0.0;
  std::uint8_t pending_cmd_ = 0;  // a foreign NMT command seen since the last update (0: none)
  bool lost_ = false;
  bool restart_sent_ = false;
  std::uint64_t restart_hb_count_ = 0;
  double next_restart_s_ = 0.0;
  std::uint64_t events_ = 0;
  std::uint64_t foreign_ = 0;
  char text_[200] = "";
};

}  // namespace can
}  // namespace active_yoke
