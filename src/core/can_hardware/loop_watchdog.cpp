#include "active_yoke/core/can_hardware/loop_watchdog.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/nmt.h"

namespace active_yoke {

namespace {

const LoopWatchdogConfig& checked(const LoopWatchdogConfig& c) {
  if (!can::validNodeId(c.drive_node_id))
    throw std::invalid_argument("loop watchdog drive_node_id = " + std::to_string(c.drive_node_id) +
                                ": allowed 1..127");
  if (!std::isfinite(c.stall_timeout_s) || c.stall_timeout_s < 0.0)
    throw std::invalid_argument("loop watchdog stall_timeout = " + std::to_string(c.stall_timeout_s) +
                                " s: must be finite and >= 0 (0 = the heartbeat is not tied to the loop)");
  return c;  // the master's node ID and period are checked by HeartbeatProducer
}

}  // namespace

LoopWatchdog::LoopWatchdog(const LoopWatchdogConfig& config)
    : c_(checked(config)), producer_(config.master_node_id, config.heartbeat_period_s) {}

can::CanFrame LoopWatchdog::disableVoltageSdo(std::uint8_t drive_node_id) {
  // ccs 1 (initiate download), n = 2 unused bytes, expedited, size indicated: 0x2B; 0x6040:00 = 0x0000.
  return can::makeFrame(can::sdoRequestCobId(drive_node_id), {0x2B, 0x40, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00});
}

void LoopWatchdog::poll(double now_s, can::FrameSink& sink) {
  const std::uint64_t p = progress_.load(std::memory_order_relaxed);
  const bool armed = armed_.load(std::memory_order_acquire);
  if (armed && !armed_seen_) {
    armed_seen_ = true;  // the stall time counts from the arming, not from construction
    last_progress_s_ = now_s;
    seen_ = p;
  }
  if (p != seen_) {
    seen_ = p;
    last_progress_s_ = now_s;
    if (stalled_.load(std::memory_order_relaxed)) stalled_.store(false, std::memory_order_release);
  }
  const double stall = now_s - last_progress_s_;
  const bool stalled_now = armed_seen_ && c_.stall_timeout_s > 0.0 && stall > c_.stall_timeout_s;
  if (!stalled_now) {
    producer_.poll(now_s, can::NmtState::kOperational, sink);
    return;
  }
  last_stall_s_.store(stall, std::memory_order_release);
  if (!stalled_.load(std::memory_order_relaxed)) {
    stalled_.store(true, std::memory_order_release);
    trips_.fetch_add(1, std::memory_order_acq_rel);
    next_sdo_s_ = now_s;
  }
  if (now_s >= next_sdo_s_) {
    sink.send(disableVoltageSdo(c_.drive_node_id));
    next_sdo_s_ = now_s + c_.heartbeat_period_s;
  }
}

}  // namespace active_yoke
