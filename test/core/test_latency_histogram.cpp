// LatencyHistogram against a brute-force oracle: the same samples sorted, the quantile read off by rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "active_yoke/core/hardware/latency_histogram.h"
#include "allocation_counter.h"

namespace active_yoke {
namespace {

TEST(LatencyHistogram, PercentilesMatchTheSortedSamplesToOneMicrosecond) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> d(std::log(60e3), 0.6);  // ~60 us median, a long tail [ns]
  LatencyHistogram h;
  std::vector<std::int64_t> v;
  for (int i = 0; i < 100000; ++i) {
    const auto ns = static_cast<std::int64_t>(d(rng));
    v.push_back(ns);
    h.record(ns);
  }
  std::sort(v.begin(), v.end());
  EXPECT_EQ(h.count(), v.size());
  for (const double p : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
    const double oracle_us = std::min<double>(static_cast<double>(v[rank]) * 1e-3, 20000.0);
    // The histogram reports the upper edge of the 1 us bin holding the sample: within (0, 1] us above it.
    EXPECT_GT(h.percentileUs(p), oracle_us - 1e-9) << p;
    EXPECT_LE(h.percentileUs(p), oracle_us + 1.0) << p;
  }
  EXPECT_DOUBLE_EQ(h.maxUs(), static_cast<double>(v.back()) * 1e-3);
  const std::int64_t limit = 200000;  // 200 us
  const auto above = static_cast<std::uint64_t>(v.end() - std::lower_bound(v.begin(), v.end(), limit));
  EXPECT_EQ(h.countAbove(limit), above);
}

TEST(LatencyHistogram, OverflowNegativeAndEmpty) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentileUs(0.99), 0.0);
  h.record(-5);           // clock skew: counted as 0
  h.record(50'000'000);   // 50 ms: beyond the last bin, reported by its maximum
  EXPECT_EQ(h.count(), 2u);
  EXPECT_DOUBLE_EQ(h.percentileUs(0.5), 1.0);
  EXPECT_DOUBLE_EQ(h.percentileUs(1.0), 50000.0);
  EXPECT_EQ(h.countAbove(20'000'000), 1u);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
}

TEST(LatencyHistogram, RecordingDoesNotAllocate) {
  LatencyHistogram h;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 1000; ++i) h.record(i * 997);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(h.count(), 1000u);
}

}  // namespace
}  // namespace active_yoke
