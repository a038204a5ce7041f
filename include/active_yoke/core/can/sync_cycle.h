// The master's per-cycle CAN work on one bus, allocation-free:
//   beginCycle()   send SYNC; the drives and sensor modules sample and answer with their TPDOs
//   onFrame()      for each frame read until the receive deadline: decode this cycle's TPDOs
//   endReceive()   at the receive deadline: which TPDOs came, which are missing (counted)
//   sendRpdo()     the command for this cycle, before the next SYNC (it acts at that SYNC: command_delay 1)
// Frames that are not this cycle's PDOs (EMCY, heartbeat, SDO, error frames) are left to the caller.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/pdo_mapping.h"

namespace active_yoke {
namespace can {

enum class FrameUse {
  kTpdo,       // a TPDO of this cycle, decoded
  kDuplicate,  // the same TPDO twice in one cycle (the second is ignored)
  kLate,       // a TPDO after the receive deadline (counted, ignored)
  kMalformed,  // a TPDO's COB-ID with too few bytes (counted, ignored)
  kNotPdo,     // anything else: for the caller's EMCY / heartbeat / SDO / error-frame handling
};

struct CycleCounters {
  std::uint64_t cycles = 0;
  std::uint64_t tpdos = 0;       // TPDOs decoded in time
  std::uint64_t missing = 0;     // TPDOs absent at a receive deadline
  std::uint64_t late = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t conflicting = 0;  // duplicates whose data differed from the first copy (the cycle's sample dropped)
  std::uint64_t malformed = 0;
  std::uint64_t sync_not_sent = 0;  // SYNCs a full queue refused
  std::uint64_t rpdo_not_sent = 0;  // RPDOs refused (full queue) or not built (non-finite value)
};

class SyncCycle {
 public:
  static constexpr std::size_t kMaxPdos = 8;

  // Throws std::invalid_argument for more than kMaxPdos TPDOs or RPDOs, or a COB-ID used twice.
  SyncCycle(std::vector<PdoCodec> tpdos, std::vector<PdoCodec> rpdos, SyncProducer sync = SyncProducer());

  bool beginCycle(FrameSink& sink);
  FrameUse onFrame(const CanFrame& frame);
  // Bit i set: TPDO i arrived this cycle. The missing ones are counted.
  std::uint32_t endReceive();
  // Packs and sends RPDO i from values[0..fieldCount). False if not sent (counted).
  bool sendRpdo(std::size_t i, const double* values, std::size_t n, FrameSink& sink);

  std::size_t tpdoCount() const { return tpdos_.size(); }
  std::size_t rpdoCount() const { return rpdos_.size(); }
  const PdoCodec& tpdo(std::size_t i) const { return tpdos_[i]; }
  const PdoCodec& rpdo(std::size_t i) const { return rpdos_[i]; }
  unsigned syncLength() const { return sync_.dataLength(); }  // [bytes]
  // The values of TPDO i from the last cycle it arrived in (SI, per its mapping's scales).
  const double* values(std::size_t i) const { return values_[i]; }
  std::uint32_t arrived() const { return arrived_; }
  bool allArrived() const { return arrived_ == all_mask_; }
  const CycleCounters& counters() const { return counters_; }

 private:
  std::vector<PdoCodec> tpdos_;
  std::vector<PdoCodec> rpdos_;
  SyncProducer sync_;
  double values_[kMaxPdos][PdoCodec::kMaxFields] = {};
  // Issue 18 item 8: a second, different copy of a TPDO in one cycle (a spoofer, a second device on the COB-ID)
  // makes that TPDO's sample of the cycle ambiguous: the values of the cycle before are kept and it counts as
  // missing (so a persistent spoofer becomes a missing-TPDO fault). An identical copy is a plain duplicate.
  double prev_values_[kMaxPdos][PdoCodec::kMaxFields] = {};
  std::uint8_t first_data_[kMaxPdos][8] = {};
  std::uint32_t ambiguous_ = 0;
  std::uint32_t arrived_ = 0;
  std::uint32_t all_mask_ = 0;
  bool receiving_ = false;
  CycleCounters counters_;
};

// Worst-case length on the wire of a classic CAN data frame with an 11-bit identifier and `bytes` data bytes
// [bits]: 47 + 8 n fixed bits plus the most stuff bits the 34 + 8 n stuffed bits can need, floor((34+8n-1)/4).
constexpr unsigned canFrameBitsWorstCase(unsigned bytes) { return 47 + 8 * bytes + (34 + 8 * bytes - 1) / 4; }
// The same frame with no stuff bit [bits].
constexpr unsigned canFrameBitsNominal(unsigned bytes) { return 47 + 8 * bytes; }

}  // namespace can
}  // namespace active_yoke
