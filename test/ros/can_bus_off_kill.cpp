// Issue 10: bus-off -> zero torque and the drive disabled, with no automatic re-enable once the bus is back;
// the hardware node killed -> the drive quick-stops by itself within its heartbeat consumer time (0x1016,
// 0x6007 = quick stop), seen on the bus.
#include "suite_fixture.h"

#include <signal.h>

#include "active_yoke/YokeState.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"
#include "can_spy.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

TEST(CanBusOffKill, BusOffWithoutAutomaticReenableThenTheDriveStopsItselfWhenTheHardwareNodeIsKilled) {
  ros::NodeHandle nh;
  Recorder<YokeState> busoff(nh, "/busoff/hw/state");
  Recorder<YokeState> killed(nh, "/killed/hw/state");
  CanSpy spy("unix:/tmp/active_yoke_rt_killed.can");
  LockstepGate gate(nh, [&] { return busoff.connected() && killed.connected(); });
  const std::uint64_t k_end = 3000;
  ASSERT_TRUE(waitCycle(busoff, k_end, simBudget(3.0)));
  ASSERT_TRUE(waitCycle(killed, k_end, 60.0));

  // Bus-off at t = 1.5 s: FAULT_DRIVE from its cycle, never before; zero torque and the drive disabled at
  // once; the bus back at 2.0 s, yet the drive stays disabled (auto_enable enabled it at start only).
  const auto b = byCycle(busoff.snapshot());
  ASSERT_TRUE(b.count(1400) && b.count(k_end)) << "hw/state samples missing";
  EXPECT_EQ(b.at(1400)->drive_state, YokeState::DRIVE_ENABLED) << "the drive must run before the bus-off";
  std::uint64_t k_fault = 0;
  for (const auto& [k, s] : b) {
    if (k < 1500) {
      ASSERT_EQ(s->fault_bits & YokeState::FAULT_DRIVE, 0u) << k;
    }
    if (!k_fault && (s->fault_bits & YokeState::FAULT_DRIVE)) k_fault = k;
  }
  ASSERT_GT(k_fault, 0u) << "no FAULT_DRIVE after the bus-off";
  EXPECT_LE(k_fault, 1502u);
  for (std::uint64_t k = k_fault + 3; k <= k_end; ++k) {
    ASSERT_TRUE(b.count(k)) << "hw/state " << k << " missing";
    ASSERT_EQ(b.at(k)->torque_applied, 0.0) << "torque at cycle " << k;
    ASSERT_NE(b.at(k)->drive_state, YokeState::DRIVE_ENABLED) << "re-enabled by itself at cycle " << k;
  }
  EXPECT_EQ(b.at(1900)->fault_bits & YokeState::FAULT_DRIVE, YokeState::FAULT_DRIVE) << "bus-off latched until restart";

  // Kill the killed yoke's hardware node (SIGKILL: no normal stop, its heartbeat thread dies with it).
  const auto before = spy.snapshot();
  ASSERT_FALSE(before.empty());
  std::uint16_t last_sw = 0;
  for (const auto& x : before)
    if (can::frameId(x.f) == can::tpdoCobId(1, 1) && x.f.len == 8) last_sw = x.f.data[0] | (x.f.data[1] << 8);
  ASSERT_EQ(can::driveStateFromStatusword(last_sw), can::DriveState::kOperationEnabled)
      << "the drive must run before the kill; statusword 0x" << std::hex << last_sw;
  std::string why;
  const int pid = nodePid("/killed/hardware", why);
  ASSERT_GT(pid, 0) << why;
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const double t_kill = monotonicNow();
  auto emcyAt = [&](double& t) {
    for (const auto& x : spy.snapshot()) {
      can::EmcyMessage m;
      if (x.t > t_kill && can::decodeEmcy(x.f, m) && m.node_id == 1 && m.error_code == 0x8130) {
        t = x.t;
        return true;
      }
    }
    return false;
  };
  double t_emcy = 0.0;
  ASSERT_TRUE(waitUntil([&] { return emcyAt(t_emcy); }, 10.0)) << "no EMCY 0x8130 (heartbeat error) from the drive";
  const auto frames = spy.snapshot();
  double t_last_hb = 0.0;
  bool disabled_by_master = false;
  for (const auto& x : frames) {
    if (x.t >= t_emcy) break;
    if (can::frameId(x.f) == can::heartbeatCobId(127)) t_last_hb = x.t;
    if (x.t > t_kill - 1.0 && can::frameId(x.f) == can::kNmtCobId) disabled_by_master = true;
  }
  ASSERT_GT(t_last_hb, 0.0);
  EXPECT_FALSE(disabled_by_master) << "an NMT command came from the master: that is its normal stop, not a kill";
  const double reaction = t_emcy - t_last_hb;
  std::printf("can_bus_off_kill: the drive reacted %.3f s after the master's last heartbeat (0x1016: 0.500 s)\n",
              reaction);
  EXPECT_GE(reaction, 0.5 - 0.005) << "before the consumer time";
  EXPECT_LE(reaction, 0.5 + 0.1) << "the consumer time plus the virtual drive's polling on a loaded host";
  const auto sw = spy.upload(1, 0x6041, 0);
  ASSERT_TRUE(sw.has_value()) << "no SDO answer from the drive for 0x6041";
  EXPECT_EQ(can::driveStateFromStatusword(static_cast<std::uint16_t>(*sw)), can::DriveState::kQuickStopActive)
      << "statusword 0x" << std::hex << *sw;
  const auto torque = spy.upload(1, 0x6077, 0);
  ASSERT_TRUE(torque.has_value());
  EXPECT_EQ(*torque, 0u) << "0x6077 torque actual after the quick stop";
}

ACTIVE_YOKE_ROSTEST_MAIN("can_bus_off_kill_test")
