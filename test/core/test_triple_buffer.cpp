// TripleBuffer: freshness semantics and absence of torn / out-of-order values under a concurrent writer.
#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "active_yoke/core/util/triple_buffer.h"

namespace {

struct Gains {
  std::uint64_t version;
  double Ja, Da, Ka;  // a torn read would mix versions: each field is derived from `version`
};

Gains makeGains(std::uint64_t v) { return Gains{v, 1.0 * v, -2.0 * v, 3.0 * v + 1.0}; }

TEST(TripleBuffer, InitialValueIsNotFresh) {
  active_yoke::TripleBuffer<Gains> box(makeGains(7));
  Gains g{};
  EXPECT_FALSE(box.read(g));
  EXPECT_EQ(g.version, 7u);
  EXPECT_DOUBLE_EQ(g.Ka, 22.0);
}

TEST(TripleBuffer, FreshExactlyOnceAndNewestWins) {
  active_yoke::TripleBuffer<Gains> box(makeGains(0));
  box.write(makeGains(1));
  box.write(makeGains(2));
  box.write(makeGains(3));
  Gains g{};
  EXPECT_TRUE(box.read(g));
  EXPECT_EQ(g.version, 3u);
  EXPECT_FALSE(box.read(g));
  EXPECT_EQ(g.version, 3u);
  box.write(makeGains(4));
  EXPECT_EQ(box.latest().version, 4u);
  EXPECT_FALSE(box.read(g));
  EXPECT_EQ(g.version, 4u);
}

TEST(TripleBuffer, ConcurrentWriterNeverTearsOrGoesBackwards) {
  constexpr std::uint64_t kWrites = 200000;
  active_yoke::TripleBuffer<Gains> box(makeGains(0));
  std::thread writer([&box] {
    for (std::uint64_t v = 1; v <= kWrites; ++v) box.write(makeGains(v));
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0, backwards = 0;
  Gains g{};
  while (last < kWrites) {
    box.read(g);
    const Gains expected = makeGains(g.version);
    if (g.Ja != expected.Ja || g.Da != expected.Da || g.Ka != expected.Ka) ++torn;
    if (g.version < last) ++backwards;
    last = g.version;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(box.latest().version, kWrites);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
