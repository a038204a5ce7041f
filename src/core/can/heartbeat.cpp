#include "active_yoke/core/can/heartbeat.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {
namespace {

void checkNode(std::uint8_t node_id, const char* what) {
  if (!validNodeId(node_id)) {
    throw std::invalid_argument(std::string(what) + " node_id = " + std::to_string(node_id) + ": allowed 1..127");
  }
}

void checkPeriod(double v, const char* name, bool zero_allowed) {
  if (!std::isfinite(v) || v < 0.0 || (!zero_allowed && v == 0.0)) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) + " s: must be finite and " +
                                (zero_allowed ? ">= 0 s (0: three producer periods)" : "> 0 s"));
  }
}

}  // namespace

HeartbeatProducer::HeartbeatProducer(std::uint8_t node_id, double period_s) : node_id_(node_id), period_s_(period_s) {
  checkNode(node_id, "heartbeat producer");
  checkPeriod(period_s, "heartbeat producer period", false);
}

bool HeartbeatProducer::poll(double now_s, NmtState state, FrameSink& sink) {
  if (started_ && now_s < next_s_) return false;
  const bool late = started_ && now_s >= next_s_ + period_s_;
  next_s_ = (!started_ || late) ? now_s + period_s_ : next_s_ + period_s_;
  started_ = true;
  return sink.send(heartbeatFrame(node_id_, state));
}

const char* heartbeatStatusName(HeartbeatStatus status) {
  switch (status) {
    case HeartbeatStatus::kNotSeen: return "not seen";
    case HeartbeatStatus::kAlive: return "alive";
    case HeartbeatStatus::kLost: return "lost";
  }
  return "?";
}

HeartbeatConsumer::HeartbeatConsumer(std::uint8_t node_id, double producer_period_s, double deadline_s)
    : node_id_(node_id) {
  checkNode(node_id, "heartbeat consumer");
  checkPeriod(producer_period_s, "heartbeat producer_period", false);
  checkPeriod(deadline_s, "heartbeat consumer deadline", true);
  deadline_s_ = deadline_s > 0.0 ? deadline_s : 3.0 * producer_period_s;
}

bool HeartbeatConsumer::onFrame(const CanFrame& frame, double now_s) {
  if (isErrorFrame(frame) || isExtended(frame)) return false;
  if (frameId(frame) != heartbeatCobId(node_id_)) return false;
  std::uint8_t node = 0;
  NmtState state = NmtState::kUnknown;
  if (!decodeHeartbeat(frame, node, state)) {
    ++malformed_;
    return false;
  }
  if (state == NmtState::kBootUp) ++boot_ups_;
  ++received_;
  state_ = state;
  last_s_ = now_s;
  status_ = HeartbeatStatus::kAlive;
  return true;
}

HeartbeatStatus HeartbeatConsumer::poll(double now_s) {
  if (status_ == HeartbeatStatus::kAlive && now_s - last_s_ > deadline_s_) {
    status_ = HeartbeatStatus::kLost;
    ++lost_;
  }
  return status_;
}

bool HeartbeatConsumer::takeBootUp() {
  if (boot_ups_taken_ == boot_ups_) return false;
  boot_ups_taken_ = boot_ups_;
  return true;
}

void HeartbeatConsumer::reset() {
  status_ = HeartbeatStatus::kNotSeen;
  state_ = NmtState::kUnknown;
}

}  // namespace can
}  // namespace active_yoke
