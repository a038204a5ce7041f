#include "active_yoke/core/can/sdo_sequence.h"

#include <cstdio>
#include <stdexcept>

#include "active_yoke/core/can/cia402.h"

namespace active_yoke {
namespace can {
namespace {

std::string object(const SdoWrite& w) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", w.index, w.sub_index);
  return buf;
}

}  // namespace

void validateSdoWrites(const std::vector<SdoWrite>& writes) {
  for (std::size_t i = 0; i < writes.size(); ++i) {
    const SdoWrite& w = writes[i];
    const std::string where = "startup_sdo[" + std::to_string(i) + "] (" + object(w) + ")";
    if (w.size != 1 && w.size != 2 && w.size != 4) {
      throw std::invalid_argument(where + " size = " + std::to_string(w.size) + ": allowed 1, 2 or 4 bytes");
    }
    if (w.size < 4 && w.value >> (8 * w.size) != 0) {
      throw std::invalid_argument(where + " value = " + std::to_string(w.value) + ": does not fit in " +
                                  std::to_string(w.size) + " byte(s), at most " +
                                  std::to_string((1u << (8 * w.size)) - 1u));
    }
  }
}

SdoSequence::SdoSequence(SdoClient& client, std::vector<SdoWrite> writes) : client_(client), writes_(std::move(writes)) {
  validateSdoWrites(writes_);
}

bool SdoSequence::poll(double now_s, FrameSink& sink) {
  if (failed_) return false;
  client_.poll(now_s, sink);
  if (client_.busy()) return true;
  if (started_) {
    const SdoWrite& w = writes_[next_ - 1];
    if (client_.state() != SdoState::kDone) {
      failed_ = true;
      char buf[256];
      error_ = std::string(client_.describe(buf, sizeof buf)) + (w.what.empty() ? "" : " (" + w.what + ")");
      return false;
    }
    ++completed_;
    started_ = false;
  }
  if (next_ == writes_.size()) return false;
  const SdoWrite& w = writes_[next_];
  if (!client_.startDownloadValue(w.index, w.sub_index, w.value, w.size, now_s, sink)) return true;  // retry
  ++next_;
  started_ = true;
  return true;
}

std::vector<SdoWrite> driveSafetyWrites(std::uint8_t master_node_id, std::uint16_t master_heartbeat_consumer_ms,
                                        std::uint16_t drive_heartbeat_ms, std::uint16_t max_torque_per_mille,
                                        std::uint16_t max_current_per_mille) {
  return {
      {0x6060, 0, 1, static_cast<std::uint32_t>(kModeCyclicSynchronousTorque), "modes of operation = cyclic synchronous torque"},
      {0x6007, 0, 2, 3, "abort connection option = quick stop"},
      {0x1016, 1, 4, (static_cast<std::uint32_t>(master_node_id) << 16) | master_heartbeat_consumer_ms,
       "consumer of the master's heartbeat"},
      {0x1017, 0, 2, drive_heartbeat_ms, "producer heartbeat time"},
      {0x6072, 0, 2, max_torque_per_mille, "max torque"},
      {0x6073, 0, 2, max_current_per_mille, "max current"},
  };
}

}  // namespace can
}  // namespace active_yoke
