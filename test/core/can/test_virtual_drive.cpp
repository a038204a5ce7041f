// The master pieces against the CAN-level virtual drive, through an in-memory bus: start-up SDO
// configuration (expedited, segmented, the server's aborts, silence), NMT, the CiA 402 enabling sequence
// over PDOs paced by SYNC with the command acting one cycle later, the 0x6007 quick stop when the master's
// heartbeat stops, an injected drive fault with its EMCY and the single fault-reset edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/can/heartbeat.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/sdo_client.h"
#include "active_yoke/core/can/sync_cycle.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/can/virtual_sensor_module.h"
#include "active_yoke/core/can/cia401.h"

namespace active_yoke {
namespace can {
namespace {

// Frames written to one side, read by the other; like the hub, never back to the sender.
struct Queue : FrameSink {
  std::deque<CanFrame> frames;
  std::vector<std::string> log;
  bool send(const CanFrame& f) override {
    frames.push_back(f);
    log.push_back(toCandump(f));
    return true;
  }
};

struct Bench {
  Queue to_drive, to_master;
  VirtualCanDrive drive;
  SdoClient sdo{1, 0.05};
  HeartbeatConsumer drive_hb{1, 0.1};
  HeartbeatProducer master_hb{0x7F, 0.1};
  Cia402Supervisor supervisor;
  SyncCycle cycle{compilePdoSet({{"tpdo1", 0x181, {{"statusword", "uint16", 0, 1}, {"torque_actual", "int16", 2, 1}, {"position_actual", "int32", 4, 1}}},
                                 {"tpdo2", 0x281, {{"velocity_actual", "int32", 0, 1}, {"current_actual", "int16", 4, 1}, {"mode_display", "int8", 6, 1}}}}),
                  compilePdoSet({{"rpdo1", 0x201, {{"controlword", "uint16", 0, 1}, {"target_torque", "int16", 2, 1}}}})};
  std::vector<EmcyMessage> emcy;
  double now = 0.0;
  bool master_heartbeat = true;

  // Delivers everything in flight, both ways, until quiet.
  void settle() {
    for (int guard = 0; guard < 1000 && (!to_drive.frames.empty() || !to_master.frames.empty()); ++guard) {
      while (!to_drive.frames.empty()) {
        const CanFrame f = to_drive.frames.front();
        to_drive.frames.pop_front();
        drive.onFrame(f, now, to_master);
      }
      while (!to_master.frames.empty()) {
        const CanFrame f = to_master.frames.front();
        to_master.frames.pop_front();
        masterFrame(f);
      }
    }
  }
  void masterFrame(const CanFrame& f) {
    if (cycle.onFrame(f) != FrameUse::kNotPdo) return;
    if (sdo.onFrame(f, now, to_drive)) return;
    if (drive_hb.onFrame(f, now)) return;
    EmcyMessage m;
    if (decodeEmcy(f, m)) emcy.push_back(m);
  }
  // One 1 ms cycle: SYNC, TPDOs, supervisor, RPDO with `torque` [per mille].
  void cycleOnce(std::int16_t torque) {
    cycle.beginCycle(to_drive);
    settle();
    cycle.endReceive();
    const std::uint16_t cw = supervisor.update(static_cast<std::uint16_t>(cycle.values(0)[0]),
                                               static_cast<std::int8_t>(cycle.values(1)[2]));
    const double cmd[2] = {static_cast<double>(cw), supervisor.torqueActive() ? static_cast<double>(torque) : 0.0};
    cycle.sendRpdo(0, cmd, 2, to_drive);
    advance(0.001);
  }
  void advance(double dt) {
    now += dt;
    if (master_heartbeat) master_hb.poll(now, NmtState::kOperational, to_drive);
    drive.poll(now, to_master);
    sdo.poll(now, to_drive);
    drive_hb.poll(now);
    settle();
  }
  // Runs one SDO request to its end.
  SdoState finish() {
    settle();
    for (int i = 0; i < 200 && sdo.busy(); ++i) advance(0.001);
    return sdo.state();
  }
};

TEST(VirtualDrive, BootsAndIsConfiguredBySdo) {
  Bench b;
  b.drive.powerOn(0.0, b.to_master);
  b.settle();
  EXPECT_EQ(b.to_master.log.front(), "701#00");
  EXPECT_TRUE(b.drive_hb.takeBootUp());
  EXPECT_EQ(b.drive.nmtState(), NmtState::kPreOperational);

  ASSERT_TRUE(b.sdo.startUpload(0x1000, 0, b.now, b.to_drive));
  ASSERT_EQ(b.finish(), SdoState::kDone);
  EXPECT_EQ(b.sdo.valueU32(), 0x00060192u);
  ASSERT_TRUE(b.sdo.startUpload(0x1008, 0, b.now, b.to_drive));  // segmented
  ASSERT_EQ(b.finish(), SdoState::kDone);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.sdo.data()), b.sdo.size()), "active_yoke virtual CiA 402 drive");
  ASSERT_TRUE(b.sdo.startDownloadValue(0x6060, 0, 10, 1, b.now, b.to_drive));
  ASSERT_EQ(b.finish(), SdoState::kDone);
  EXPECT_NE(std::find(b.to_drive.log.begin(), b.to_drive.log.end(), "601#2F6060000A000000"), b.to_drive.log.end());
  EXPECT_NE(std::find(b.to_master.log.begin(), b.to_master.log.end(), "581#6060600000000000"), b.to_master.log.end());
  EXPECT_EQ(b.drive.od().get(0x6060), 10u);
  ASSERT_TRUE(b.sdo.startDownloadValue(0x1016, 1, (0x7Fu << 16) | 300u, 4, b.now, b.to_drive));
  ASSERT_EQ(b.finish(), SdoState::kDone);
  // A segmented download to a string object is rejected as read-only; a 2-byte write to a 1-byte object.
  const std::uint8_t name[6] = {'x', 'y', 'z', 'w', 'v', 'u'};
  ASSERT_TRUE(b.sdo.startDownload(0x1008, 0, name, 6, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kAborted);
  EXPECT_EQ(b.sdo.abortCode(), sdo_abort::kReadOnly);
  ASSERT_TRUE(b.sdo.startDownloadValue(0x6060, 0, 10, 2, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kAborted);
  EXPECT_EQ(b.sdo.abortCode(), sdo_abort::kLengthTooHigh);
  // The server's other aborts.
  ASSERT_TRUE(b.sdo.startDownloadValue(0x6041, 0, 1, 2, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kAborted);
  EXPECT_EQ(b.sdo.abortCode(), sdo_abort::kReadOnly);
  ASSERT_TRUE(b.sdo.startUpload(0x2000, 0, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kAborted);
  EXPECT_EQ(b.sdo.abortCode(), sdo_abort::kNoObject);
  ASSERT_TRUE(b.sdo.startUpload(0x6060, 1, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kAborted);
  EXPECT_EQ(b.sdo.abortCode(), sdo_abort::kNoSubIndex);
  // Injected: an abort for a chosen object, then silence (the client times out).
  b.drive.sdoServer().setAbort(0x6072, 0, sdo_abort::kDeviceState);
  ASSERT_TRUE(b.sdo.startDownloadValue(0x6072, 0, 781, 2, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kAborted);
  EXPECT_EQ(b.sdo.abortCode(), sdo_abort::kDeviceState);
  b.drive.sdoServer().setSilent(true);
  ASSERT_TRUE(b.sdo.startUpload(0x1000, 0, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kTimedOut);
}

// Configures and starts the drive, enables it through PDOs; returns the number of cycles it took.
int bringUp(Bench& b, std::uint16_t option_6007) {
  b.drive.powerOn(0.0, b.to_master);
  b.settle();
  b.sdo.startDownloadValue(0x6060, 0, 10, 1, b.now, b.to_drive);
  EXPECT_EQ(b.finish(), SdoState::kDone);
  b.sdo.startDownloadValue(0x6007, 0, option_6007, 2, b.now, b.to_drive);
  EXPECT_EQ(b.finish(), SdoState::kDone);
  b.sdo.startDownloadValue(0x1016, 1, (0x7Fu << 16) | 300u, 4, b.now, b.to_drive);
  EXPECT_EQ(b.finish(), SdoState::kDone);
  b.sdo.startDownloadValue(0x6072, 0, 781, 2, b.now, b.to_drive);
  EXPECT_EQ(b.finish(), SdoState::kDone);
  b.to_drive.send(nmtFrame(NmtCommand::kStart, 1));
  b.settle();
  EXPECT_EQ(b.drive.nmtState(), NmtState::kOperational);
  b.supervisor.requestEnable();
  int cycles = 0;
  while (!b.supervisor.torqueActive() && cycles < 20) {
    b.cycleOnce(0);
    ++cycles;
  }
  return cycles;
}

TEST(VirtualDrive, EnablesOverPdosAndAppliesTheCommandOneCycleLater) {
  Bench b;
  const int cycles = bringUp(b, abort_connection::kQuickStop);
  EXPECT_TRUE(b.supervisor.torqueActive());
  EXPECT_EQ(b.drive.state(), DriveState::kOperationEnabled);
  EXPECT_LE(cycles, 6);
  b.drive.setFeedback(250000, 10000, 200);
  b.cycleOnce(625);                          // command sent in this cycle...
  EXPECT_EQ(b.drive.appliedTorque(), 0);     // ...not yet in effect
  b.cycleOnce(625);                          // at this cycle's SYNC it acts
  EXPECT_EQ(b.drive.appliedTorque(), 625);
  EXPECT_EQ(b.cycle.values(0)[1], 625);      // and the drive reports it as torque actual
  EXPECT_EQ(b.cycle.values(0)[2], 250000);
  EXPECT_EQ(b.cycle.values(1)[1], 200);
  b.cycleOnce(2000);
  b.cycleOnce(2000);
  EXPECT_EQ(b.drive.appliedTorque(), 781);   // the drive's own limit 0x6072
  EXPECT_EQ(b.cycle.counters().missing, 0u);
  EXPECT_EQ(b.drive_hb.poll(b.now), HeartbeatStatus::kAlive);
}

TEST(VirtualDrive, QuickStopsByItselfWhenTheMasterHeartbeatStops) {
  Bench b;
  bringUp(b, abort_connection::kQuickStop);
  for (int i = 0; i < 10; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.appliedTorque(), 300);
  b.master_heartbeat = false;  // the master dies, as far as the drive can tell
  int lost_after = -1;
  for (int i = 0; i < 500 && lost_after < 0; ++i) {
    b.cycleOnce(300);
    if (b.drive.masterHeartbeatLosses() > 0) lost_after = i;
  }
  ASSERT_GE(lost_after, 0);
  EXPECT_LE(lost_after, 310);  // within its consumer time (300 ms) plus the last heartbeat's age
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  ASSERT_FALSE(b.emcy.empty());
  EXPECT_EQ(b.emcy.back().error_code, 0x8130);
  b.cycleOnce(300);
  EXPECT_FALSE(b.supervisor.enableRequested());  // the master saw the quick stop and dropped the enable
  for (int i = 0; i < 10; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive.appliedTorque(), 0);
}

TEST(VirtualDrive, InjectedFaultSendsEmcyAndNeedsOneResetEdge) {
  Bench b;
  bringUp(b, abort_connection::kQuickStop);
  b.cycleOnce(300);
  b.drive.injectFault(0x2310, b.now, b.to_master);
  b.settle();
  ASSERT_FALSE(b.emcy.empty());
  char text[160];
  EXPECT_STREQ(describeEmcy(b.emcy.back(), text, sizeof text),
               "node 1 EMCY 0x2310 (continuous over-current) register 0x03 [generic, current] vendor 00 00 00 00 00");
  for (int i = 0; i < 5; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.state(), DriveState::kFault);
  EXPECT_EQ(b.supervisor.faultsSeen(), 1u);
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  for (int i = 0; i < 20; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.state(), DriveState::kFault);  // no automatic reset
  b.supervisor.requestFaultReset();
  for (int i = 0; i < 4; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.state(), DriveState::kSwitchOnDisabled);
  EXPECT_TRUE(b.emcy.back().isErrorReset());
  for (int i = 0; i < 10; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.state(), DriveState::kSwitchOnDisabled);  // not re-enabled by itself
  b.supervisor.requestEnable();
  for (int i = 0; i < 8; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.state(), DriveState::kOperationEnabled);
  EXPECT_EQ(b.drive.appliedTorque(), 300);
}

// Issue 18 item 2: STO (the power stage cut, no fault): the master does not walk the drive back.
TEST(VirtualDrive, APowerStageCutIsNotWalkedBackToOperationEnabled) {
  Bench b;
  bringUp(b, abort_connection::kQuickStop);
  for (int i = 0; i < 3; ++i) b.cycleOnce(300);
  ASSERT_EQ(b.drive.appliedTorque(), 300);
  b.drive.cutPowerStage();
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  for (int i = 0; i < 50; ++i) b.cycleOnce(300);  // the power stage is back at once: nothing re-enables it
  EXPECT_EQ(b.drive.state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  EXPECT_TRUE(b.supervisor.unexpectedExit());
  b.supervisor.requestEnable();
  for (int i = 0; i < 8; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.appliedTorque(), 300);
}

// Issue 18 item 3: an NMT stop while enabled applies the 0x6007 reaction (no EMCY: a stopped node sends only its
// heartbeat), and a stopped node answers no SDO and takes no RPDO.
TEST(VirtualDrive, NmtStopAppliesThe6007ReactionAndAStoppedNodeAnswersNoSdo) {
  Bench b;
  bringUp(b, abort_connection::kQuickStop);
  for (int i = 0; i < 3; ++i) b.cycleOnce(300);
  ASSERT_EQ(b.drive.appliedTorque(), 300);
  const std::size_t emcy_before = b.emcy.size();
  b.to_drive.send(nmtFrame(NmtCommand::kStop, 1));
  b.settle();
  EXPECT_EQ(b.drive.nmtState(), NmtState::kStopped);
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  EXPECT_EQ(b.drive.state(), DriveState::kQuickStopActive);
  EXPECT_EQ(b.drive.nmtStopReactions(), 1u);
  EXPECT_EQ(b.emcy.size(), emcy_before);
  ASSERT_TRUE(b.sdo.startUpload(0x6041, 0, b.now, b.to_drive));
  EXPECT_EQ(b.finish(), SdoState::kTimedOut);
  for (int i = 0; i < 5; ++i) b.cycleOnce(300);
  EXPECT_EQ(b.drive.appliedTorque(), 0);
}

// 0x6007 = 0 (no action): the hole of issue 18 item 3 on a drive that does not react (a stopped node ignores the
// master's zero-torque RPDO), which is why the master must not rely on PDOs to take the torque off.
TEST(VirtualDrive, ADriveWithoutAReactionKeepsPushingWhenStopped) {
  Bench b;
  bringUp(b, abort_connection::kNoAction);
  for (int i = 0; i < 3; ++i) b.cycleOnce(300);
  b.to_drive.send(nmtFrame(NmtCommand::kStop, 1));
  b.settle();
  for (int i = 0; i < 5; ++i) b.cycleOnce(0);
  EXPECT_EQ(b.drive.appliedTorque(), 300);
  EXPECT_EQ(b.drive.state(), DriveState::kOperationEnabled);
  // What the master's NmtWatch does: NMT pre-operational, then SDO disable voltage.
  b.to_drive.send(nmtFrame(NmtCommand::kEnterPreOperational, 1));
  b.to_drive.send(makeFrame(0x601, {0x2B, 0x40, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
  b.settle();
  EXPECT_EQ(b.drive.appliedTorque(), 0);
  EXPECT_EQ(b.drive.state(), DriveState::kSwitchOnDisabled);
}

TEST(VirtualDrive, SuppressedTpdosAreCountedMissingAndHeartbeatLossIsSeen) {
  Bench b;
  bringUp(b, abort_connection::kQuickStop);
  b.drive.setTpdosSuppressed(true);
  for (int i = 0; i < 3; ++i) b.cycleOnce(0);
  EXPECT_EQ(b.cycle.counters().missing, 6u);
  b.drive.setHeartbeatStopped(true);
  for (int i = 0; i < 400; ++i) b.advance(0.001);
  EXPECT_EQ(b.drive_hb.status(), HeartbeatStatus::kLost);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke

namespace active_yoke {
namespace can {
namespace {

TEST(VirtualSensorModule, AnswersSdoAndSendsItsInputsOnSync) {
  VirtualSensorModule m;
  Queue out;
  m.powerOn(0.0, out);
  EXPECT_EQ(out.log.back(), "711#00");
  EXPECT_EQ(m.nmtState(), NmtState::kPreOperational);
  m.setInputs(5000, -1234);
  m.onFrame(candumpFrame("080#"), 0.0, out);  // pre-operational: no PDO
  EXPECT_EQ(out.log.size(), 1u);
  m.onFrame(candumpFrame("611#4000100000000000"), 0.0, out);  // device type: 401, analogue inputs (bit 18)
  EXPECT_EQ(out.log.back(), "591#4300100091010400");
  m.onFrame(candumpFrame("611#4001640200000000"), 0.0, out);  // 0x6401:2 = -1234 = 0xFB2E
  EXPECT_EQ(out.log.back(), "591#4B0164022EFB0000");
  m.onFrame(candumpFrame("000#0111"), 0.0, out);  // start node 0x11
  EXPECT_EQ(m.nmtState(), NmtState::kOperational);
  m.onFrame(candumpFrame("080#"), 0.001, out);
  EXPECT_EQ(out.log.back(), "191#88132EFB");
  // Decoded and scaled on the master side as the CiA 401 analogue input does.
  AnalogInputConfig c{"torque_sensor", 1, 0.002, 0.0, -40.0, 40.0};
  double raw[2];
  const PdoCodec codec(PdoConfig{"sensor_tpdo1", 0x191, {{"ain1", "int16", 0, 1}, {"ain2", "int16", 2, 1}}});
  ASSERT_TRUE(codec.decode(out.frames.back(), raw, 2));
  EXPECT_DOUBLE_EQ(AnalogInput(c).convert(static_cast<std::int16_t>(raw[0])).value, 10.0);
  m.setInputs(INT16_MAX, 0);  // over-range
  m.onFrame(candumpFrame("080#"), 0.002, out);
  ASSERT_TRUE(codec.decode(out.frames.back(), raw, 2));
  EXPECT_FALSE(AnalogInput(c).convert(static_cast<std::int16_t>(raw[0])).in_range);
  m.poll(0.1, out);
  EXPECT_EQ(out.log.back(), "711#05");
  m.onFrame(candumpFrame("000#8111"), 0.2, out);  // reset node: boot-up again
  EXPECT_EQ(out.log.back(), "711#00");
  EXPECT_EQ(m.nmtState(), NmtState::kPreOperational);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
