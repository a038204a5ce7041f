// CanDriveBackend against a virtual drive and sensor module on a real hub (sockets, threads): start-up, enable,
// command, and every fault path of issue 10 at the backend level: start-up SDO abort and SDO silence (the named
// error, the drive never enabled), EMCY, heartbeat loss, bus-off, malformed frames, the normal stop and the
// drive's own reaction to a lost master. The receive window is wide (lockstep-like) so load cannot make it flaky.
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "active_yoke/core/can/can_hub.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/can/error_frame.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/can/virtual_sensor_module.h"
#include "active_yoke/core/can_hardware/can_drive_backend.h"
#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/safety/command_guard.h"

namespace active_yoke {
namespace {

using namespace can;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

// A hub and, in their own thread, the virtual drive and sensor module with fixed feedback.
class VirtualBus {
 public:
  std::atomic<int> foreign_syncs{0};
  std::atomic<bool> sto{false}, nmt_stop{false}, sensor_tpdos_off{false}, sensor_emcy{false}, sensor_nmt_stop{false}, emcy{false}, heartbeat_stop{false}, malformed{false}, bus_off{false}, deaf_to_master{false};
  std::atomic<bool> ever_enabled{false};
  std::atomic<int> state{-1};
  std::atomic<std::uint64_t> master_losses{0};
  std::atomic<int> applied_torque{0};          // the drive's torque in effect [per mille]
  std::atomic<double> last_master_hb{0.0};     // when the drive last received the master's heartbeat [s]
  std::atomic<double> master_loss_at{0.0};     // when the drive's consumer declared the master lost [s]
  std::atomic<double> torque_zero_at{0.0};     // when the drive's applied torque last went from nonzero to 0 [s]
  std::function<void(VirtualCanDrive&)> before_power_on;
  std::function<void(VirtualSensorModule&)> before_sensor_power_on;
  VirtualSensorConfig sensor_config = [] {
    VirtualSensorConfig c;
    c.node_id = 17;
    return c;
  }();
  std::atomic<int> sensor_1017{-1};  // the module's 0x1017 [ms] as the master left it

  // On a hub of its own, or (socketcan_interface, e.g. "vcan0") on a SocketCAN interface.
  explicit VirtualBus(const std::string& socketcan_interface = "")
      : path_("/tmp/active_yoke_test_backend_" + std::to_string(::getpid()) + "_" + std::to_string(n_++) + ".can"),
        socketcan_(socketcan_interface) {
    if (socketcan_.empty()) {
      hub_ = std::make_unique<CanHub>(path_, 4096);
      hub_thread_ = std::thread([this] { hub_->run(); });
    }
  }
  void start() {
    dev_thread_ = std::thread([this] { run(); });
    while (!powered_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~VirtualBus() {
    stop_ = true;
    if (dev_thread_.joinable()) dev_thread_.join();
    if (hub_) {
      hub_->stop();
      hub_thread_.join();
    }
  }
  std::string iface() const { return socketcan_.empty() ? "unix:" + path_ : socketcan_; }

 private:
  void run() {
    CanTransport port = CanTransport::open(iface());
    VirtualDriveConfig dc;
    dc.rated_torque_mnm = 320;
    dc.rated_current_ma = 3000;
    VirtualCanDrive drive(dc);
    for (std::uint16_t idx : {0x1400, 0x1800, 0x1801}) drive.od().addInteger(idx, 2, 1, OdAccess::kReadWrite, 0xFF);
    VirtualSensorModule sensor(sensor_config);
    if (before_power_on) before_power_on(drive);
    if (before_sensor_power_on) before_sensor_power_on(sensor);
    drive.powerOn(now(), port);
    sensor.powerOn(now(), port);
    powered_ = true;
    drive.setFeedback(0, 0, 0);
    sensor.setInputs(80, 1600);  // 0.1 N.m, 0.1 rad
    CanFrame f;
    bool emcy_sent = false, bus_off_sent = false;
    while (!stop_) {
      port.waitReadable(1);
      while (port.receive(f) == ReceiveResult::kFrame) {
        if (frameId(f) == heartbeatCobId(0x7F)) {
          if (deaf_to_master) continue;
          last_master_hb = now();
        }
        drive.onFrame(f, now(), port);
        sensor.onFrame(f, now(), port);
        if (frameId(f) == kSyncCobId && malformed) {
          port.send(makeFrame(tpdoCobId(1, 1), {0x37, 0x06, 0x00}));
          port.send(makeFrame(0x3F0, {1, 2, 3, 4, 5, 6, 7, 8}));
        }
      }
      if (sto.exchange(false)) drive.cutPowerStage();
      if (foreign_syncs > 0) {  // a second SYNC producer: the drive and the module answer it too
        --foreign_syncs;
        const CanFrame sync = makeFrame(kSyncCobId, {});
        port.send(sync);
        drive.onFrame(sync, now(), port);
        sensor.onFrame(sync, now(), port);
      }
      sensor.setTpdosSuppressed(sensor_tpdos_off);
      if (sensor_emcy.exchange(false)) {
        EmcyMessage m;
        m.node_id = 17;
        m.error_code = 0x5000;  // device hardware
        m.error_register = 0x01;
        port.send(emcyFrame(m));
      }
      if (sensor_nmt_stop.exchange(false)) {
        const CanFrame stop = nmtFrame(NmtCommand::kStop, 17);
        port.send(stop);
        sensor.onFrame(stop, now(), port);
      }
      if (nmt_stop.exchange(false)) {  // cansend can0 000#0201 from another tool: the master and the drive get it
        const CanFrame stop = nmtFrame(NmtCommand::kStop, 1);
        port.send(stop);
        drive.onFrame(stop, now(), port);
      }
      if (emcy && !emcy_sent) {
        emcy_sent = true;
        drive.injectFault(0x2310, now(), port);
      }
      if (bus_off && !bus_off_sent) {
        bus_off_sent = true;
        port.send(makeErrorFrame(CAN_ERR_BUSOFF));
      }
      drive.setHeartbeatStopped(heartbeat_stop);
      drive.poll(now(), port);
      sensor.poll(now(), port);
      if (drive.state() == DriveState::kOperationEnabled) ever_enabled = true;
      state = static_cast<int>(drive.state());
      sensor_1017 = static_cast<int>(sensor.od().get(0x1017));
      if (applied_torque.load() != 0 && drive.appliedTorque() == 0) torque_zero_at = now();
      applied_torque = drive.appliedTorque();
      if (drive.masterHeartbeatLosses() != master_losses) master_loss_at = now();
      master_losses = drive.masterHeartbeatLosses();
    }
  }
  static inline int n_ = 0;
  std::string path_;
  std::string socketcan_;
  std::unique_ptr<CanHub> hub_;
  std::thread hub_thread_, dev_thread_;
  std::atomic<bool> stop_{false}, powered_{false};
};

CanDriveBackendConfig configFor(const std::string& iface) {
  const BenchConfig bench = loadBenchConfig(kRoot + "/config/bench.yaml");
  const YokeConfig yc = loadYokeConfig(kRoot + "/config/yoke.yaml");
  CanDriveBackendConfig c;
  c.bus = bench.yoke("pilot", "bench.yaml");
  c.bus.can_interface = iface;
  c.bus.boot_timeout = 3.0;
  c.startup_writes = benchDriveStartupWrites(bench, c.bus, yc);
  c.gear_ratio = yc.plant.gear_ratio;
  c.receive_timeout = 0.2;
  c.loop_stall_timeout = 0.0;  // lockstep-like: the loop watchdog and the drive's RPDO deadline off
  c.rpdo_timeout_ms = 0;
  return c;
}

// Runs cycles with `torque` and `enabled` until `done` (checked after each cycle) or `max` cycles.
int cycles(CanDriveBackend& b, double torque, bool enabled, int max, const std::function<bool(const BackendSample&)>& done) {
  for (int i = 0; i < max; ++i) {
    b.measure();
    b.apply(torque, enabled);
    b.advance();
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    if (done && done(b.measure())) return i + 1;
  }
  return -1;
}

TEST(CanDriveBackend, StartsDisabledThenEnablesAndCommandsTorque) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  const BackendSample s0 = b.measure();
  EXPECT_EQ(s0.cycle, 0u);
  EXPECT_NEAR(s0.theta_y, 0.1, 1e-12);           // 1600 counts * 6.25e-5 rad
  EXPECT_NEAR(s0.torque_measured, 0.1, 1e-12);   // 80 counts * 1.25e-3 N.m
  EXPECT_EQ(s0.fault_bits, 0u);
  EXPECT_EQ(cycles(b, 0.0, false, 20, nullptr), -1);
  EXPECT_FALSE(bus.ever_enabled.load()) << "never enabled by itself";
  // Enabled on request within a few cycles; then the drive reports 1 N.m (quantized to 32 mN.m at the yoke).
  const int n = cycles(b, 1.0, true, 50, [](const BackendSample& s) { return std::fabs(s.torque_applied - 1.0) < 0.033; });
  ASSERT_GT(n, 0);
  EXPECT_LE(n, 8);
  EXPECT_NEAR(b.measure().torque_applied, 32.0 * 31.0 / 1000.0, 1e-9);  // round(1000 / 32) = 31 per mille
  EXPECT_EQ(b.measure().cycle, static_cast<std::uint64_t>(20 + n));
  const CanDiagnostics d = b.diagnostics();
  EXPECT_EQ(d.cycle.missing, 0u);
  // docs/can.md: 505 bits per ms worst case, plus three heartbeats (2 x 650 + 1300 bit/s).
  EXPECT_NEAR(d.load.load_worst, 0.505 + 0.0026, 0.0005);
}

TEST(CanDriveBackend, StartupSdoAbortNamesNodeObjectAndAbortTextAndNeverEnables) {
  VirtualBus bus;
  bus.before_power_on = [](VirtualCanDrive& d) { d.sdoServer().setAbort(0x6060, 0, 0x06090030); };
  bus.start();
  try {
    CanDriveBackend b(configFor(bus.iface()));
    ADD_FAILURE() << "expected the start-up to fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 1"), std::string::npos) << m;
    EXPECT_NE(m.find("0x6060:00"), std::string::npos) << m;
    EXPECT_NE(m.find("0x06090030"), std::string::npos) << m;
    EXPECT_NE(m.find("invalid value for parameter"), std::string::npos) << m;
    EXPECT_NE(m.find("not enabled"), std::string::npos) << m;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(bus.ever_enabled.load());
}

TEST(CanDriveBackend, StartupSdoSilenceIsATimeoutNamingTheObject) {
  VirtualBus bus;
  bus.before_power_on = [](VirtualCanDrive& d) { d.sdoServer().setSilent(true); };
  bus.start();
  try {
    CanDriveBackend b(configFor(bus.iface()));
    ADD_FAILURE() << "expected the start-up to fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 1"), std::string::npos) << m;
    EXPECT_NE(m.find("0x1000:00"), std::string::npos) << m;  // the identity check's upload comes first (issue 18)
    EXPECT_NE(m.find("timed out"), std::string::npos) << m;
  }
  EXPECT_FALSE(bus.ever_enabled.load());
}

TEST(CanDriveBackend, EmcyGivesDriveFaultWithTheDecodedCauseZeroTorqueAndNoAutomaticReenable) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.emcy = true;
  ASSERT_GT(cycles(b, 1.0, true, 200, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  const BackendSample f = b.measure();
  EXPECT_NE(std::strstr(f.fault_text, "0x2310"), nullptr) << f.fault_text;
  EXPECT_NE(std::strstr(f.fault_text, "over-current"), nullptr) << f.fault_text;
  // The EMCY may come in the same cycle as a TPDO sent before the fault: the backend commands zero from the
  // fault on, and the drive reports zero torque in one of the next cycles (a TPDO late under load is taken a
  // cycle later).
  EXPECT_GT(cycles(b, 1.0, true, 3, [](const BackendSample& s) { return s.torque_applied == 0.0; }), 0);
  // Still asked to be enabled: the backend keeps the drive off while the wish persists from before the fault.
  EXPECT_EQ(cycles(b, 1.0, true, 30, [](const BackendSample& s) { return s.torque_applied != 0.0; }), -1);
  // The node disables: one fault reset, the fault clears; torque only after a new enable.
  ASSERT_GT(cycles(b, 0.0, false, 50, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  EXPECT_EQ(cycles(b, 0.0, false, 10, [](const BackendSample& s) { return s.torque_applied != 0.0; }), -1);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  EXPECT_EQ(b.diagnostics().emcy, 1u);
}

TEST(CanDriveBackend, DriveHeartbeatLossIsAFaultWithinThreePeriodsAndDisablesTheDrive) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.heartbeat_stop = true;
  const double t0 = now();
  ASSERT_GT(cycles(b, 1.0, true, 5000, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  const double dt = now() - t0;
  EXPECT_LE(dt, 0.3 + 0.1 + 0.05) << "three periods of 100 ms plus the last heartbeat's age";
  EXPECT_NE(std::strstr(b.measure().fault_text, "heartbeat lost"), nullptr) << b.measure().fault_text;
  cycles(b, 1.0, true, 5, nullptr);
  EXPECT_EQ(b.measure().torque_applied, 0.0);
  EXPECT_NE(bus.state.load(), static_cast<int>(DriveState::kOperationEnabled));
}

TEST(CanDriveBackend, BusOffIsADriveFaultWithoutAutomaticReenable) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.bus_off = true;
  ASSERT_GT(cycles(b, 1.0, true, 200, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "bus-off"), nullptr) << b.measure().fault_text;
  EXPECT_EQ(cycles(b, 1.0, true, 20, [](const BackendSample& s) { return s.torque_applied != 0.0; }), -1);
  EXPECT_EQ(b.diagnostics().transport.error_frames, 1u);
}

TEST(CanDriveBackend, MalformedFramesAreIgnoredAndCounted) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.malformed = true;
  EXPECT_EQ(cycles(b, 1.0, true, 20, [](const BackendSample& s) { return s.fault_bits != 0 || s.torque_applied < 0.9; }), -1);
  bus.malformed = false;
  cycles(b, 1.0, true, 3, nullptr);
  const CanDiagnostics d = b.diagnostics();
  EXPECT_GE(d.malformed_ignored, 40u);  // a short TPDO and an unknown COB-ID after each of 20 SYNCs
  EXPECT_EQ(d.cycle.missing, 0u);
  EXPECT_NEAR(b.measure().theta_y, 0.1, 1e-12);
}

TEST(CanDriveBackend, NormalStopDisablesTheDriveBeforeTheHeartbeatStops) {
  VirtualBus bus;
  bus.start();
  {
    CanDriveBackend b(configFor(bus.iface()));
    ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(bus.state.load(), static_cast<int>(DriveState::kSwitchOnDisabled));
  EXPECT_EQ(bus.master_losses.load(), 0u) << "disabled by the master, not by its own consumer";
}

// The drive's own safety: 0x1016 consumes the master's heartbeat (300 ms, bench.yaml) and 0x6007 = quick stop.
// The master is enabled within a few milliseconds of start-up, before its heartbeat thread's next heartbeat:
// the start-up itself must have armed the consumer (CiA 301: it starts with the first heartbeat received).
TEST(CanDriveBackend, TheDriveQuickStopsByItselfWhenTheMastersHeartbeatIsLost) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  EXPECT_EQ(bus.applied_torque.load(), 31);
  bus.deaf_to_master = true;  // as if the hardware node were killed: its heartbeat no longer reaches the drive
  const double t0 = now();
  while (bus.master_losses.load() == 0 && now() - t0 < 2.0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(bus.master_losses.load(), 1u) << "the drive's consumer never declared the master lost";
  // Not before the consumer time after the last heartbeat the drive received, and not much after (the
  // virtual drive polls every millisecond; a loaded host delays it by a few).
  const double after_last = bus.master_loss_at.load() - bus.last_master_hb.load();
  EXPECT_GE(after_last, 0.3);
  EXPECT_LE(after_last, 0.3 + 0.05);
  EXPECT_EQ(bus.applied_torque.load(), 0);
  const int s = bus.state.load();
  EXPECT_EQ(s, static_cast<int>(DriveState::kQuickStopActive)) << driveStateName(static_cast<DriveState>(s));
}

// Issue 18 item 1, end to end on sockets and threads: the loop stops advancing for 0.5 s while the process (and
// its heartbeat thread) lives. The drive's applied torque (measured at the drive) is zero within the watchdog's
// bound (stall timeout + one 5 ms poll of the heartbeat thread + the SDO's transit), and the drive's own RPDO
// deadline is the independent second path. When the loop resumes: FAULT_DRIVE naming the stall, and torque
// only after a new enable. The timeouts are wider than on the bench so a loaded host cannot trip them early.
TEST(CanDriveBackend, AStalledLoopTakesTheTorqueOffAtTheDriveWhileTheProcessLives) {
  VirtualBus bus;
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  c.loop_stall_timeout = 0.1;
  c.rpdo_timeout_ms = 150;
  c.bus.drive.eds_file = kRoot + "/config/eds/virtual_cia402_drive.eds";  // 0x1400:05 is in the EDS
  CanDriveBackend b(c);
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  ASSERT_EQ(bus.applied_torque.load(), 31);
  const double t_stall = now();  // the loop's last cycle ended just before
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(bus.applied_torque.load(), 0) << "the drive still pushes after a 0.5 s stall of the loop";
  const double dt = bus.torque_zero_at.load() - t_stall;
  EXPECT_GT(dt, 0.1 - 0.01);
  EXPECT_LE(dt, 0.1 + 0.005 + 0.1) << "stall timeout + poll period, plus room for a loaded host";
  EXPECT_EQ(bus.state.load(), static_cast<int>(DriveState::kSwitchOnDisabled)) << "disabled by the SDO";
  // The loop resumes: the stall is reported as a drive fault, and the old enable wish is not taken again.
  ASSERT_GT(cycles(b, 1.0, true, 5, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "control loop stalled"), nullptr) << b.measure().fault_text;
  EXPECT_EQ(cycles(b, 1.0, true, 30, [](const BackendSample& s) { return s.torque_applied != 0.0; }), -1);
  EXPECT_EQ(b.diagnostics().loop_stalls, 1u);
  // A new enable brings it back.
  EXPECT_GT(cycles(b, 0.0, false, 5, nullptr), -2);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
}

// Issue 18 item 2: a drive that left operation enabled by itself (STO) is a fault with the reason, is not walked
// back while the node keeps its old wish, and comes back with one new enable through the normal path.
TEST(CanDriveBackend, ADriveThatLeftOperationEnabledByItselfIsAFaultAndNotWalkedBack) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.sto = true;
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "left operation enabled by itself"), nullptr) << b.measure().fault_text;
  bool ever = false;
  for (int i = 0; i < 50; ++i) {
    cycles(b, 1.0, true, 1, nullptr);
    ever = ever || bus.state.load() != static_cast<int>(DriveState::kSwitchOnDisabled);
    EXPECT_NE(b.measure().fault_bits & fault::kDrive, 0u) << "the fault holds while the old wish does";
  }
  EXPECT_FALSE(ever) << "the drive was walked back toward operation enabled";
  EXPECT_EQ(bus.applied_torque.load(), 0);
  ASSERT_GT(cycles(b, 0.0, false, 5, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
}

// Issue 18 item 3: an NMT stop from another tool. The drive's torque is zero at the drive (its 0x6007 reaction,
// and the master's NMT pre-operational + SDO disable voltage), FAULT_DRIVE names the command; the master restarts
// the drive (NMT start) once the node dropped its wish, and a new enable brings the torque back.
TEST(CanDriveBackend, AnNmtStopFromAnotherToolIsADriveFaultAndTheTorqueGoesOffAtTheDrive) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.nmt_stop = true;
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "NMT stop"), nullptr) << b.measure().fault_text;
  EXPECT_EQ(bus.applied_torque.load(), 0);
  // (Each cycle waits the 0.2 s receive window for the TPDOs a stopped drive does not send.)
  EXPECT_EQ(cycles(b, 1.0, true, 5, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) == 0; }), -1)
      << "the fault holds while the old wish does";
  EXPECT_EQ(bus.applied_torque.load(), 0);
  EXPECT_NE(bus.state.load(), static_cast<int>(DriveState::kOperationEnabled));
  // The node drops its wish: the master restarts the drive; the fault clears at its next heartbeat (100 ms).
  ASSERT_GT(cycles(b, 0.0, false, 2000, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
}

// Issue 18 item 4: the sensor module cannot freeze silently: its TPDOs counted like the drive's (10 missing
// cycles -> FAULT_SENSOR), an NMT stop of the module, and its EMCY; each disables the drive and names the module.
TEST(CanDriveBackend, AFrozenSensorModuleIsASensorFault) {
  VirtualBus bus;
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  c.receive_timeout = 0.02;  // the module's TPDOs do not come: do not wait 0.2 s for them every cycle
  CanDriveBackend b(c);
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.sensor_tpdos_off = true;
  const int n = cycles(b, 1.0, true, 100, [](const BackendSample& s) { return (s.fault_bits & fault::kSensor) != 0; });
  ASSERT_GT(n, 0);
  EXPECT_GE(n, 10);
  EXPECT_LE(n, 12);
  EXPECT_NE(std::strstr(b.measure().fault_text, "no TPDO from sensor module node 17"), nullptr) << b.measure().fault_text;
  EXPECT_GT(cycles(b, 1.0, true, 5, [](const BackendSample& s) { return s.torque_applied == 0.0; }), 0);
  bus.sensor_tpdos_off = false;
  ASSERT_GT(cycles(b, 0.0, false, 50, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  // The module's EMCY.
  bus.sensor_emcy = true;
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return (s.fault_bits & fault::kSensor) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "node 17 EMCY 0x5000"), nullptr) << b.measure().fault_text;
  ASSERT_GT(cycles(b, 0.0, false, 50, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0)
      << b.measure().fault_bits << " " << b.measure().fault_text << " " << b.diagnostics().drive_state;
  // An NMT stop of the module (its TPDOs stop with it): named at once, restarted once the wish is dropped.
  bus.sensor_nmt_stop = true;
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return (s.fault_bits & fault::kSensor) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "node 17: NMT stop"), nullptr) << b.measure().fault_text;
  ASSERT_GT(cycles(b, 0.0, false, 2000, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
}

// Issue 18 item 6: a SYNC this master did not send (a second master, cangen) is a bus fault: FAULT_DRIVE naming
// it, the drive disabled; cleared 0.1 s after the last one, torque after a new enable.
TEST(CanDriveBackend, ASecondSyncProducerIsABusFault) {
  VirtualBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  bus.foreign_syncs = 20;
  ASSERT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "did not send"), nullptr) << b.measure().fault_text;
  EXPECT_GT(cycles(b, 1.0, true, 10, [](const BackendSample& s) { return s.torque_applied == 0.0; }), 0);
  while (bus.foreign_syncs.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(cycles(b, 0.0, false, 500, [](const BackendSample& s) { return s.fault_bits == 0; }), 0);
  EXPECT_EQ(b.diagnostics().foreign_syncs, 20u);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
}

// Issue 18 item 7: a module whose 0x1017 is 0 and that was powered before the master (no heartbeat, its boot-up
// missed) is found by an SDO upload of 0x1000, and gets its heartbeat time from config/bench.yaml.
TEST(CanDriveBackend, AModuleWithoutHeartbeatIsFoundBySdoAndGetsItsHeartbeatTime) {
  VirtualBus bus;
  bus.sensor_config.heartbeat_ms = 0;
  bus.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the boot-up is long gone
  const double t0 = now();
  CanDriveBackend b(configFor(bus.iface()));
  EXPECT_LT(now() - t0, 1.5) << "start-up waited for a heartbeat that never comes";
  EXPECT_EQ(bus.sensor_1017.load(), 100) << "bench.yaml's sensor.heartbeat_ms written";
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0)
      << b.measure().fault_text;
}

// Issue 18 item 7: the device type 0x1000 of each node is checked (a CiA 401 module with analogue inputs).
TEST(CanDriveBackend, AModuleThatIsNotACia401AnalogueInputModuleStopsTheStartUp) {
  VirtualBus bus;
  bus.before_sensor_power_on = [](VirtualSensorModule& m) { m.od().set(0x1000, 0, 0x00000191); };
  bus.start();
  try {
    CanDriveBackend b(configFor(bus.iface()));
    ADD_FAILURE() << "expected the start-up to fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 17 0x1000:00 device type = 0x00000191"), std::string::npos) << m;
    EXPECT_NE(m.find("not enabled"), std::string::npos) << m;
  }
  EXPECT_FALSE(bus.ever_enabled.load());
}

// Issue 18 item 7, docs/can.md "A third-party CiA 401 module": what the bench user changes in bench.yaml (node
// ID, its analogue-input TPDO 0x280 + id, the transmission type by startup_sdo, the heartbeat) is all it takes.
TEST(CanDriveBackend, AThirdPartyCia401ModuleWorksWithTheBenchYamlChangesOfDocsCan) {
  std::ifstream in(kRoot + "/config/bench.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string y = text.str();
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = y.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    y.replace(at, a.size(), b);
  };
  replace("      node_id: 17\n", "      node_id: 5\n");
  replace("        vendor_id: 0x00A1E0E0  # 0x1018:01 [-]\n        product_code: 0x191 ",
          "        vendor_id: 0x123\n        product_code: 0x00401A04 ");
  replace("        - cob_id: 0x191\n", "        - cob_id: 0x285\n");
  replace("      startup_sdo: []\n",
          "      startup_sdo:\n        - {index: 0x1801, subindex: 2, size: 1, value: 1, what: \"TPDO2 transmission type = "
          "synchronous\"}\n");
  const std::string path = "/tmp/active_yoke_test_backend_" + std::to_string(::getpid()) + "_bench.yaml";
  std::ofstream(path) << y;
  VirtualBus bus;
  bus.sensor_config.node_id = 5;
  bus.sensor_config.tpdo_number = 2;          // analogue inputs on TPDO2 (0x280 + id)
  bus.sensor_config.transmission_type = 0xFF;  // event-driven until configured
  bus.sensor_config.heartbeat_ms = 0;          // no heartbeat until configured
  bus.sensor_config.identity[0] = 0x00000123;  // another maker's module (0x1018:01, :02)
  bus.sensor_config.identity[1] = 0x00401A04;
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  const BenchConfig bench = loadBenchConfig(path);
  c.bus = bench.yoke("pilot", path);
  c.bus.can_interface = bus.iface();
  c.bus.boot_timeout = 3.0;
  std::remove(path.c_str());
  CanDriveBackend b(c);
  EXPECT_NEAR(b.measure().theta_y, 0.1, 1e-12);
  EXPECT_NEAR(b.measure().torque_measured, 0.1, 1e-12);
  EXPECT_EQ(bus.sensor_1017.load(), 100);
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  EXPECT_EQ(b.diagnostics().cycle.missing, 0u);
}

// drive.eds_file: the shipped EDS of the virtual drive lets the start-up through; an EDS where a configured
// object is missing or of another size stops it before any frame, naming node and object, the drive never enabled.
TEST(CanDriveBackend, StartupChecksTheConfigurationAgainstTheDrivesEds) {
  {
    VirtualBus bus;
    bus.start();
    CanDriveBackendConfig c = configFor(bus.iface());
    c.bus.drive.eds_file = kRoot + "/config/eds/virtual_cia402_drive.eds";
    CanDriveBackend b(c);
    EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  }
  const std::string eds = "/tmp/active_yoke_test_backend_" + std::to_string(::getpid()) + ".eds";
  {
    std::ifstream in(kRoot + "/config/eds/virtual_cia402_drive.eds");
    std::stringstream text;
    text << in.rdbuf();
    std::string t = text.str();
    const auto at = t.find("[6072]\nParameterName=Max torque\nObjectType=0x7\nDataType=0x0006");
    ASSERT_NE(at, std::string::npos);
    t.replace(t.find("DataType=0x0006", at), 15, "DataType=0x0007");  // max torque as UNSIGNED32
    t.replace(t.find("[6007]"), 6, "[6008]");                          // 0x6007 missing
    std::ofstream(eds) << t;
  }
  VirtualBus bus;
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  c.bus.drive.eds_file = eds;
  try {
    CanDriveBackend b(c);
    ADD_FAILURE() << "expected the start-up to fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 1 0x6072:00 (max torque): 2 bytes configured, but DataType 0x0007 has 4 bytes"),
              std::string::npos) << m;
    EXPECT_NE(m.find("node 1 0x6007:00 (abort connection option = quick stop): not in " + eds), std::string::npos) << m;
    EXPECT_NE(m.find("the drive was not enabled"), std::string::npos) << m;
  }
  std::remove(eds.c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(bus.ever_enabled.load());
}

// Issue 18 item 7: the identity 0x1018 of the drive and the module against config/bench.yaml. Another drive model
// on the drive's node ID, or a module of another revision, stops the start-up before any configuration write,
// naming the node, the sub-index, the value read and the one expected (and where that came from).
TEST(CanDriveBackend, AnotherDevicesIdentityStopsTheStartUpNamingNodeSubIndexReadAndExpected) {
  VirtualBus bus;
  bus.before_power_on = [](VirtualCanDrive& d) { d.od().set(0x1018, 2, 0x00000193); };
  bus.sensor_config.identity[2] = 0x00020000;  // revision 2.0
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  c.bus.sensor.identity.expected[2] = 0x00010000;  // the module's revision asked for too
  try {
    CanDriveBackend b(c);
    ADD_FAILURE() << "expected the start-up to fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 1 0x1018:02 (product code) = 0x00000193, expected 0x00000192 "
                     "(yokes.pilot.drive.identity.product_code)"), std::string::npos) << m;
    EXPECT_NE(m.find("node 17 0x1018:03 (revision number) = 0x00020000, expected 0x00010000 "
                     "(yokes.pilot.sensor.identity.revision)"), std::string::npos) << m;
    EXPECT_EQ(m.find("vendor ID"), std::string::npos) << "the vendor IDs match: " << m;
    EXPECT_NE(m.find("the drive was not enabled"), std::string::npos) << m;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(bus.ever_enabled.load());
  EXPECT_EQ(bus.sensor_1017.load(), 100) << "nothing written to the module (its power-on 0x1017)";
}

// Issue 18 item 7: with drive.eds_file and no drive.identity in bench.yaml, the EDS's DefaultValue of 0x1018:01..03
// is what the drive must answer; the shipped EDS and the virtual drive agree.
TEST(CanDriveBackend, WithoutAnIdentityInBenchYamlTheDrivesEdsGivesIt) {
  {
    VirtualBus bus;
    bus.start();
    CanDriveBackendConfig c = configFor(bus.iface());
    c.bus.drive.identity = DeviceIdentity{};
    c.bus.drive.eds_file = kRoot + "/config/eds/virtual_cia402_drive.eds";
    CanDriveBackend b(c);
    EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
  }
  VirtualBus bus;
  bus.before_power_on = [](VirtualCanDrive& d) { d.od().set(0x1018, 1, 0x0000009A); };  // another maker's drive
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  c.bus.drive.identity = DeviceIdentity{};
  c.bus.drive.eds_file = kRoot + "/config/eds/virtual_cia402_drive.eds";
  try {
    CanDriveBackend b(c);
    ADD_FAILURE() << "expected the start-up to fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 1 0x1018:01 (vendor ID) = 0x0000009A, expected 0x00A1E0E0 (DefaultValue of [1018sub1] in " +
                     c.bus.drive.eds_file + ")"), std::string::npos) << m;
    EXPECT_NE(m.find("the drive was not enabled"), std::string::npos) << m;
  }
  EXPECT_FALSE(bus.ever_enabled.load());
}

// Issue 18 (minor): the start-up writes are read back. A drive that acknowledges a write and keeps another value
// (here its own 0x6072 limit, 3000 per mille, instead of the configured 781) stops the start-up naming the
// object, the value written and the one read; the drive is never put operational nor enabled.
TEST(CanDriveBackend, ADriveThatAcknowledgesAWriteButKeepsAnotherValueIsRefused) {
  for (const auto& kept : std::vector<std::pair<std::uint16_t, std::uint32_t>>{{0x6072, 3000}, {0x6007, 0}}) {
    SCOPED_TRACE(kept.first);
    VirtualBus bus;
    bus.before_power_on = [&](VirtualCanDrive& d) { d.sdoServer().setKeptValue(kept.first, 0, kept.second); };
    bus.start();
    try {
      CanDriveBackend b(configFor(bus.iface()));
      ADD_FAILURE() << "expected the start-up to fail";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      char object[32];
      std::snprintf(object, sizeof object, "node 1 0x%04X:00", kept.first);
      EXPECT_NE(m.find(object), std::string::npos) << m;
      const std::string values = kept.first == 0x6072 ? "written 781, read back 3000" : "written 3, read back 0";
      EXPECT_NE(m.find(values), std::string::npos) << m;
      EXPECT_NE(m.find("the drive was not enabled"), std::string::npos) << m;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_FALSE(bus.ever_enabled.load());
  }
}

// Issue 18 (minor): lockstep turns the loop watchdog and the drive's RPDO deadline off, so the backend refuses it on
// a real CAN interface (before any frame), and refuses a watchdog left on in lockstep.
TEST(CanDriveBackend, LockstepIsRefusedOnARealCanInterface) {
  CanDriveBackendConfig c = configFor("can0");
  c.lockstep = true;
  try {
    CanDriveBackend b(c);
    ADD_FAILURE() << "expected lockstep on can0 to be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("can_interface = 'can0': lockstep (/active_yoke/lockstep true) is refused on "
                                         "a real CAN interface"), std::string::npos) << e.what();
  }
  VirtualBus bus;
  bus.start();
  c = configFor(bus.iface());
  c.lockstep = true;
  c.loop_stall_timeout = 0.02;
  EXPECT_THROW(CanDriveBackend b(c), std::invalid_argument);
  c.loop_stall_timeout = 0.0;
  CanDriveBackend b(c);  // on the virtual bench's hub it runs
  EXPECT_GT(cycles(b, 1.0, true, 50, [](const BackendSample& s) { return s.torque_applied > 0.9; }), 0);
}

// The same start-up, enable and torque over a real SocketCAN vcan0 (CAN_RAW, kernel loopback between the
// backend's sockets and the virtual devices'), where the kernel has one (`ip link add dev vcan0 type vcan`,
// `ip link set vcan0 up`); skipped, saying why, where not (this machine's kernel has no AF_CAN).
TEST(CanDriveBackend, StartsEnablesAndCommandsTorqueOverARealVcan0WhereTheKernelHasIt) {
  try {
    CanTransport probe = CanTransport::open("vcan0");
  } catch (const std::exception& e) {
    std::printf("SKIPPED: CanDriveBackend over vcan0: the kernel gives no vcan0 here (%s)\n", e.what());
    GTEST_SKIP() << "no vcan0 in this kernel: " << e.what();
  }
  VirtualBus bus("vcan0");
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  EXPECT_NEAR(b.measure().theta_y, 0.1, 1e-12);
  EXPECT_EQ(cycles(b, 0.0, false, 20, nullptr), -1);
  EXPECT_FALSE(bus.ever_enabled.load());
  const int n = cycles(b, 1.0, true, 50, [](const BackendSample& s) { return std::fabs(s.torque_applied - 1.0) < 0.033; });
  ASSERT_GT(n, 0);
  EXPECT_LE(n, 8);
  EXPECT_EQ(b.diagnostics().cycle.missing, 0u);
  EXPECT_EQ(bus.applied_torque.load(), 31);
}

}  // namespace
}  // namespace active_yoke
