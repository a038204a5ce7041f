// Issue 9, monitor killed: no torque without a live monitor, whatever else speaks for it. See safety_chain.test.
#include "suite_fixture.h"

#include <std_srvs/SetBool.h>

#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;


TEST(SafetyChain, MonitorKilledMeansZeroTorqueWithinTheVerdictTimeout) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyVerdict> verdicts(nh, "/pilot/safety/verdict");
  LockstepGate gate(nh, [&] { return hw.connected() && verdicts.connected(); });

  ASSERT_TRUE(waitCycle(hw, 1000, simBudget(1.0)));
  {
    const auto before = hw.last();
    EXPECT_EQ(before->drive_state, YokeState::DRIVE_ENABLED);
    EXPECT_GT(std::fabs(before->torque_applied), 0.5) << "no torque to cut: the test would prove nothing";
    EXPECT_GE(before->verdict_cycle + 2, before->cycle) << "the hardware steps ahead of its monitor";
  }
  // A second "not tripped" voice on the verdict topic, as a debugging monitor would be.
  ros::Publisher fake = nh.advertise<SafetyVerdict>("/pilot/safety/verdict", 100);
  std::string why;
  ASSERT_TRUE(killNode("/pilot/monitor", "rostest: monitor killed on purpose", why)) << why;
  ros::Timer lie = nh.createTimer(ros::Duration(0.001), [&](const ros::TimerEvent&) {
    SafetyVerdict v;
    v.cycle = hw.last() ? hw.last()->cycle : 0;
    v.samples_judged = 1000000;
    v.tripped = false;
    fake.publish(v);
  });

  std::uint64_t last_real = 0;
  ASSERT_TRUE(waitUntil([&] {
    last_real = 0;
    for (const auto& v : verdicts.snapshot())
      if (v->samples_judged < 1000000) last_real = std::max<std::uint64_t>(last_real, v->cycle);
    return hw.last()->cycle >= last_real + 60;
  }, 120.0)) << "the hardware stopped advancing after the monitor died";
  const auto states = byCycle(hw.snapshot());
  const std::uint64_t bound = last_real + 20 + 2;  // verdict_timeout = 20 cycles, + the cycle it is applied in
  for (std::uint64_t k = bound; k <= last_real + 60; ++k) {
    ASSERT_TRUE(states.count(k)) << "hw/state " << k << " missing";
    EXPECT_EQ(states.at(k)->torque_applied, 0.0) << "torque " << k - last_real << " cycles after the last verdict";
    EXPECT_NE(states.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
    EXPECT_TRUE(states.at(k)->fault_bits & YokeState::FAULT_VERDICT_STALE) << k;
    EXPECT_EQ(states.at(k)->verdict_cycle, last_real) << "a fake verdict was taken at " << k;
  }
  // Not a moment too early either: within the bound the monitor's last verdict still counts.
  EXPECT_EQ(states.at(last_real + 10)->drive_state, YokeState::DRIVE_ENABLED);

  std_srvs::SetBool enable;
  enable.request.data = true;
  ASSERT_TRUE(ros::service::call("/pilot/hw/enable", enable));
  EXPECT_FALSE(enable.response.success) << enable.response.message;
  EXPECT_NE(enable.response.message.find("verdict"), std::string::npos) << enable.response.message;
}

ACTIVE_YOKE_ROSTEST_MAIN("safety_chain_test")
