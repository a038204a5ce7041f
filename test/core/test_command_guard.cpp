// CommandGuard: the hardware-side clamp, NaN/Inf rejection and watchdog, checked cycle by cycle against the
// rules stated in command_guard.h (not against values printed by the implementation).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "active_yoke/core/safety/command_guard.h"

namespace active_yoke {
namespace {

CommandGuardConfig config(double clamp = 10.0, int watchdog = 3) {
  CommandGuardConfig c;
  c.hard_torque_clamp = clamp;
  c.watchdog_cycles = watchdog;
  return c;
}

CommandSample sample(double torque, std::uint64_t cycle) {
  CommandSample s;
  EXPECT_EQ(CommandGuard::screen(torque, cycle, s), 0u);
  return s;
}

TEST(CommandGuard, RejectsBadConfiguration) {
  EXPECT_THROW(CommandGuard(config(0.0)), std::invalid_argument);
  EXPECT_THROW(CommandGuard(config(-1.0)), std::invalid_argument);
  EXPECT_THROW(CommandGuard(config(std::numeric_limits<double>::infinity())), std::invalid_argument);
  EXPECT_THROW(CommandGuard(config(10.0, 0)), std::invalid_argument);
  try {
    CommandGuard g(config(10.0, 0));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("watchdog_cycles = 0"), std::string::npos) << e.what();
  }
}

TEST(CommandGuard, PassesCommandsInsideTheClamp) {
  CommandGuard g(config());
  const GuardOutput out = g.apply(4, sample(-9.5, 4), true, 0);
  EXPECT_DOUBLE_EQ(out.torque, -9.5);
  EXPECT_EQ(out.fault_bits, 0u);
}

TEST(CommandGuard, ClampsBothSignsAndFlags) {
  CommandGuard g(config(10.0));
  GuardOutput out = g.apply(1, sample(37.0, 1), true, 0);
  EXPECT_DOUBLE_EQ(out.torque, 10.0);
  EXPECT_EQ(out.fault_bits, fault::kTorqueClamped);
  out = g.apply(2, sample(-1e9, 2), true, 0);
  EXPECT_DOUBLE_EQ(out.torque, -10.0);
  EXPECT_EQ(out.fault_bits, fault::kTorqueClamped);
  EXPECT_EQ(g.clampedCycles(), 2u);
}

TEST(CommandGuard, NonFiniteBecomesZeroTorqueNotHeldCommand) {
  CommandGuard g(config());
  EXPECT_DOUBLE_EQ(g.apply(0, sample(5.0, 0), true, 0).torque, 5.0);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    CommandSample s;
    const std::uint32_t bits = CommandGuard::screen(bad, 1, s);
    EXPECT_EQ(bits, fault::kNonfiniteCommand);
    EXPECT_TRUE(std::isfinite(s.torque));
    const GuardOutput out = g.apply(1, s, true, bits);
    EXPECT_DOUBLE_EQ(out.torque, 0.0);
    EXPECT_EQ(out.fault_bits, fault::kNonfiniteCommand);
  }
}

TEST(CommandGuard, HoldsTheLastCommandUntilTheWatchdogAge) {
  const int watchdog = 3;
  CommandGuard g(config(10.0, watchdog));
  const CommandSample last = sample(2.0, 10);
  // Ages 0, 1, 2 hold the command; age 3 = watchdog_cycles and beyond give zero + timeout.
  for (std::uint64_t k = 10; k < 10 + watchdog; ++k) {
    const GuardOutput out = g.apply(k, last, true, 0);
    EXPECT_DOUBLE_EQ(out.torque, 2.0) << "cycle " << k;
    EXPECT_EQ(out.fault_bits, 0u) << "cycle " << k;
  }
  for (std::uint64_t k = 10 + watchdog; k < 20; ++k) {
    const GuardOutput out = g.apply(k, last, true, 0);
    EXPECT_DOUBLE_EQ(out.torque, 0.0) << "cycle " << k;
    EXPECT_EQ(out.fault_bits, fault::kCommandTimeout) << "cycle " << k;
  }
  EXPECT_EQ(g.timeoutCycles(), static_cast<std::uint64_t>(20 - 10 - watchdog));
  // A fresh command recovers immediately.
  EXPECT_DOUBLE_EQ(g.apply(20, sample(-1.0, 20), true, 0).torque, -1.0);
}

TEST(CommandGuard, NoCommandYetGivesZeroThenTimeoutAfterTheGracePeriod) {
  CommandGuard g(config(10.0, 2));
  g.arm(100);
  const CommandSample none;
  GuardOutput out = g.apply(100, none, true, 0);
  EXPECT_DOUBLE_EQ(out.torque, 0.0);
  EXPECT_EQ(out.fault_bits, 0u);
  out = g.apply(101, none, true, 0);
  EXPECT_EQ(out.fault_bits, 0u);
  out = g.apply(102, none, true, 0);
  EXPECT_EQ(out.fault_bits, fault::kCommandTimeout);
}

TEST(CommandGuard, CommandsFromBeforeArmingOrFromTheFutureAreNotApplied) {
  CommandGuard g(config(10.0, 5));
  g.arm(50);
  EXPECT_DOUBLE_EQ(g.apply(50, sample(3.0, 49), true, 0).torque, 0.0);  // answers a pre-enable sample
  EXPECT_DOUBLE_EQ(g.apply(51, sample(3.0, 60), true, 0).torque, 0.0);  // cycle not reached yet
  EXPECT_DOUBLE_EQ(g.apply(52, sample(3.0, 52), true, 0).torque, 3.0);
}

TEST(CommandGuard, DisabledDriveGivesZeroAndKeepsReceptionFaults) {
  CommandGuard g(config());
  const GuardOutput out = g.apply(7, sample(4.0, 7), false, fault::kUnauthorizedCommand);
  EXPECT_DOUBLE_EQ(out.torque, 0.0);
  EXPECT_EQ(out.fault_bits, fault::kUnauthorizedCommand);
  EXPECT_EQ(g.timeoutCycles(), 0u);
}

}  // namespace
}  // namespace active_yoke

namespace active_yoke {
namespace {

TEST(CommandGuardOrder, TheNewestCycleWinsAndALateOlderCommandIsDropped) {
  EXPECT_TRUE(CommandGuard::supersedes(0, -1, 0));   // the first command
  EXPECT_TRUE(CommandGuard::supersedes(7, 7, 7));    // the same cycle again (lockstep re-sends a state's answer)
  EXPECT_TRUE(CommandGuard::supersedes(8, 7, 8));
  EXPECT_FALSE(CommandGuard::supersedes(6, 7, 8));   // delivered after cycle 7's: dropped
  EXPECT_FALSE(CommandGuard::supersedes(0, 1000000, 1000000));
}

// Issue 18 (minor): one command for a cycle not yet produced (a controller of an earlier run, a corrupted
// cycle) was taken as the newest and silenced every later, real command. Seen failing (the two-argument rule
// took it). Now it is refused and the real ones keep coming in.
TEST(CommandGuardOrder, ACommandForACycleNotYetProducedIsRefusedAndSilencesNothing) {
  std::int64_t newest = 10;
  EXPECT_FALSE(CommandGuard::supersedes(1000000, newest, 11));
  EXPECT_TRUE(CommandGuard::supersedes(11, newest, 11));  // the real answer to state 11 is still taken
  newest = 11;
  EXPECT_FALSE(CommandGuard::supersedes(12, newest, 11));  // one cycle ahead of the hardware: not yet asked for
  EXPECT_TRUE(CommandGuard::supersedes(12, newest, 12));
}

}  // namespace
}  // namespace active_yoke

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
