#include "active_yoke/core/hardware/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace active_yoke {

void LatencyHistogram::record(std::int64_t ns) {
  if (ns < 0) ns = 0;  // a reading of two clocks a hair apart
  const auto bin = static_cast<std::size_t>(std::min<std::int64_t>(ns / kBinNs, static_cast<std::int64_t>(kBins)));
  bins_[bin].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  if (ns > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(ns, std::memory_order_relaxed);
}

void LatencyHistogram::reset() {
  for (auto& b : bins_) b.store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  max_ns_.store(0, std::memory_order_relaxed);
}

double LatencyHistogram::percentileUs(double p) const {
  std::uint64_t total = 0;
  for (const auto& b : bins_) total += b.load(std::memory_order_relaxed);
  if (total == 0) return 0.0;
  p = std::clamp(p, 0.0, 1.0);
  // The smallest bin whose cumulative count reaches ceil(p * total) (at least the first sample).
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(total))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i <= kBins; ++i) {
    seen += bins_[i].load(std::memory_order_relaxed);
    if (seen >= rank) return i == kBins ? maxUs() : static_cast<double>(i + 1) * kBinNs * 1e-3;
  }
  return maxUs();
}

std::uint64_t LatencyHistogram::countAbove(std::int64_t ns) const {
  const auto first = static_cast<std::size_t>(std::clamp<std::int64_t>(ns / kBinNs, 0, static_cast<std::int64_t>(kBins)));
  std::uint64_t n = 0;
  for (std::size_t i = first; i <= kBins; ++i) n += bins_[i].load(std::memory_order_relaxed);
  return n;
}

}  // namespace active_yoke
