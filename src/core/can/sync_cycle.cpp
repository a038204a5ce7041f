#include "active_yoke/core/can/sync_cycle.h"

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
  receiving_ = true;
  const bool ok = sink.send(sync_.next());
  if (!ok) ++counters_.sync_not_sent;
  return ok;
}

FrameUse SyncCycle::onFrame(const CanFrame& frame) {
  for (std::size_t i = 0; i < tpdos_.size(); ++i) {
    if (frame.can_id != tpdos_[i].cobId()) continue;
    if (frame.len < tpdos_[i].length()) {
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
      return FrameUse::kDuplicate;
    }
    tpdos_[i].decode(frame, values_[i], PdoCodec::kMaxFields);
    arrived_ |= bit;
    ++counters_.tpdos;
    return FrameUse::kTpdo;
  }
  return FrameUse::kNotPdo;
}

std::uint32_t SyncCycle::endReceive() {
  receiving_ = false;
  const std::uint32_t missing = all_mask_ & ~arrived_;
  counters_.missing += static_cast<std::uint64_t>(__builtin_popcount(missing));
  return arrived_;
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
