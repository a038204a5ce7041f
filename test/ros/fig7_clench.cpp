// Test 8: Fig. 7 of the paper. With the PD inner loop and Ja = 0.1 kg.m^2 the loop is stable under the relaxed
// grip but goes unstable when the pilot clenches (2.0 s); the monitor must trip (instability detector, or a
// current trip) and zero the torque BEFORE the simulated motor current has exceeded its peak limit (12 A) for
// longer than peak_tolerance_time (0.02 s, 20 samples) - the event the drive hardware could not survive.
#include "suite_fixture.h"

#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

TEST(Fig7, ClenchIsCaughtBeforeThePeakCurrentLimit) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyState> safety(nh, "/pilot/safety/state");
  LockstepGate gate(nh, [&] { return hw.connected() && safety.connected(); });

  const std::uint64_t k_clench = 2000, k_limit = 6000;
  auto first_trip = [&]() -> SafetyState::ConstPtr {
    for (const auto& s : safety.snapshot())
      if (s->tripped) return s;
    return nullptr;
  };
  ASSERT_TRUE(waitUntil([&] { return first_trip() || (hw.last() && hw.last()->cycle >= k_limit); },
                        simBudget(6.0))) << "the simulation stalled";
  const auto trip = first_trip();
  ASSERT_TRUE(trip) << "no trip within 4 s after the clench (PD, Ja = 0.1): the instability went unnoticed";
  ASSERT_TRUE(waitCycle(hw, trip->cycle + 50, simBudget(0.1)));
  EXPECT_TRUE(trip->reason == SafetyState::REASON_INSTABILITY || trip->reason == SafetyState::REASON_PEAK_CURRENT ||
              trip->reason == SafetyState::REASON_I2T) << "reason " << int(trip->reason) << ": " << trip->detail;
  EXPECT_GE(trip->cycle, k_clench) << "tripped before the clench, under the relaxed grip: " << trip->detail;

  const auto s = byCycle(hw.snapshot());
  // Oracle on the recorded current: the first sample at which |i| > 12 A has lasted more than 20 samples.
  std::uint64_t run = 0, k_overlimit = 0;
  for (const auto& kv : s) {
    run = std::fabs(kv.second->motor_current) > 12.0 ? run + 1 : 0;
    if (run > 20 && !k_overlimit) k_overlimit = kv.first;
  }
  if (k_overlimit) {
    EXPECT_LT(trip->cycle, k_overlimit) << "the current exceeded its peak limit too long first";
  }
  for (std::uint64_t k = trip->cycle + 2; k <= trip->cycle + 50; ++k) {
    ASSERT_TRUE(s.count(k)) << k;
    EXPECT_EQ(s.at(k)->torque_applied, 0.0) << "torque after the trip at cycle " << k;
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("fig7_clench_test")
