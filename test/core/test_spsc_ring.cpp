// SpscRing: order, refusal when full (never overwrite), wrap-around, allocation-free push of strings no longer
// than the prototype's, and no loss, duplicate or reordering between a producer and a consumer thread.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "active_yoke/core/util/spsc_ring.h"
#include "allocation_counter.h"

namespace {

using active_yoke::SpscRing;

struct Sample {
  std::uint64_t seq = 0;
  double value = 0.0;  // derived from seq: a torn element mixes two
  std::string tag;
};

Sample makeSample(std::uint64_t seq) { return Sample{seq, 0.5 * static_cast<double>(seq), "t" + std::to_string(seq % 7)}; }

TEST(SpscRing, KeepsOrderAndRefusesWhenFull) {
  SpscRing<int> ring(3);
  EXPECT_EQ(ring.capacity(), 3u);
  EXPECT_TRUE(ring.push(1));
  EXPECT_TRUE(ring.push(2));
  EXPECT_TRUE(ring.push(3));
  EXPECT_FALSE(ring.push(4));  // full: refused, the oldest is not overwritten
  std::vector<int> got;
  while (ring.pop([&](const int& v) { got.push_back(v); })) {
  }
  EXPECT_EQ(got, (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(ring.pop([](const int&) { ADD_FAILURE() << "popped from an empty ring"; }));
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<int> ring(4);
  int next_in = 0, next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int n = 1 + round % 4;
    for (int i = 0; i < n; ++i) ASSERT_TRUE(ring.push(next_in++));
    for (int i = 0; i < n; ++i) ASSERT_TRUE(ring.pop([&](const int& v) { EXPECT_EQ(v, next_out++); }));
  }
  EXPECT_EQ(next_in, next_out);
}

TEST(SpscRing, RejectsZeroCapacity) { EXPECT_THROW(SpscRing<int>(0), std::invalid_argument); }

TEST(SpscRing, PushDoesNotAllocateWithinThePrototypesSize) {
  Sample prototype;
  prototype.tag.assign(64, 'x');  // beyond the small-string buffer: the slots own heap storage of 64 chars
  SpscRing<Sample> ring(8, prototype);
  Sample s;
  s.tag.assign(40, 'y');  // built before counting
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 100; ++i) {
    s.seq = static_cast<std::uint64_t>(i);
    ring.push(s);
    ring.pop([](const Sample&) {});
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
}

TEST(SpscRing, TwoThreadsLoseNothingAndKeepOrder) {
  SpscRing<Sample> ring(16);
  constexpr std::uint64_t kCount = 50000;
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount; ++i) {
      while (!ring.push(makeSample(i))) ++refused;  // the test retries; the telemetry publisher counts a drop
    }
  });
  std::uint64_t expected = 0;
  bool ok = true;
  while (expected < kCount) {
    ring.pop([&](const Sample& s) {
      ok = ok && s.seq == expected && s.value == 0.5 * static_cast<double>(s.seq) &&
           s.tag == "t" + std::to_string(s.seq % 7);
      ++expected;
    });
  }
  producer.join();
  EXPECT_TRUE(ok) << "an element was lost, duplicated, reordered or torn";
  EXPECT_EQ(expected, kCount);
  EXPECT_FALSE(ring.pop([](const Sample&) {}));
}

}  // namespace
