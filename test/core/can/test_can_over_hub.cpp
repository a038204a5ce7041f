// The whole path over real sockets: a CanHub, a virtual drive in its own thread attached with
// CanTransport("unix:<path>"), and the master in the test thread: start-up SDO writes, NMT start, then
// SYNC-paced cycles with the CiA 402 supervisor, as the hardware node will run them. The receive deadline
// is generous (50 ms) so that a loaded machine cannot make the test flaky; timing is not what it checks.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "active_yoke/core/can/can_hub.h"
#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/heartbeat.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/sdo_sequence.h"
#include "active_yoke/core/can/sync_cycle.h"
#include "active_yoke/core/can/virtual_drive.h"

namespace active_yoke {
namespace can {
namespace {

double monotonic() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TEST(CanOverHub, ConfigureEnableAndCommandAVirtualDrive) {
  const std::string path = "/tmp/active_yoke_test_over_hub_" + std::to_string(::getpid()) + ".sock";
  CanHub hub(path, 4096);
  std::thread hub_thread([&] { hub.run(); });
  CanTransport master = CanTransport::open("unix:" + path);

  std::atomic<bool> stop{false};
  std::atomic<int> applied{0};
  std::thread drive_thread([&] {
    CanTransport port = CanTransport::open("unix:" + path);
    for (int i = 0; i < 2000 && hub.peerCount() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    VirtualCanDrive drive;
    drive.setFeedback(250000, 0, 0);
    drive.powerOn(monotonic(), port);
    while (!stop.load()) {
      port.waitReadable(1);
      CanFrame f;
      while (port.receive(f) == ReceiveResult::kFrame) drive.onFrame(f, monotonic(), port);
      drive.poll(monotonic(), port);
      applied.store(drive.appliedTorque());
    }
  });

  SdoClient sdo(1, 0.5);
  HeartbeatConsumer drive_hb(1, 0.1);
  HeartbeatProducer master_hb(0x7F, 0.1);
  std::vector<PdoConfig> t = {
      {"tpdo1", 0x181, {{"statusword", "uint16", 0, 1}, {"torque_actual", "int16", 2, 1}, {"position_actual", "int32", 4, 1}}},
      {"tpdo2", 0x281, {{"velocity_actual", "int32", 0, 1}, {"current_actual", "int16", 4, 1}, {"mode_display", "int8", 6, 1}}}};
  std::vector<PdoConfig> r = {{"rpdo1", 0x201, {{"controlword", "uint16", 0, 1}, {"target_torque", "int16", 2, 1}}}};
  SyncCycle cycle(compilePdoSet(t), compilePdoSet(r));
  Cia402Supervisor supervisor;

  auto handle = [&](const CanFrame& f) {
    if (cycle.onFrame(f) != FrameUse::kNotPdo) return;
    if (sdo.onFrame(f, monotonic(), master)) return;
    drive_hb.onFrame(f, monotonic());
  };
  auto pump = [&](int ms) {
    master.waitReadable(ms);
    CanFrame f;
    while (master.receive(f) == ReceiveResult::kFrame) handle(f);
    master_hb.poll(monotonic(), NmtState::kOperational, master);
  };

  // Boot-up, then the start-up configuration.
  const double t0 = monotonic();
  while (drive_hb.bootUps() == 0 && monotonic() - t0 < 5.0) pump(10);
  ASSERT_EQ(drive_hb.bootUps(), 1u);
  SdoSequence seq(sdo, driveSafetyWrites(0x7F, 500, 100, 781, 666));
  while (seq.poll(monotonic(), master) && monotonic() - t0 < 10.0) pump(5);
  ASSERT_TRUE(seq.done()) << seq.error();

  master.send(nmtFrame(NmtCommand::kStart, 1));
  supervisor.requestEnable();
  int torque_seen = 0;
  for (int k = 0; k < 60; ++k) {
    cycle.beginCycle(master);
    const double deadline = monotonic() + 0.05;
    while (!cycle.allArrived() && monotonic() < deadline) pump(1);
    cycle.endReceive();
    const std::uint16_t cw = supervisor.update(static_cast<std::uint16_t>(cycle.values(0)[0]),
                                               static_cast<std::int8_t>(cycle.values(1)[2]));
    const double cmd[2] = {static_cast<double>(cw), supervisor.torqueActive() ? 500.0 : 0.0};
    cycle.sendRpdo(0, cmd, 2, master);
    if (static_cast<int>(cycle.values(0)[1]) == 500) ++torque_seen;
  }
  stop.store(true);
  drive_thread.join();
  hub.stop();
  hub_thread.join();

  EXPECT_TRUE(supervisor.torqueActive());
  EXPECT_EQ(applied.load(), 500);
  EXPECT_GT(torque_seen, 40);  // enabled within a few cycles, then the drive reports the torque
  EXPECT_EQ(cycle.values(0)[2], 250000);
  EXPECT_EQ(cycle.counters().missing, 0u);
  EXPECT_EQ(master.counters().tx_full, 0u);
  EXPECT_EQ(hub.counters().dropped, 0u);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
