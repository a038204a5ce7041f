// MessagePool: a message is handed out again only when nobody else holds it (a subscriber keeps the pointer it
// was given), a pool held whole allocates and counts, and a steady 1-in-1-out use allocates nothing.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "active_yoke/core/util/message_pool.h"
#include "allocation_counter.h"

namespace {

using active_yoke::MessagePool;

struct Msg {
  int value = 0;
};

TEST(MessagePool, NeverHandsOutAMessageSomeoneHolds) {
  MessagePool<Msg> pool(4);
  std::vector<boost::shared_ptr<Msg>> held;
  std::set<Msg*> seen;
  for (int i = 0; i < 4; ++i) {
    held.push_back(pool.acquire());
    EXPECT_TRUE(seen.insert(held.back().get()).second) << "message " << i << " was handed out twice";
  }
  EXPECT_EQ(pool.allocations(), 0u);
  // All four held: the fifth is allocated, not one of them.
  const auto extra = pool.acquire();
  EXPECT_EQ(seen.count(extra.get()), 0u);
  EXPECT_EQ(pool.allocations(), 1u);
  // One released: exactly that one comes back.
  Msg* released = held[2].get();
  held[2].reset();
  EXPECT_EQ(pool.acquire().get(), released);
  EXPECT_EQ(pool.allocations(), 1u);
}

TEST(MessagePool, SkipsHeldMessagesInRoundRobin) {
  MessagePool<Msg> pool(3);
  const auto a = pool.acquire();  // slot 0, kept (like the hardware's last state)
  Msg* b = pool.acquire().get();  // slot 1, released at once
  Msg* c = pool.acquire().get();  // slot 2
  Msg* d = pool.acquire().get();  // wraps to slot 0: held, skipped -> slot 1
  EXPECT_EQ(d, b);
  EXPECT_NE(d, a.get());
  EXPECT_NE(b, c);
  EXPECT_EQ(pool.allocations(), 0u);
}

TEST(MessagePool, SteadyPublishingAllocatesNothing) {
  MessagePool<Msg> pool(8);
  boost::shared_ptr<Msg> last;  // the publisher keeps the newest, a subscriber queue of 4 keeps more
  std::vector<boost::shared_ptr<Msg>> queue(4);
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 1000; ++i) {
    boost::shared_ptr<Msg> m = pool.acquire();
    m->value = i;
    queue[static_cast<std::size_t>(i) % queue.size()] = m;
    last = m;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(pool.allocations(), 0u);
  EXPECT_EQ(last->value, 999);
}

}  // namespace
