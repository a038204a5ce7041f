// Issue 19: the hardware's command filter follows the holder of the drive's commands. HardwareGuard takes the
// command answering state k only from the holder that state k named (YokeState.command_holder): the owner's
// while it holds them, the stand-in's (~handover_publisher) while it does; the other party's command is refused
// and counted, never applied, and never flagged as an intruder's; a stranger stays an intruder. No ROS master:
// the guard is fed MessageEvents as roscpp would deliver them (publisher name in the connection header).
#include <map>
#include <memory>
#include <string>

#include <boost/make_shared.hpp>
#include <gtest/gtest.h>
#include <ros/message_event.h>

#include "active_yoke/YokeState.h"
#include "active_yoke/ros/hardware_guard.h"

using namespace active_yoke;

namespace {

const std::string kProcess = "/yokes_manager";  // the hardware's own process (nodelets in one manager)
const std::string kOwner = "/pilot/controller", kStandIn = "/pilot/identify";

ros::MessageEvent<const MotorCommand> command(const std::string& publisher, const std::string& sender,
                                              std::uint64_t cycle, double torque) {
  auto m = boost::make_shared<MotorCommand>();
  m->cycle = cycle;
  m->torque = torque;
  m->sender = senderId(sender);
  auto header = boost::make_shared<std::map<std::string, std::string>>();
  (*header)["callerid"] = publisher;
  return ros::MessageEvent<const MotorCommand>(m, header, ros::Time());
}

HardwareGuard makeGuard(bool with_stand_in) {
  CommandGuardConfig c;
  c.hard_torque_clamp = 25.0;
  c.watchdog_cycles = 5;
  return HardwareGuard(c, SenderIdentity(kOwner, kProcess),
                       SenderIdentity(with_stand_in ? kStandIn : "", kProcess));
}

}  // namespace

TEST(HardwareGuardHolder, TheOwnersCommandsCountUntilAStateNamesTheStandIn) {
  HardwareGuard g = makeGuard(true);
  g.arm(0);
  g.setProduced(0, YokeState::COMMANDS_OWNER);
  // The stand-in (a plain node) before the hand-over: refused, counted as the other party, no fault bit.
  EXPECT_FALSE(g.onCommand(command(kStandIn, kStandIn, 0, 5.0)));
  EXPECT_EQ(g.notHolderCount(), 1u);
  EXPECT_EQ(g.unauthorizedCount(), 0u);
  EXPECT_EQ(g.lastStandInCommandNs(), 0);
  EXPECT_TRUE(g.onCommand(command(kProcess, kOwner, 0, 1.5)));  // the controller, in the hardware's manager
  GuardOutput out = g.step(0, true);
  EXPECT_DOUBLE_EQ(out.torque, 1.5);
  EXPECT_EQ(out.fault_bits & fault::kUnauthorizedCommand, 0u);

  // State 1 names the stand-in: only its command answers state 1.
  g.setProduced(1, YokeState::COMMANDS_STAND_IN);
  EXPECT_FALSE(g.onCommand(command(kProcess, kOwner, 1, -7.0)));
  EXPECT_EQ(g.notHolderCount(), 1u + 1u);
  EXPECT_EQ(g.latestCommandCycle(), 0) << "the owner's refused command must not answer state 1";
  EXPECT_TRUE(g.onCommand(command(kStandIn, kStandIn, 1, 2.5)));
  EXPECT_GT(g.lastStandInCommandNs(), 0);
  EXPECT_EQ(g.latestCommandCycle(), 1);
  out = g.step(1, true);
  EXPECT_DOUBLE_EQ(out.torque, 2.5);
  EXPECT_EQ(out.fault_bits & fault::kUnauthorizedCommand, 0u);
  EXPECT_EQ(g.unauthorizedCount(), 0u);
}

TEST(HardwareGuardHolder, EachCommandIsJudgedByTheHolderOfTheStateItAnswers) {
  HardwareGuard g = makeGuard(true);
  g.arm(0);
  g.setProduced(10, YokeState::COMMANDS_STAND_IN);
  g.setProduced(11, YokeState::COMMANDS_OWNER);  // handed back between state 10 and state 11
  // A late command of the stand-in for its own state 10 still answers it; the owner cannot answer state 10.
  EXPECT_FALSE(g.onCommand(command(kProcess, kOwner, 10, 3.0)));
  EXPECT_TRUE(g.onCommand(command(kStandIn, kStandIn, 10, 0.0)));
  EXPECT_EQ(g.latestCommandCycle(), 10);
  // State 11 is the owner's: the stand-in's answer to it is refused.
  EXPECT_FALSE(g.onCommand(command(kStandIn, kStandIn, 11, 4.0)));
  EXPECT_EQ(g.latestCommandCycle(), 10);
  EXPECT_TRUE(g.onCommand(command(kProcess, kOwner, 11, 0.5)));
  EXPECT_EQ(g.latestCommandCycle(), 11);
  EXPECT_DOUBLE_EQ(g.step(11, true).torque, 0.5);
  EXPECT_EQ(g.notHolderCount(), 2u);
}

TEST(HardwareGuardHolder, AStrangerIsAnIntruderWhoeverHoldsTheCommands) {
  HardwareGuard g = makeGuard(true);
  g.arm(0);
  g.setProduced(0, YokeState::COMMANDS_STAND_IN);
  // Another node, and a nodelet in the hardware's manager that is neither of the two.
  EXPECT_FALSE(g.onCommand(command("/rostopic_123", "/rostopic_123", 0, 9.0)));
  EXPECT_FALSE(g.onCommand(command(kProcess, "/pilot/other_nodelet", 0, 9.0)));
  // The stand-in's name but from the manager's process: it is a plain node, so not it.
  EXPECT_FALSE(g.onCommand(command("/somewhere_else", kStandIn, 0, 9.0)));
  EXPECT_EQ(g.unauthorizedCount(), 3u);
  EXPECT_EQ(g.notHolderCount(), 0u);
  const GuardOutput out = g.step(0, true);
  EXPECT_DOUBLE_EQ(out.torque, 0.0);
  EXPECT_NE(out.fault_bits & fault::kUnauthorizedCommand, 0u);
}

TEST(HardwareGuardHolder, WithoutAStandInItsCommandsAreAnIntrudersEvenOnAStateThatNamesIt) {
  HardwareGuard g = makeGuard(false);
  g.arm(0);
  g.setProduced(0, YokeState::COMMANDS_STAND_IN);  // cannot happen without a stand-in; the guard ignores it
  EXPECT_FALSE(g.onCommand(command(kStandIn, kStandIn, 0, 5.0)));
  EXPECT_EQ(g.unauthorizedCount(), 1u);
  EXPECT_TRUE(g.onCommand(command(kProcess, kOwner, 0, 1.0)));
  EXPECT_DOUBLE_EQ(g.step(0, true).torque, 1.0);
}
