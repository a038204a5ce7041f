// SenderIdentity: the rule that decides whose hw/command and safety/verdict count (issue 9, "who may speak").
#include <gtest/gtest.h>

#include "active_yoke/core/safety/sender_identity.h"

namespace active_yoke {
namespace {

TEST(SenderId, IsFnv1aOfTheName) {
  // Published FNV-1a 32-bit test vectors (Fowler/Noll/Vo): "" -> 0x811c9dc5, "a" -> 0xe40c292c,
  // "foobar" -> 0xbf9cf968.
  EXPECT_EQ(senderId(""), 0x811c9dc5u);
  EXPECT_EQ(senderId("a"), 0xe40c292cu);
  EXPECT_EQ(senderId("foobar"), 0xbf9cf968u);
  static_assert(senderId("/pilot/monitor") != senderId("/copilot/monitor"));
  EXPECT_NE(senderId("/pilot/monitor"), senderId("/pilot/monitor_debug"));
}

TEST(SenderIdentity, PlainNodeAcceptedOnlyWithItsOwnHash) {
  const SenderIdentity id("/pilot/monitor", "/pilot/hardware");
  EXPECT_TRUE(id.accepts("/pilot/monitor", senderId("/pilot/monitor")));
  // A node that is the right process but says it is someone else, or says nothing (hash 0).
  EXPECT_FALSE(id.accepts("/pilot/monitor", senderId("/pilot/other")));
  EXPECT_FALSE(id.accepts("/pilot/monitor", 0u));
  // Another process claiming the monitor's name: rostopic pub, a second monitor node.
  EXPECT_FALSE(id.accepts("/rostopic_123", senderId("/pilot/monitor")));
  EXPECT_FALSE(id.accepts("/pilot/monitor_debug", senderId("/pilot/monitor_debug")));
}

TEST(SenderIdentity, NodeletInTheReceiversManagerTellsTheNodeletsApart) {
  // Hardware, controller and monitor nodelets in /pilot/manager: ROS names the manager as the publisher of all.
  const SenderIdentity id("/pilot/monitor", "/pilot/manager");
  EXPECT_TRUE(id.accepts("/pilot/manager", senderId("/pilot/monitor")));
  EXPECT_FALSE(id.accepts("/pilot/manager", senderId("/pilot/monitor_debug")));  // a second monitor nodelet
  EXPECT_FALSE(id.accepts("/pilot/manager", senderId("/pilot/controller")));
  // The same nodelet name in another manager is another process: refused.
  EXPECT_FALSE(id.accepts("/copilot/manager", senderId("/pilot/monitor")));
}

TEST(SenderIdentity, EmptyAllowedNameAcceptsAnyone) {
  const SenderIdentity id("", "/pilot/hardware");
  EXPECT_TRUE(id.open());
  EXPECT_TRUE(id.accepts("/anyone", 0u));
}

}  // namespace
}  // namespace active_yoke
