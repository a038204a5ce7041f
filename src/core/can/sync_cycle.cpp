#include "active_yoke/core/can/sync_cycle.h"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace active_yoke {
namespace can {

SyncCycle::SyncCycle(std::vector<PdoCodec> tpdos, std::vector<PdoCodec> rpdos, SyncProducer sync)
    : tpdos_(std::move(tpdos)), rpdos_(std::move(rpdos)), sync_(sync) {
  if (tpdos_.size() > kMaxPdos || rpdos_.size() > kMaxPdos) {
    throw std::invalid_argument("sync cycle: " + std::to_string(tpdos_.size()) + " TPDOs and " +
                                std::to_string(rpdos_.size()) + " RPDOs; allowed at most 8 of each per bus");
  }
  std::vector<const PdoCodec*> all;
  for (const PdoCodec& p : tpdos_) all.push_back(&p);
  for (const PdoCodec& p : rpdos_) all.push_back(&p);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (all[i]->cobId() == all[j]->cobId()) {
        throw std::invalid_argument("pdo '" + all[i]->name() + "' cob_id = " + std::to_string(all[i]->cobId()) +
                                    ": already used by pdo '" + all[j]->name() + "'");
      }
    }
  }
  all_mask_ = tpdos_.empty() ? 0u : static_cast<std::uint32_t>((1u << tpdos_.size()) - 1u);
}

bool SyncCycle::beginCycle(FrameSink& sink) {
  ++counters_.cycles;
  arrived_ = 0;
  ambiguous_ = 0;
  receiving_ = true;
  const bool ok = sink.send(sync_.next());
  if (!ok) ++counters_.sync_not_sent;
  return ok;
}

FrameUse SyncCycle::onFrame(const CanFrame& frame) {
  for (std::size_t i = 0; i < tpdos_.size(); ++i) {
    if (frame.can_id != tpdos_[i].cobId()) continue;
    if (frame.len != tpdos_[i].length()) {  // short, or longer than the mapping: refused
      ++counters_.malformed;
      return FrameUse::kMalformed;
    }
    if (!receiving_) {
      ++counters_.late;
      return FrameUse::kLate;
    }
    const std::uint32_t bit = 1u << i;
    if (arrived_ & bit) {
      ++counters_.duplicates;
      if (!(ambiguous_ & bit) && std::memcmp(first_data_[i], frame.data, frame.len) != 0) {
        ambiguous_ |= bit;  // which copy is the device's cannot be told: neither is taken
        ++counters_.conflicting;
        std::memcpy(values_[i], prev_values_[i], sizeof values_[i]);
      }
      return FrameUse::kDuplicate;
    }
    std::memcpy(prev_values_[i], values_[i], sizeof values_[i]);
    std::memcpy(first_data_[i], frame.data, 8);
    tpdos_[i].decode(frame, values_[i], PdoCodec::kMaxFields);
    arrived_ |= bit;
    ++counters_.tpdos;
    return FrameUse::kTpdo;
  }
  return FrameUse::kNotPdo;
}

std::uint32_t SyncCycle::endReceive() {
  receiving_ = false;
  const std::uint32_t taken = arrived_ & ~ambiguous_;
  const std::uint32_t missing = all_mask_ & ~taken;
  counters_.missing += static_cast<std::uint64_t>(__builtin_popcount(missing));
  return taken;
}

bool SyncCycle::sendRpdo(std::size_t i, const double* values, std::size_t n, FrameSink& sink) {
  CanFrame f;
  if (i >= rpdos_.size() || !rpdos_[i].encode(values, n, f) || !sink.send(f)) {
    ++counters_.rpdo_not_sent;
    return false;
  }
  return true;
}

}  // namespace can
}  // namespace active_yoke
