// A latency histogram for the loop's real-time figures (issue 11): 1 us bins from 0 to 20 ms and one overflow bin,
// fixed storage, so recording is allocation-free and wait-free on the control path. One thread records; any thread
// may read (relaxed atomics: a reader during recording sees each bin's count at some moment, enough for figures).
// Percentiles are the upper edge of the bin that holds them (resolution 1 us; "> 20 ms" beyond the last bin).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace active_yoke {

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 20000;       // 1 us each
  static constexpr std::int64_t kBinNs = 1000;

  void record(std::int64_t ns);
  void reset();

  std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  // The p-quantile (p in [0, 1]) in microseconds; 0 when empty.
  double percentileUs(double p) const;
  double maxUs() const { return static_cast<double>(max_ns_.load(std::memory_order_relaxed)) * 1e-3; }
  // Samples above `ns` (to bin resolution: counts the bins starting at or above it).
  std::uint64_t countAbove(std::int64_t ns) const;

 private:
  std::array<std::atomic<std::uint32_t>, kBins + 1> bins_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> max_ns_{0};
};

}  // namespace active_yoke
