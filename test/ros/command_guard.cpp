// Test 6: a NaN/Inf command never reaches the plant, and a command from an unauthorized publisher is ignored and
// reported. For /nan the test node is the controller: 0.1 N.m every cycle, NaN at cycles 500-502, +Inf at 700,
// -Inf at 701. The command answering state k acts from k + 1 (command_delay 1), and state k + 1 reports it as
// torque_applied, so: state k + 1 of a bad command must show torque_applied == 0 and FAULT_NONFINITE_COMMAND,
// every other state 0.1 N.m, and the plant's angle stays finite throughout.
#include "suite_fixture.h"

#include <limits>
#include <set>

#include "active_yoke/MotorCommand.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

TEST(CommandGuard, NonFiniteRejectedAndUnauthorizedIgnored) {
  ros::NodeHandle nh;
  const double inf = std::numeric_limits<double>::infinity();
  const std::map<std::uint64_t, double> bad = {{500, std::numeric_limits<double>::quiet_NaN()},
                                               {501, std::numeric_limits<double>::quiet_NaN()},
                                               {502, std::numeric_limits<double>::quiet_NaN()},
                                               {700, inf},
                                               {701, -inf}};
  const double good = 0.1;  // [N.m]
  const std::uint64_t k_end = 1000;

  ros::Publisher nan_cmd = nh.advertise<MotorCommand>("/nan/hw/command", 16);
  Recorder<YokeState> nan_hw(nh, "/nan/hw/state");
  ros::Subscriber answer = nh.subscribe<YokeState>("/nan/hw/state", 16, [&](const YokeState::ConstPtr& s) {
    MotorCommand c;
    c.header.stamp = s->header.stamp;
    c.cycle = s->cycle;
    c.torque = bad.count(s->cycle) ? bad.at(s->cycle) : good;
    c.sender = senderId(ros::this_node::getName());  // the test node is /nan's authorized controller
    nan_cmd.publish(c);
  }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());

  ros::Publisher intruder = nh.advertise<MotorCommand>("/pilot/hw/command", 16);
  Recorder<YokeState> pilot_hw(nh, "/pilot/hw/state");
  Recorder<SafetyState> pilot_safety(nh, "/pilot/safety/state");
  LockstepGate gate(nh, [&] {
    return nan_hw.connected() && pilot_hw.connected() && nan_cmd.getNumSubscribers() > 0 &&
           answer.getNumPublishers() > 0 && intruder.getNumSubscribers() > 0;
  });

  // Unauthorized commands while the simulation runs: 5 N.m for an old cycle (so the clock ignores them).
  ASSERT_TRUE(waitUntil([&] { return gate.open(); }, kStartTimeout));
  MotorCommand intrusion;
  intrusion.cycle = 0;
  intrusion.torque = 5.0;
  intrusion.sender = senderId("/pilot/controller");  // claims the controller's name from another process
  ASSERT_TRUE(waitUntil([&] {
    intruder.publish(intrusion);
    ros::WallDuration(0.02).sleep();
    return pilot_hw.last() && pilot_hw.last()->cycle >= k_end;
  }, simBudget(1.0)));
  ASSERT_TRUE(waitCycle(nan_hw, k_end, 30.0));

  const auto s = byCycle(nan_hw.snapshot());
  for (std::uint64_t k = 1; k <= k_end; ++k) {
    ASSERT_TRUE(s.count(k)) << "/nan/hw/state " << k << " missing";
    const auto& m = s.at(k);
    ASSERT_TRUE(std::isfinite(m->torque_applied) && std::isfinite(m->theta_y) && std::isfinite(m->omega_y)) << k;
    if (k < 10) continue;  // start-up: no command yet for the first samples
    if (bad.count(k - 1)) {
      EXPECT_EQ(m->torque_applied, 0.0) << "state " << k << " after a non-finite command";
      EXPECT_TRUE(m->fault_bits & YokeState::FAULT_NONFINITE_COMMAND) << "state " << k;
    } else {
      EXPECT_EQ(m->torque_applied, good) << "state " << k;
      EXPECT_FALSE(m->fault_bits & YokeState::FAULT_NONFINITE_COMMAND) << "state " << k;
    }
  }

  bool flagged = false;
  for (const auto& m : pilot_hw.snapshot()) {
    flagged = flagged || (m->fault_bits & YokeState::FAULT_UNAUTHORIZED_COMMAND);
    ASSERT_LT(std::fabs(m->torque_applied), 1.0) << "the intruder's 5 N.m reached the drive at cycle " << m->cycle;
  }
  EXPECT_TRUE(flagged) << "no FAULT_UNAUTHORIZED_COMMAND while an unauthorized node published hw/command";
  for (const auto& m : pilot_safety.snapshot()) EXPECT_FALSE(m->tripped) << m->detail;
}

ACTIVE_YOKE_ROSTEST_MAIN("command_guard_test")
