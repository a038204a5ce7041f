// Issue 18 item 1: the master's heartbeat proves that the loop runs, not only the process. A virtual CiA 402
// drive in operation enabled at a nonzero torque, a "loop" that beats the watchdog and commands the drive each
// millisecond, and a heartbeat thread that keeps polling the watchdog while the loop stops advancing for
// 0.5 s. Explicit time, in-memory bus: deterministic. The torque is measured at the drive (appliedTorque()).
#include <gtest/gtest.h>

#include <deque>
#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/can_hardware/loop_watchdog.h"

namespace active_yoke {
namespace {

using namespace can;

struct Queue : FrameSink {
  std::deque<CanFrame> frames;
  std::vector<std::string> log;
  bool send(const CanFrame& f) override {
    frames.push_back(f);
    log.push_back(toCandump(f));
    return true;
  }
};

// The drive, the loop (SYNC + RPDO per cycle) and the watchdog's poll every `poll_period`.
struct Bench {
  explicit Bench(double stall_timeout, std::uint16_t rpdo_timer_ms)
      : watchdog(LoopWatchdogConfig{0x7F, 0.05, 1, stall_timeout}) {
    drive.od().set(0x6060, 0, kModeCyclicSynchronousTorque);
    drive.od().set(0x6007, 0, abort_connection::kQuickStop);
    drive.od().set(0x1016, 1, (0x7Fu << 16) | 300u);
    drive.od().set(0x1400, 5, rpdo_timer_ms);
    drive.powerOn(now, to_master);
    drive.onFrame(nmtFrame(NmtCommand::kStart, 1), now, to_master);
    supervisor.requestEnable();
  }
  void deliver() {
    while (!to_drive.frames.empty()) {
      const CanFrame f = to_drive.frames.front();
      to_drive.frames.pop_front();
      drive.onFrame(f, now, to_master);
    }
    while (!to_master.frames.empty()) {
      const CanFrame f = to_master.frames.front();
      to_master.frames.pop_front();
      EmcyMessage m;
      if (decodeEmcy(f, m)) emcy.push_back(m);
      std::uint8_t node;
      NmtState st;
      (void)node;
      (void)st;
    }
  }
  // One millisecond. `loop_runs`: the loop does its cycle (SYNC, RPDO, beat); the heartbeat thread always polls.
  void tick(bool loop_runs, std::int16_t torque) {
    if (loop_runs) {
      to_drive.send(makeFrame(kSyncCobId, {}));
      deliver();
      const std::uint16_t cw = supervisor.update(drive.statusword(), static_cast<std::int8_t>(drive.od().get(0x6061)));
      std::uint8_t d[4];
      putU16(d, cw);
      putU16(d + 2, static_cast<std::uint16_t>(supervisor.torqueActive() ? torque : 0));
      to_drive.send(makeFrame(rpdoCobId(1, 1), d, 4));
      watchdog.beat();
      watchdog.arm();
    }
    for (int i = 0; i < 5; ++i) {  // the heartbeat thread polls every 0.2 ms here
      now += 0.0002;
      const std::size_t before = to_drive.log.size();
      watchdog.poll(now, to_drive);
      for (std::size_t k = before; k < to_drive.log.size(); ++k) {
        if (to_drive.log[k] == "77F#05") ++heartbeats;
        if (to_drive.log[k] == "601#2B40600000000000") ++sdo_disables;
      }
      deliver();
      drive.poll(now, to_master);
      deliver();
    }
  }
  double now = 0.0;
  Queue to_drive, to_master;
  VirtualCanDrive drive;
  Cia402Supervisor supervisor;
  LoopWatchdog watchdog;
  std::vector<EmcyMessage> emcy;
  int heartbeats = 0, sdo_disables = 0;
};

// Runs the loop until the drive applies `torque`, then stops the loop for 0.5 s; returns the time [s] from
// the loop's last cycle to the drive's applied torque reaching zero (-1: never within the 0.5 s).
double stallAndMeasure(Bench& b, std::int16_t torque) {
  for (int i = 0; i < 100; ++i) b.tick(true, torque);
  EXPECT_EQ(b.drive.state(), DriveState::kOperationEnabled);
  EXPECT_EQ(b.drive.appliedTorque(), torque);
  const double t_last = b.now;
  for (int i = 0; i < 500; ++i) {
    b.tick(false, torque);
    if (b.drive.appliedTorque() == 0) return b.now - t_last;
  }
  return -1.0;
}

TEST(LoopWatchdog, WithoutItAStalledLoopLeavesTheDrivePushingWhileTheProcessLives) {
  // The hole of issue 18 item 1: heartbeat not tied to the loop, no RPDO deadline at the drive.
  Bench b(0.0, 0);
  EXPECT_LT(stallAndMeasure(b, 300), 0.0);
  EXPECT_EQ(b.drive.appliedTorque(), 300);
  EXPECT_GT(b.heartbeats, 10) << "the heartbeat thread kept the drive's consumer happy";
}

TEST(LoopWatchdog, StalledLoopSilencesTheHeartbeatAndDisablesTheDriveBySdo) {
  Bench b(0.02, 0);  // the watchdog alone (no RPDO deadline at the drive)
  const double dt = stallAndMeasure(b, 300);
  ASSERT_GT(dt, 0.0) << "the drive's torque never went to zero";
  // Bound: the stall timeout, plus one poll period of the heartbeat thread, plus the SDO's transit (0 here).
  EXPECT_GT(dt, 0.02);
  EXPECT_LE(dt, 0.02 + 0.0002 + 1e-9);
  EXPECT_EQ(b.drive.state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(b.watchdog.trips(), 1u);
  EXPECT_TRUE(b.watchdog.stalled());
  // During the stall: no heartbeat, and the SDO repeated once per heartbeat period.
  const int hb_at_stall = b.heartbeats;
  for (int i = 0; i < 400; ++i) b.tick(false, 300);
  EXPECT_EQ(b.heartbeats, hb_at_stall);
  EXPECT_GE(b.sdo_disables, 8);
  EXPECT_LE(b.sdo_disables, 10);
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  // The loop resumes: the heartbeat comes back; the drive is not re-enabled by the watchdog.
  for (int i = 0; i < 100; ++i) b.tick(true, 300);
  EXPECT_GT(b.heartbeats, hb_at_stall);
  EXPECT_FALSE(b.watchdog.stalled());
  EXPECT_EQ(b.watchdog.trips(), 1u);
}

TEST(LoopWatchdog, TheDrivesOwnRpdoDeadlineTakesTheTorqueOffEvenWithAHealthyHeartbeat) {
  Bench b(0.0, 20);  // no watchdog: the drive's event timer 0x1400:05 = 20 ms alone
  const double dt = stallAndMeasure(b, 300);
  ASSERT_GT(dt, 0.0);
  // The last RPDO was received in the loop's last tick, up to 1 ms before t_last; poll every 0.2 ms.
  EXPECT_GT(dt, 0.02 - 0.001);
  EXPECT_LE(dt, 0.02 + 0.0002 + 1e-9);
  ASSERT_FALSE(b.emcy.empty());
  EXPECT_EQ(b.emcy.back().error_code, 0x8250);  // RPDO timeout
  EXPECT_EQ(b.drive.rpdoTimeouts(), 1u);
  EXPECT_EQ(b.drive.state(), DriveState::kQuickStopActive);  // 0x6007 = 3; no SYNC comes to end it
  EXPECT_EQ(b.drive.masterHeartbeatLosses(), 0u);
}

TEST(LoopWatchdog, NotArmedBeforeTheFirstCycleAndRefusesABadTimeout) {
  LoopWatchdog w(LoopWatchdogConfig{0x7F, 0.05, 1, 0.02});
  Queue q;
  for (int i = 0; i < 100; ++i) w.poll(0.01 * i, q);  // start-up: 1 s without a loop cycle
  EXPECT_EQ(w.trips(), 0u);
  EXPECT_EQ(q.log.size(), 20u);  // a heartbeat every 50 ms
  w.arm();
  w.poll(1.0, q);
  w.poll(1.015, q);
  EXPECT_EQ(w.trips(), 0u);
  w.poll(1.021, q);
  EXPECT_EQ(w.trips(), 1u);
  EXPECT_EQ(q.log.back(), "601#2B40600000000000");
  EXPECT_THROW(LoopWatchdog(LoopWatchdogConfig{0x7F, 0.05, 1, -1.0}), std::invalid_argument);
  EXPECT_THROW(LoopWatchdog(LoopWatchdogConfig{0x7F, 0.05, 0, 0.02}), std::invalid_argument);
  EXPECT_THROW(LoopWatchdog(LoopWatchdogConfig{0x7F, 0.0, 1, 0.02}), std::invalid_argument);
}

}  // namespace
}  // namespace active_yoke
