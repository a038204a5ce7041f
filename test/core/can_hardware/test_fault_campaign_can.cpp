// The fault campaign of issue 18, CAN devices, layer 1 ("core"): every CAN-device fault injected against the real
// CanDriveBackend and a VirtualCanDrive + VirtualSensorModule on a hub (sockets, threads), with
//  * where it was injected and what detected it,
//  * the cycles to zero applied torque MEASURED AT THE DRIVE (VirtualCanDrive's torque in effect, never the
//    master's command): the SYNCs on the bus from the fault to the drive's torque being 0, the SYNC that applied
//    the zero included (0: the drive took the torque off by itself before the next SYNC),
//  * whether it is latched (the torque stays off while the node keeps its old enable wish after the cause is gone),
//  * and the recovery, done: the node drops its wish (what DriveSupervisor does at a fault, so `safety/reset` +
//    `hw/enable true` on the ROS side), then enables again, and the drive applies the torque again.
// Every row has a bound; the test fails when the measurement exceeds it. With AY_FAULT_CAMPAIGN_DIR set, each row
// is also written as <id>.can.core.json (the format of docs/safety.md "Fault campaign", scripts/fault_campaign.py).
//
// Deterministic rows: the fault is injected by the device thread when the master's SYNC arrives, before the drive
// and the module take it, so the injected frame reaches the master before that SYNC's TPDOs (the hub keeps a
// peer's order) and the master, which waits for the TPDOs (wide receive window), sees it in that cycle whatever
// the load. Real-time rows (a wall-clock deadline: heartbeats, the drive's RPDO event timer, a stalled loop, a
// killed process) are measured in time from the fault and given as ceil(t / 1 ms) cycles, "deterministic": false,
// with a bound that holds on a loaded 2-core machine.
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "active_yoke/core/can/can_hub.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/can/error_frame.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/can/virtual_sensor_module.h"
#include "active_yoke/core/can_hardware/can_drive_backend.h"
#include "active_yoke/core/can_hardware/loop_watchdog.h"
#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/safety/command_guard.h"  // fault:: bits

namespace active_yoke {
namespace {

using namespace can;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
constexpr double kPeriod = 1e-3;          // [s] the bench's cycle: real-time rows are given in these
constexpr std::int16_t kTorquePm = 31;    // 1 N.m at the yoke = round(1000 / 32) per mille at the drive

// ---------------------------------------------------------------------------------------------------------------
// One row of the campaign table (docs/safety.md "Fault campaign"; format shared with campaign_ros).
struct Row {
  std::string id, fault, injected, detected_by;
  std::optional<int> cycles;  // nullopt: null (the fault never had torque on, or has no torque effect)
  std::optional<int> bound;   // always set (0 for a null row)
  bool deterministic = true;
  bool latched = true;
  std::string recovery;
};

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}
std::string jsonInt(const std::optional<int>& v) { return v ? std::to_string(*v) : "null"; }

// Asserts the bound, then writes the row when AY_FAULT_CAMPAIGN_DIR is set.
void record(const Row& r) {
  if (r.cycles && r.bound) {
    EXPECT_LE(*r.cycles, *r.bound) << r.id << ": " << *r.cycles << " cycles to zero torque at the drive, bound " << *r.bound;
  }
  const char* dir = std::getenv("AY_FAULT_CAMPAIGN_DIR");
  std::printf("fault campaign row %s: cycles_to_zero_torque %s (bound %s), latched %d\n", r.id.c_str(),
              jsonInt(r.cycles).c_str(), jsonInt(r.bound).c_str(), r.latched ? 1 : 0);
  if (!dir || !*dir) return;
  std::string d = dir;
  for (std::size_t i = 1; i <= d.size(); ++i)  // mkdir -p
    if (i == d.size() || d[i] == '/') ::mkdir(d.substr(0, i).c_str(), 0755);
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = std::string("gtest ") + t->test_suite_name() + "." + t->name();
  std::ofstream out(d + "/" + r.id + ".can.core.json");
  out << "{\"id\": " << jsonString(r.id) << ",\n \"fault\": " << jsonString(r.fault)
      << ",\n \"backend\": \"can\",\n \"layout\": \"core\",\n \"injected\": " << jsonString(r.injected)
      << ",\n \"detected_by\": " << jsonString(r.detected_by) << ",\n \"cycles_to_zero_torque\": " << jsonInt(r.cycles)
      << ",\n \"bound_cycles\": " << jsonInt(r.bound) << ",\n \"deterministic\": " << (r.deterministic ? "true" : "false")
      << ",\n \"latched\": " << (r.latched ? "true" : "false") << ",\n \"recovery\": " << jsonString(r.recovery)
      << ",\n \"test\": " << jsonString(test) << " }\n";
  EXPECT_TRUE(out.good()) << "cannot write the row to " << d;
}

int realTimeCycles(double dt) { return static_cast<int>(std::ceil(dt / kPeriod - 1e-6)); }

// ---------------------------------------------------------------------------------------------------------------
// The faults the device thread injects when the master's next SYNC arrives (before the devices take it).
enum class Fault {
  kNone,
  kMark,                  // nothing injected: only the measurement starts (a stalled loop, a killed process)
  kNmtStopDrive,          // 000#0201 from another tool
  kNmtPreopDrive,         // 000#8001
  kNmtStopModule,         // 000#0211
  kNmtPreopModule,        // 000#8011
  kModuleTpdosLost,       // the module stops sending its TPDOs (until cleared)
  kModuleEmcy,            // 091#0050010000000000
  kModuleHeartbeatLost,   // the module's heartbeat stops (until cleared)
  kDriveEmcy,             // a drive fault with its EMCY 0x2310
  kSto,                   // STO / a power-stage cut: operation enabled -> switch on disabled
  kBusOff,                // a bus-off error frame
  kForeignSync,           // a SYNC from a second producer, 20 of them, one per master SYNC
  kDriveTpdosLost,        // the drive's TPDOs lost on the way (until cleared)
  kDriveHeartbeatLost,    // the drive's heartbeat stops (until cleared)
  kSpoofedTpdo,           // a second, different copy of the drive's TPDO1 before the real one, 5 cycles
  kDuplicateTpdo,         // an identical copy of the drive's TPDO1 after the real one, 20 cycles
  kMalformed,             // a short TPDO1 and an unknown COB-ID, 20 cycles
  kMasterFramesLost,      // the master's SYNC and RPDO no longer reach the drive (its TX queue full) until cleared
  kRebootDrive,           // the drive resets (power glitch): boot-up message, pre-operational, its configuration lost
  kRebootModule,          // the same for the sensor module
  kSensorOutOfRange,      // the torque sensor's converter at its end stop 0x7FFF (until cleared)
};

// A hub and, in their own thread, the virtual drive and sensor module with fixed feedback; the measurement at
// the drive is taken in that thread after every frame and every poll.
class CampaignBus {
 public:
  CampaignBus()
      : path_("/tmp/active_yoke_campaign_can_" + std::to_string(::getpid()) + "_" + std::to_string(n_++) + ".can") {
    hub_ = std::make_unique<CanHub>(path_, 4096);
    hub_thread_ = std::thread([this] { hub_->run(); });
  }
  ~CampaignBus() {
    stop_ = true;
    if (dev_thread_.joinable()) dev_thread_.join();
    hub_->stop();
    hub_thread_.join();
  }
  std::function<void(VirtualCanDrive&)> before_power_on;
  void start() {
    dev_thread_ = std::thread([this] { run(); });
    while (!powered_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::string iface() const { return "unix:" + path_; }

  // Injects `f` at the next master SYNC; the measurement starts there.
  void inject(Fault f, bool drive_without_6007 = false) {
    no_6007_ = drive_without_6007;
    inject_syncs_ = -1;
    zero_syncs_ = -1;
    zero_t_ = 0.0;
    torque_back_ = false;
    request_ = static_cast<int>(f);
  }
  bool injected() const { return inject_syncs_.load() >= 0; }
  void waitInjected() {
    const double until = now() + 5.0;
    while (!injected() && now() < until) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  // Ends a lasting fault (the cause is gone).
  void clearCause() { clear_ = true; }
  void waitCleared() {
    while (clear_.load()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }

  // The measurement, at the drive.
  std::int16_t applied() const { return applied_.load(); }
  int state() const { return state_.load(); }
  bool ever_enabled() const { return ever_enabled_.load(); }
  // SYNCs from the fault to zero torque at the drive (the zeroing SYNC included); -1: not zero yet.
  int syncsToZero() const {
    const long long z = zero_syncs_.load();
    return z < 0 ? -1 : static_cast<int>(z - inject_syncs_.load());
  }
  double injectTime() const { return inject_t_.load(); }
  double zeroTime() const { return zero_t_.load(); }
  double lastDriveHeartbeat() const { return last_drive_hb_.load(); }
  double lastModuleHeartbeat() const { return last_module_hb_.load(); }
  double lastRpdoAtDrive() const { return last_rpdo_.load(); }
  double lastMasterHeartbeatAtDrive() const { return last_master_hb_.load(); }
  bool torqueCameBack() const { return torque_back_.load(); }  // nonzero again after the zero
  int faultResetEdges() const { return fault_reset_edges_.load(); }
  int syncs() const { return static_cast<int>(bus_syncs_.load()); }

 private:
  // The devices' sink: the hub connection, with the time of each heartbeat they send and the last TPDO1.
  struct Tap : FrameSink {
    explicit Tap(CanTransport& p, CampaignBus& b) : port(p), bus(b) {}
    bool send(const CanFrame& f) override {
      const std::uint32_t id = frameId(f);
      if (id == heartbeatCobId(1)) bus.last_drive_hb_ = now();
      if (id == heartbeatCobId(17)) bus.last_module_hb_ = now();
      if (id == tpdoCobId(1, 1) && duplicate) {
        port.send(f);  // an identical second copy, before the module's TPDO (within the cycle)
        ++duplicates_sent;
      }
      return port.send(f);
    }
    CanTransport& port;
    CampaignBus& bus;
    bool duplicate = false;
    int duplicates_sent = 0;
  };

  void run() {
    CanTransport port = CanTransport::open(iface());
    Tap tap(port, *this);
    VirtualDriveConfig dc;
    dc.rated_torque_mnm = 320;
    dc.rated_current_ma = 3000;
    VirtualCanDrive drive(dc);
    for (std::uint16_t idx : {0x1400, 0x1800, 0x1801}) drive.od().addInteger(idx, 2, 1, OdAccess::kReadWrite, 0xFF);
    VirtualSensorConfig sc;
    sc.node_id = 17;
    VirtualSensorModule sensor(sc);
    if (before_power_on) before_power_on(drive);
    drive.powerOn(now(), tap);
    sensor.powerOn(now(), tap);
    powered_ = true;
    drive.setFeedback(0, 0, 0);
    sensor.setInputs(80, 1600);  // 0.1 N.m, 0.1 rad
    Fault lasting = Fault::kNone;
    int per_sync_left = 0;
    bool prev_bit7 = false;
    CanFrame f;
    auto feed = [&](const CanFrame& fr) {
      drive.onFrame(fr, now(), tap);
      sensor.onFrame(fr, now(), tap);
    };
    auto measure = [&] {
      const std::int16_t a = drive.state() == DriveState::kOperationEnabled ? drive.appliedTorque() : std::int16_t{0};
      applied_ = a;
      state_ = static_cast<int>(drive.state());
      if (drive.state() == DriveState::kOperationEnabled) ever_enabled_ = true;
      if (inject_syncs_.load() >= 0) {
        if (zero_syncs_.load() < 0 && a == 0) {
          zero_t_ = now();
          zero_syncs_ = bus_syncs_.load();
        } else if (zero_syncs_.load() >= 0 && a != 0) {
          torque_back_ = true;
        }
      }
    };
    while (!stop_) {
      port.waitReadable(1);
      while (port.receive(f) == ReceiveResult::kFrame) {
        const std::uint32_t id = frameId(f);
        const bool sync = id == kSyncCobId && !isErrorFrame(f);
        if (id == heartbeatCobId(0x7F)) last_master_hb_ = now();
        if (sync) {
          const int req = request_.exchange(static_cast<int>(Fault::kNone));
          if (req != static_cast<int>(Fault::kNone)) {
            injectBeforeSync(static_cast<Fault>(req), drive, sensor, tap, feed, lasting, per_sync_left);
            inject_t_ = now();
            inject_syncs_ = bus_syncs_.load();
            measure();
          }
          ++bus_syncs_;
          if (per_sync_left > 0) {
            --per_sync_left;
            beforeEachSync(lasting, tap, feed, drive, sensor);
          }
        }
        if (lasting == Fault::kMasterFramesLost && (sync || id == rpdoCobId(1, 1))) {
          measure();
          continue;  // the master's cycle frames do not reach the drive
        }
        if (id == rpdoCobId(1, 1) && f.can_dlc >= 2) {
          last_rpdo_ = now();
          const bool bit7 = (f.data[0] & 0x80) != 0;
          if (bit7 && !prev_bit7) ++fault_reset_edges_;
          prev_bit7 = bit7;
        }
        tap.duplicate = sync && lasting == Fault::kDuplicateTpdo && per_sync_left > 0;
        feed(f);
        tap.duplicate = false;
        measure();
      }
      if (clear_.load()) {
        if (lasting == Fault::kBusOff) tap.send(makeErrorFrame(CAN_ERR_RESTARTED));  // the bus is back (restart-ms)
        lasting = Fault::kNone;
        per_sync_left = 0;
        drive.setTpdosSuppressed(false);
        drive.setHeartbeatStopped(false);
        sensor.setTpdosSuppressed(false);
        sensor.setHeartbeatStopped(false);
        sensor.setInputs(80, 1600);
        clear_ = false;
      }
      drive.poll(now(), tap);
      sensor.poll(now(), tap);
      measure();
    }
  }

  template <class Feed>
  void injectBeforeSync(Fault fault, VirtualCanDrive& drive, VirtualSensorModule& sensor, Tap& tap, Feed& feed,
                        Fault& lasting, int& per_sync_left) {
    auto foreign = [&](const CanFrame& fr) {  // another tool's frame: on the bus, and the devices take it
      tap.send(fr);
      feed(fr);
    };
    lasting = fault;
    switch (fault) {
      case Fault::kNmtStopDrive:
        if (no_6007_) drive.od().set(0x6007, 0, abort_connection::kNoAction);
        foreign(nmtFrame(NmtCommand::kStop, 1));
        break;
      case Fault::kNmtPreopDrive: foreign(nmtFrame(NmtCommand::kEnterPreOperational, 1)); break;
      case Fault::kNmtStopModule: foreign(nmtFrame(NmtCommand::kStop, 17)); break;
      case Fault::kNmtPreopModule: foreign(nmtFrame(NmtCommand::kEnterPreOperational, 17)); break;
      case Fault::kModuleTpdosLost: sensor.setTpdosSuppressed(true); break;
      case Fault::kModuleHeartbeatLost: sensor.setHeartbeatStopped(true); break;
      case Fault::kModuleEmcy: {
        EmcyMessage m;
        m.node_id = 17;
        m.error_code = 0x5000;  // device hardware
        m.error_register = 0x01;
        tap.send(emcyFrame(m));
        break;
      }
      case Fault::kDriveEmcy: drive.injectFault(0x2310, now(), tap); break;
      case Fault::kSto: drive.cutPowerStage(); break;
      case Fault::kBusOff: tap.send(makeErrorFrame(CAN_ERR_BUSOFF)); break;
      case Fault::kDriveTpdosLost: drive.setTpdosSuppressed(true); break;
      case Fault::kDriveHeartbeatLost: drive.setHeartbeatStopped(true); break;
      case Fault::kForeignSync: per_sync_left = 20; break;
      case Fault::kSpoofedTpdo: per_sync_left = 5; break;
      case Fault::kDuplicateTpdo: per_sync_left = 20; break;
      case Fault::kMalformed: per_sync_left = 20; break;
      case Fault::kRebootDrive: drive.powerOn(now(), tap); break;
      case Fault::kRebootModule: sensor.powerOn(now(), tap); break;
      case Fault::kSensorOutOfRange: sensor.setInputs(32767, 1600); break;
      case Fault::kMasterFramesLost:
      case Fault::kMark:
      case Fault::kNone: break;
    }
  }

  template <class Feed>
  void beforeEachSync(Fault lasting, Tap& tap, Feed& feed, VirtualCanDrive& drive, VirtualSensorModule& sensor) {
    (void)drive;
    (void)sensor;
    switch (lasting) {
      case Fault::kForeignSync: {  // cangen: the devices answer it too (the yoke model would run fast)
        const CanFrame sync = makeFrame(kSyncCobId, {});
        tap.send(sync);
        ++bus_syncs_;
        feed(sync);
        break;
      }
      case Fault::kSpoofedTpdo:  // statusword 0x0218 (fault), torque 0: taken, it would pulse a fault reset
        tap.send(makeFrame(tpdoCobId(1, 1), {0x18, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
        break;
      case Fault::kMalformed:
        tap.send(makeFrame(tpdoCobId(1, 1), {0x37, 0x06, 0x00}));
        tap.send(makeFrame(0x3F0, {1, 2, 3, 4, 5, 6, 7, 8}));
        break;
      default: break;
    }
  }

  static inline int n_ = 0;
  std::string path_;
  std::unique_ptr<CanHub> hub_;
  std::thread hub_thread_, dev_thread_;
  std::atomic<bool> stop_{false}, powered_{false}, clear_{false}, no_6007_{false};
  std::atomic<int> request_{static_cast<int>(Fault::kNone)};
  std::atomic<std::int16_t> applied_{0};
  std::atomic<int> state_{-1};
  std::atomic<bool> ever_enabled_{false}, torque_back_{false};
  std::atomic<long long> bus_syncs_{0}, inject_syncs_{-1}, zero_syncs_{-1};
  std::atomic<double> inject_t_{0.0}, zero_t_{0.0};
  std::atomic<double> last_drive_hb_{0.0}, last_module_hb_{0.0}, last_rpdo_{0.0}, last_master_hb_{0.0};
  std::atomic<int> fault_reset_edges_{0};
};

CanDriveBackendConfig configFor(const std::string& iface, double receive_timeout = 0.2) {
  const BenchConfig bench = loadBenchConfig(kRoot + "/config/bench.yaml");
  const YokeConfig yc = loadYokeConfig(kRoot + "/config/yoke.yaml");
  CanDriveBackendConfig c;
  c.bus = bench.yoke("pilot", "bench.yaml");
  c.bus.can_interface = iface;
  c.bus.boot_timeout = 3.0;
  c.startup_writes = benchDriveStartupWrites(bench, c.bus, yc);
  c.gear_ratio = yc.plant.gear_ratio;
  c.receive_timeout = receive_timeout;  // wide: the master waits for the TPDOs (lockstep-like)
  c.loop_stall_timeout = 0.0;           // as in lockstep; the real-time rows set their own
  c.rpdo_timeout_ms = 0;
  return c;
}

// One cycle of the node: measure, apply (torque, enable wish), advance; paced at about 1 ms.
BackendSample cycle(CanDriveBackend& b, double torque, bool wish) {
  b.measure();
  b.apply(torque, wish);
  b.advance();
  std::this_thread::sleep_for(std::chrono::microseconds(500));
  return b.measure();
}
// Cycles until `done` (after each cycle) or `max`; the number of cycles, -1 if never.
int until(CanDriveBackend& b, double torque, bool wish, int max, const std::function<bool(const BackendSample&)>& done) {
  for (int i = 0; i < max; ++i)
    if (done(cycle(b, torque, wish))) return i + 1;
  return -1;
}

// Enabled with 1 N.m until the drive applies it (at the drive).
void enableAndPush(CanDriveBackend& b, CampaignBus& bus) {
  for (int i = 0; i < 100 && bus.applied() != kTorquePm; ++i) cycle(b, 1.0, true);
  ASSERT_EQ(bus.applied(), kTorquePm) << "not enabled: " << b.measure().fault_text;
  for (int i = 0; i < 3; ++i) cycle(b, 1.0, true);  // a steady cycle before the fault
}

// Keeps the node's old wish for at least `n` cycles and 0.3 s (a silent node makes each cycle wait its receive
// window) after the cause is gone: latched when the drive's torque stayed 0.
bool latchedWhileTheOldWishLasts(CanDriveBackend& b, CampaignBus& bus, int n) {
  bool off = true;
  const double t0 = now();
  for (int i = 0; i < n || now() - t0 < 0.3; ++i) {
    cycle(b, 1.0, true);
    off = off && bus.applied() == 0;
  }
  return off;
}

// The documented recovery: the node drops its wish (DriveSupervisor at the fault: `safety/reset`), the fault
// clears, then one enable (`hw/enable true`) and the drive applies the torque again.
void recover(CanDriveBackend& b, CampaignBus& bus, int max_clear_cycles = 3000) {
  ASSERT_GT(until(b, 0.0, false, max_clear_cycles, [](const BackendSample& s) { return s.fault_bits == 0; }), 0)
      << "the fault did not clear once the wish was dropped: " << b.measure().fault_text;
  EXPECT_EQ(bus.applied(), 0);
  ASSERT_GT(until(b, 1.0, true, 100, [&](const BackendSample&) { return bus.applied() == kTorquePm; }), 0)
      << "a new enable did not bring the torque back at the drive: " << b.measure().fault_text;
}

// Injects a fault while the drive pushes and runs the node (old wish kept) until the drive's torque is 0 and the
// backend shows `bit`; returns the SYNCs to zero at the drive.
int injectAndMeasure(CanDriveBackend& b, CampaignBus& bus, Fault f, std::uint32_t bit, const char* text,
                     int max_cycles = 200, bool no_6007 = false) {
  bus.inject(f, no_6007);
  int n = 0;
  bool named = text == nullptr;
  for (; n < max_cycles && !(bus.injected() && bus.syncsToZero() >= 0 && (b.measure().fault_bits & bit) && named); ++n) {
    const BackendSample s = cycle(b, 1.0, true);
    named = named || std::strstr(s.fault_text, text) != nullptr;  // the cause's text, in the cycle it is seen
  }
  EXPECT_LT(n, max_cycles) << "no zero torque at the drive, no fault bit " << bit << " or no '" << (text ? text : "")
                           << "': " << b.measure().fault_text;
  return bus.syncsToZero();
}

const char* const kRecovery = "the cause gone: the node drops its enable wish (safety/reset), then hw/enable true";
const char* const kRecoveryNmt =
    "the node drops its enable wish (safety/reset): the master sends NMT start and the fault clears at the node's "
    "next operational heartbeat; then hw/enable true";

// A deterministic row whose fault takes the torque off: measured, latched, recovered.
void deterministicRow(Fault f, std::uint32_t bit, const char* text, Row row, double receive_timeout = 0.2,
                      bool lasting = false, bool no_6007 = false) {
  CampaignBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface(), receive_timeout));
  enableAndPush(b, bus);
  row.cycles = injectAndMeasure(b, bus, f, bit, text, 200, no_6007);
  if (lasting) {
    bus.clearCause();
    bus.waitCleared();
  }
  row.latched = latchedWhileTheOldWishLasts(b, bus, 5) && !bus.torqueCameBack();
  EXPECT_TRUE(row.latched) << row.id << ": the torque came back while the node kept its old wish";
  recover(b, bus);
  record(row);
}

// ---------------------------------------------------------------------------------------------------------------
// Issue 18 item 3: the drive.

TEST(FaultCampaignCan, NmtStopDrive) {
  deterministicRow(Fault::kNmtStopDrive, fault::kDrive, "NMT stop",
                   {"nmt_stop_drive", "an NMT stop of the drive from another tool (000#0201)", "the bus (another tool)",
                    "NmtWatch (the NMT command on the bus); the drive's own 0x6007 reaction to NMT stop", {}, 2, true,
                    true, kRecoveryNmt});
}

TEST(FaultCampaignCan, NmtStopDriveWithoutA6007Reaction) {
  deterministicRow(Fault::kNmtStopDrive, fault::kDrive, "NMT stop",
                   {"nmt_stop_drive_no_6007",
                    "an NMT stop of a drive that has no 0x6007 reaction to it (keeps pushing when stopped): the "
                    "master alone takes the torque off (NMT pre-operational, SDO 0x6040 = 0)",
                    "the bus (another tool)", "NmtWatch (the NMT command on the bus)", {}, 2, true, true, kRecoveryNmt},
                   0.2, false, true);
}

TEST(FaultCampaignCan, NmtPreOperationalDrive) {
  deterministicRow(Fault::kNmtPreopDrive, fault::kDrive, "pre-operational",
                   {"nmt_preop_drive", "an NMT enter-pre-operational of the drive from another tool (000#8001)",
                    "the bus (another tool)", "NmtWatch (the NMT command on the bus)", {}, 2, true, true, kRecoveryNmt});
}

// Issue 18 item 2: STO / a power stage cut. The drive takes the torque off itself; what matters is that it is
// not walked back to operation enabled on the old wish.
TEST(FaultCampaignCan, StoPowerStageCut) {
  deterministicRow(Fault::kSto, fault::kDrive, "left operation enabled by itself",
                   {"sto_drive", "STO / an E-stop cutting only the power stage (operation enabled -> switch on disabled, no fault)",
                    "the drive (VirtualCanDrive::cutPowerStage)",
                    "Cia402Supervisor (an exit from operation enabled the master did not ask for)", {}, 0, true, true,
                    kRecovery});
}

TEST(FaultCampaignCan, DriveEmcy) {
  deterministicRow(Fault::kDriveEmcy, fault::kDrive, "0x2310",
                   {"emcy_drive", "a drive fault with its EMCY 0x2310 (continuous over-current)", "the drive",
                    "the EMCY frame (decodeEmcy) and the statusword's fault bit", {}, 2, true, true,
                    "the node drops its enable wish (safety/reset): one fault-reset edge, EMCY 0x0000; then hw/enable true"});
}

TEST(FaultCampaignCan, BusOff) {
  deterministicRow(Fault::kBusOff, fault::kDrive, "bus-off",
                   {"bus_off", "a bus-off error frame (SocketCAN CAN_ERR_BUSOFF)", "the bus (error frame)",
                    "CanDriveBackend (decodeErrorFrame: fatal)", {}, 2, true, true,
                    "the bus back ('controller restarted' error frame, restart-ms); the node drops its wish (safety/reset), then hw/enable true"},
                   0.2, true);
}

TEST(FaultCampaignCan, SecondSyncProducer) {
  deterministicRow(Fault::kForeignSync, fault::kDrive, "did not send",
                   {"foreign_sync", "a second SYNC producer on the bus (another master, cangen 080#)",
                    "the bus (another tool): 20 SYNCs, one before each master SYNC",
                    "CanDriveBackend (a SYNC received is never this master's own); the foreign SYNCs are counted too (2 master cycles)",
                    {}, 4, true, true,
                    "0.1 s after the last foreign SYNC the fault clears once the node drops its wish (safety/reset); then hw/enable true"},
                   0.2, true);
}

// The hub or the bus losing frames (issue 18 item 5 is the hub's own fix, test_can_hub): what the master does
// when the drive's TPDOs stop arriving.
TEST(FaultCampaignCan, DriveTpdosLost) {
  deterministicRow(Fault::kDriveTpdosLost, fault::kDrive, "no TPDO from drive node 1",
                   {"frames_lost_drive_tpdos", "the drive's TPDOs lost on the way (a hub or bus losing frames)",
                    "the drive's side of the bus", "SyncCycle (10 cycles in a row without the drive's TPDOs)", {}, 11,
                    true, true, kRecovery},
                   0.02, true);
}

// Issue 18 item 4: the sensor module.

TEST(FaultCampaignCan, NmtStopModule) {
  deterministicRow(Fault::kNmtStopModule, fault::kSensor, "node 17: NMT stop",
                   {"nmt_stop_module", "an NMT stop of the sensor module from another tool (000#0211)",
                    "the bus (another tool)", "NmtWatch of the module (the NMT command on the bus): FAULT_SENSOR", {}, 2,
                    true, true, kRecoveryNmt},
                   0.02);
}

TEST(FaultCampaignCan, NmtPreOperationalModule) {
  deterministicRow(Fault::kNmtPreopModule, fault::kSensor, "node 17",
                   {"nmt_preop_module", "an NMT enter-pre-operational of the sensor module from another tool (000#8011)",
                    "the bus (another tool)", "NmtWatch of the module (the NMT command on the bus): FAULT_SENSOR", {}, 2,
                    true, true, kRecoveryNmt},
                   0.02);
}

TEST(FaultCampaignCan, ModuleTpdosLost) {
  deterministicRow(Fault::kModuleTpdosLost, fault::kSensor, "no TPDO from sensor module node 17",
                   {"module_tpdos_lost", "the sensor module's TPDOs lost (a frozen module: theta_y and C_mes would freeze)",
                    "the module", "SyncCycle (10 cycles in a row without the module's TPDOs): FAULT_SENSOR", {}, 11, true,
                    true, kRecovery},
                   0.02, true);
}

TEST(FaultCampaignCan, ModuleEmcy) {
  deterministicRow(Fault::kModuleEmcy, fault::kSensor, "node 17 EMCY 0x5000",
                   {"emcy_module", "an EMCY of the sensor module (0x5000 device hardware)", "the module",
                    "the EMCY frame of node 17: FAULT_SENSOR", {}, 2, true, true, kRecovery});
}

// A sensor value out of range (CiA 401 end stop 0x7FFF): FAULT_SENSOR.
TEST(FaultCampaignCan, SensorOutOfRange) {
  deterministicRow(Fault::kSensorOutOfRange, fault::kSensor, "torque sensor out of range",
                   {"sensor_out_of_range", "the torque sensor's converter at its end stop (0x7FFF: over-range)",
                    "the module (its analogue input)", "AnalogInput (CiA 401 range and end stops): FAULT_SENSOR", {}, 2,
                    true, true, kRecovery},
                   0.2, true);
}

// Issue 18 item 8: a reboot names the node, and only a restart of the hardware node brings it back (the node lost
// its configuration: PDO mapping, 0x6007, 0x1016, limits).
void rebootRow(Fault f, const char* text, Row row) {
  CampaignBus bus;
  bus.start();
  auto b = std::make_unique<CanDriveBackend>(configFor(bus.iface(), 0.02));
  enableAndPush(*b, bus);
  row.cycles = injectAndMeasure(*b, bus, f, fault::kDrive, text);
  row.latched = latchedWhileTheOldWishLasts(*b, bus, 5);
  EXPECT_TRUE(row.latched);
  // Dropping the wish is not enough: the fault stays (never cleared without a restart).
  EXPECT_EQ(until(*b, 0.0, false, 30, [](const BackendSample& s) { return s.fault_bits == 0; }), -1)
      << "a rebooted node's fault cleared without a restart of the hardware node";
  b.reset();  // the hardware node restarted: configures the node again
  b = std::make_unique<CanDriveBackend>(configFor(bus.iface()));
  enableAndPush(*b, bus);
  record(row);
}

TEST(FaultCampaignCan, DriveReboot) {
  rebootRow(Fault::kRebootDrive, "drive node 1 on",
            {"reboot_drive", "the drive resets by itself (a power glitch): boot-up, pre-operational, configuration lost",
             "the drive", "HeartbeatConsumer (a boot-up message after start-up): FAULT_DRIVE naming the node", {}, 2,
             true, true, "restart the hardware node (it configures the node again), then hw/enable true"});
}

TEST(FaultCampaignCan, ModuleReboot) {
  rebootRow(Fault::kRebootModule, "sensor module node 17 on",
            {"reboot_module", "the sensor module resets by itself: boot-up, pre-operational (its TPDOs stop)",
             "the module", "HeartbeatConsumer (a boot-up message after start-up): FAULT_DRIVE naming the module", {}, 2,
             true, true, "restart the hardware node (it configures the module again), then hw/enable true"});
}

// Issue 18 item 8 (texts), found while measuring: the cause's own text must stay on hw/state while the cause lasts.
// It was replaced one cycle after the fault by the generic "drive node 1 is disabled by the CAN backend ...
// although the node asks for torque: enable again" (the backend drops the enable request at every fault, and that
// branch wrote its text last), so an operator read "enable again" while the bus was still off or the drive's
// heartbeat still missing.
TEST(FaultCampaignCan, TheCausesTextStaysWhileTheCauseLasts) {
  {
    CampaignBus bus;
    bus.start();
    CanDriveBackend b(configFor(bus.iface()));
    enableAndPush(b, bus);
    injectAndMeasure(b, bus, Fault::kBusOff, fault::kDrive, "bus-off");
    for (int i = 0; i < 20; ++i) {
      const BackendSample s = cycle(b, 1.0, true);
      EXPECT_NE(std::strstr(s.fault_text, "bus-off"), nullptr) << "cycle " << i << " after the fault: " << s.fault_text;
    }
  }
  CampaignBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  enableAndPush(b, bus);
  bus.inject(Fault::kDriveHeartbeatLost);
  const double t0 = now();
  while (!(b.measure().fault_bits & fault::kDrive) && now() - t0 < 2.0) cycle(b, 1.0, true);
  for (int i = 0; i < 20; ++i) {
    const BackendSample s = cycle(b, 1.0, true);
    EXPECT_NE(std::strstr(s.fault_text, "drive node 1 heartbeat lost"), nullptr) << "cycle " << i << ": " << s.fault_text;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Faults with no torque effect: counted and ignored, the drive keeps applying the command, no fault bit.

void noEffectRow(Fault f, Row row, const std::function<void(const CanDiagnostics&, const CanDiagnostics&)>& check) {
  CampaignBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface(), 0.02));
  enableAndPush(b, bus);
  const CanDiagnostics before = b.diagnostics();
  const int edges = bus.faultResetEdges();
  bus.inject(f);
  bool steady = true;
  for (int i = 0; i < 40; ++i) {
    const BackendSample s = cycle(b, 1.0, true);
    EXPECT_EQ(s.fault_bits, 0u) << row.id << " cycle " << i << ": " << s.fault_text;
    steady = steady && bus.applied() == kTorquePm && s.fault_bits == 0;
  }
  EXPECT_TRUE(bus.injected());
  EXPECT_TRUE(steady) << row.id << ": the drive's torque changed";
  EXPECT_EQ(bus.syncsToZero(), -1) << "the torque went to zero at the drive";
  EXPECT_EQ(bus.faultResetEdges(), edges) << "the master pulsed fault reset at a healthy drive";
  cycle(b, 1.0, true);
  check(before, b.diagnostics());
  row.cycles.reset();  // null: no zero-torque reaction to measure (none needed, or never on)
  row.bound = 0;
  row.latched = false;
  record(row);
}

TEST(FaultCampaignCan, MalformedFrames) {
  noEffectRow(Fault::kMalformed,
              {"malformed_frames", "malformed frames: a 3-byte drive TPDO1 and an unknown COB-ID (0x3F0), 20 cycles",
               "the bus", "PdoCodec / CanDriveBackend: counted in 'malformed / unknown frames ignored', no torque effect",
               {}, {}, true, false, "none needed"},
              [](const CanDiagnostics& a, const CanDiagnostics& b) {
                EXPECT_GE(b.malformed_ignored - a.malformed_ignored, 40u);
              });
}

TEST(FaultCampaignCan, SpoofedTpdo) {
  noEffectRow(Fault::kSpoofedTpdo,
              {"spoofed_tpdo",
               "a second, different copy of the drive's TPDO1 in a cycle (a spoofer: statusword 0x0218 fault, torque 0), "
               "5 cycles",
               "the bus (another tool)",
               "SyncCycle: counted in 'conflicting TPDO copies', the cycle keeps the last good values, no fault reset "
               "pulsed (10 in a row would be the missing-TPDO fault)",
               {}, {}, true, false, "none needed"},
              [](const CanDiagnostics& a, const CanDiagnostics& b) { EXPECT_EQ(b.cycle.conflicting - a.cycle.conflicting, 5u); });
}

TEST(FaultCampaignCan, DuplicateTpdo) {
  noEffectRow(Fault::kDuplicateTpdo,
              {"duplicate_tpdo", "an identical second copy of the drive's TPDO1 in each of 20 cycles", "the bus",
               "SyncCycle: counted as duplicates, ignored", {}, {}, true, false, "none needed"},
              [](const CanDiagnostics& a, const CanDiagnostics& b) {
                // 19 copies sent; under load a copy read after the cycle's deadline is counted late instead, and a
                // late TPDO of the cycle before meeting its successor adds one: counted, never a conflict.
                EXPECT_GE(b.cycle.duplicates - a.cycle.duplicates, 10u);
                EXPECT_EQ(b.cycle.conflicting, a.cycle.conflicting);
              });
}

// ---------------------------------------------------------------------------------------------------------------
// Start-up: the torque is never on. The node stops naming the object; once fixed, a restart brings it up.

void startupRow(const std::function<void(VirtualCanDrive&)>& fault, const char* expect, Row row) {
  {
    CampaignBus bus;
    bus.before_power_on = fault;
    bus.start();
    try {
      CanDriveBackend b(configFor(bus.iface()));
      ADD_FAILURE() << "expected the start-up to fail";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not enabled"), std::string::npos) << e.what();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    EXPECT_FALSE(bus.ever_enabled()) << "the drive was enabled";
  }
  CampaignBus healthy;  // the cause fixed, the hardware node restarted
  healthy.start();
  CanDriveBackend b(configFor(healthy.iface()));
  enableAndPush(b, healthy);
  row.cycles.reset();  // null: no zero-torque reaction to measure (none needed, or never on)
  row.bound = 0;
  row.latched = true;
  record(row);
}

TEST(FaultCampaignCan, StartupSdoAbort) {
  startupRow([](VirtualCanDrive& d) { d.sdoServer().setAbort(0x6060, 0, 0x06090030); }, "0x6060:00",
             {"startup_sdo_abort", "an SDO abort at start-up (0x6060:00, 0x06090030 invalid value)", "the drive (SDO server)",
              "SdoSequence: the start-up stops naming node, object and abort text; the drive never enabled", {}, {}, true,
              true, "fix the drive or bench.yaml, restart the hardware node, hw/enable true"});
}

TEST(FaultCampaignCan, StartupSdoTimeout) {
  startupRow([](VirtualCanDrive& d) { d.sdoServer().setSilent(true); }, "timed out",
             {"startup_sdo_timeout", "no SDO answer at start-up (the drive silent)", "the drive (SDO server)",
              "SdoClient timeout: the start-up stops naming node and object; the drive never enabled", {}, {}, true, true,
              "fix the drive or the bus, restart the hardware node, hw/enable true"});
}

// ---------------------------------------------------------------------------------------------------------------
// Real-time rows: wall-clock deadlines, measured in time and given as 1 ms cycles.

TEST(FaultCampaignCan, DriveHeartbeatLost) {
  CampaignBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  enableAndPush(b, bus);
  bus.inject(Fault::kDriveHeartbeatLost);
  const double t0 = now();
  bool named = false;
  while (!(bus.syncsToZero() >= 0 && named) && now() - t0 < 2.0) {
    const BackendSample s = cycle(b, 1.0, true);
    named = named || std::strstr(s.fault_text, "drive node 1 heartbeat lost") != nullptr;
  }
  ASSERT_GE(bus.syncsToZero(), 0) << "the drive still pushes 2 s after its heartbeat stopped";
  EXPECT_TRUE(named) << b.measure().fault_text;
  // From the drive's last heartbeat: heartbeat_timeout 0.3 s, then one cycle to apply the disable.
  const double dt = bus.zeroTime() - bus.lastDriveHeartbeat();
  EXPECT_GE(dt, 0.3 - 0.002);
  bus.clearCause();
  bus.waitCleared();
  Row row{"heartbeat_lost_drive", "the drive's heartbeat stops (its heartbeat_timeout 0.3 s, three 100 ms periods)",
          "the drive", "HeartbeatConsumer of the drive (no heartbeat for heartbeat_timeout): FAULT_DRIVE",
          realTimeCycles(dt), 400, false, true, "the heartbeat back; the node drops its wish (safety/reset), then hw/enable true"};
  row.latched = latchedWhileTheOldWishLasts(b, bus, 5);
  EXPECT_TRUE(row.latched);
  recover(b, bus);
  record(row);
}

TEST(FaultCampaignCan, ModuleHeartbeatLost) {
  CampaignBus bus;
  bus.start();
  CanDriveBackend b(configFor(bus.iface()));
  enableAndPush(b, bus);
  bus.inject(Fault::kModuleHeartbeatLost);
  const double t0 = now();
  bool named = false;
  while (!(bus.syncsToZero() >= 0 && named) && now() - t0 < 2.0) {
    const BackendSample s = cycle(b, 1.0, true);
    named = named || ((s.fault_bits & fault::kSensor) && std::strstr(s.fault_text, "node 17 heartbeat lost") != nullptr);
  }
  ASSERT_GE(bus.syncsToZero(), 0) << "the drive still pushes 2 s after the module's heartbeat stopped";
  EXPECT_TRUE(named) << b.measure().fault_text;
  const double dt = bus.zeroTime() - bus.lastModuleHeartbeat();
  EXPECT_GE(dt, 0.3 - 0.002);
  bus.clearCause();
  bus.waitCleared();
  Row row{"heartbeat_lost_module", "the sensor module's heartbeat stops (heartbeat_timeout 0.3 s)", "the module",
          "HeartbeatConsumer of the module: FAULT_SENSOR", realTimeCycles(dt), 400, false, true,
          "the heartbeat back; the node drops its wish (safety/reset), then hw/enable true"};
  row.latched = latchedWhileTheOldWishLasts(b, bus, 5);
  EXPECT_TRUE(row.latched);
  recover(b, bus);
  record(row);
}

// TX queue full on the master's port, lasting: its SYNC and RPDO no longer reach the drive (the heartbeat thread's
// own connection still does). The drive's RPDO event timer 0x1400:05 takes the torque off by itself.
TEST(FaultCampaignCan, TxQueueFullMasterFramesLost) {
  CampaignBus bus;
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface(), 0.02);
  c.rpdo_timeout_ms = 150;  // wider than on the bench (50 ms) so a loaded host cannot trip it before the fault
  c.bus.drive.eds_file = kRoot + "/config/eds/virtual_cia402_drive.eds";  // 0x1400:05 is in the EDS
  CanDriveBackend b(c);
  enableAndPush(b, bus);
  bus.inject(Fault::kMasterFramesLost);
  const double t0 = now();
  while (!(bus.syncsToZero() >= 0 && (b.measure().fault_bits & fault::kDrive)) && now() - t0 < 3.0) cycle(b, 1.0, true);
  ASSERT_GE(bus.syncsToZero(), 0) << "the drive still pushes 3 s after the master's frames stopped reaching it";
  EXPECT_NE(b.measure().fault_bits & fault::kDrive, 0u);
  const double dt = bus.zeroTime() - bus.lastRpdoAtDrive();
  EXPECT_GE(dt, 0.15 - 0.002);
  bus.clearCause();
  bus.waitCleared();
  Row row{"tx_queue_full", "the master's TX queue full, lasting: its SYNCs and RPDOs no longer reach the drive",
          "the master's port (the drive hears none of its cycle frames)",
          "the drive's RPDO event timer 0x1400:05 (EMCY 0x8250, 0x6007 quick stop); the master: no TPDO for 10 cycles",
          realTimeCycles(dt), 200, false, true, kRecovery};
  row.latched = latchedWhileTheOldWishLasts(b, bus, 5);
  EXPECT_TRUE(row.latched);
  recover(b, bus);
  record(row);
}

// Issue 18 item 1 on sockets and threads: the loop stops for 0.5 s while the process and its heartbeat thread live.
TEST(FaultCampaignCan, LoopStallRealTime) {
  CampaignBus bus;
  bus.start();
  CanDriveBackendConfig c = configFor(bus.iface());
  c.loop_stall_timeout = 0.1;  // wider than on the bench (0.02 s) so a loaded host cannot trip it early
  c.rpdo_timeout_ms = 150;
  c.bus.drive.eds_file = kRoot + "/config/eds/virtual_cia402_drive.eds";
  CanDriveBackend b(c);
  enableAndPush(b, bus);
  bus.inject(Fault::kMark);  // measurement armed from here...
  cycle(b, 1.0, true);       // ...at the loop's last cycle
  bus.waitInjected();
  const double t_stall = now();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_GE(bus.syncsToZero(), 0) << "the drive still pushes after a 0.5 s stall of the loop";
  const double dt = bus.zeroTime() - t_stall;
  EXPECT_GT(dt, 0.1 - 0.01);
  ASSERT_GT(until(b, 1.0, true, 5, [](const BackendSample& s) { return (s.fault_bits & fault::kDrive) != 0; }), 0);
  EXPECT_NE(std::strstr(b.measure().fault_text, "control loop stalled"), nullptr) << b.measure().fault_text;
  Row row{"loop_stall_realtime", "the loop stops advancing for 0.5 s while the process lives (sockets, threads)",
          "the hardware loop thread (sleeps)",
          "LoopWatchdog (heartbeat thread: no loop cycle for loop_stall_timeout 0.1 s here): heartbeat off, SDO 0x6040 = 0",
          realTimeCycles(dt), 205, false, true, "the loop resumes: FAULT_DRIVE; the node drops its wish (safety/reset), then hw/enable true"};
  row.latched = latchedWhileTheOldWishLasts(b, bus, 5);
  EXPECT_TRUE(row.latched);
  recover(b, bus);
  record(row);
}

// The process killed (SIGKILL): the drive's consumer of the master's heartbeat (0x1016, 300 ms) and its 0x6007.
// The master runs in a child process (fork), as the hardware node would.
TEST(FaultCampaignCan, ProcessKilled) {
  CampaignBus bus;
  bus.start();
  const std::string iface = bus.iface();
  const CanDriveBackendConfig c = configFor(iface);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the hardware node: enable, push 1 N.m, forever
    try {
      CanDriveBackend b(c);
      for (;;) cycle(b, 1.0, true);
    } catch (...) {
    }
    ::_exit(3);
  }
  const double t0 = now();
  while (bus.applied() != kTorquePm && now() - t0 < 10.0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(bus.applied(), kTorquePm) << "the child never enabled the drive";
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  bus.inject(Fault::kMark);
  bus.waitInjected();
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  const double t_kill = now();
  while (bus.syncsToZero() < 0 && now() - t_kill < 2.0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_GE(bus.syncsToZero(), 0) << "the drive still pushes 2 s after its master was killed";
  const double dt = bus.zeroTime() - bus.lastMasterHeartbeatAtDrive();
  EXPECT_GE(dt, 0.3 - 0.002) << "before the consumer time";
  EXPECT_EQ(bus.state(), static_cast<int>(DriveState::kQuickStopActive));
  // Recovery: a new hardware node (restart) enables again.
  CanDriveBackend b(configFor(iface));
  enableAndPush(b, bus);
  record({"process_killed", "the hardware node's process killed (SIGKILL) while the drive pushes",
          "the hardware node's process", "the drive's consumer of the master's heartbeat 0x1016 (300 ms) and its 0x6007 quick stop",
          realTimeCycles(dt), 350, false, true, "restart the hardware node (respawn or the launch), then hw/enable true"});
}

// ---------------------------------------------------------------------------------------------------------------
// Issue 18 item 1 in explicit time (deterministic): the loop stalls while the heartbeat thread polls every 5 ms,
// as the hardware node's, with the bench's loop_stall_timeout (20 ms) and the drive's RPDO event timer (50 ms).

struct Queue : FrameSink {
  std::deque<CanFrame> frames;
  bool send(const CanFrame& f) override {
    frames.push_back(f);
    return true;
  }
};

TEST(FaultCampaignCan, LoopStallExplicitTime) {
  const double stall_timeout = 0.02, poll = 0.005;
  LoopWatchdog watchdog(LoopWatchdogConfig{0x7F, 0.05, 1, stall_timeout});
  VirtualCanDrive drive;
  Queue to_drive, to_master;
  Cia402Supervisor supervisor;
  double t = 0.0;
  drive.od().set(0x6060, 0, kModeCyclicSynchronousTorque);
  drive.od().set(0x6007, 0, abort_connection::kQuickStop);
  drive.od().set(0x1016, 1, (0x7Fu << 16) | 300u);
  drive.od().set(0x1400, 5, 50);
  drive.powerOn(t, to_master);
  drive.onFrame(nmtFrame(NmtCommand::kStart, 1), t, to_master);
  supervisor.requestEnable();
  auto deliver = [&] {
    while (!to_drive.frames.empty()) {
      drive.onFrame(to_drive.frames.front(), t, to_master);
      to_drive.frames.pop_front();
    }
    to_master.frames.clear();
  };
  double next_poll = 0.0;
  int loop_cycles = 0;
  // Each 0.1 ms: the loop's cycle on every 1 ms while it runs; the heartbeat thread's poll every 5 ms.
  auto step = [&](bool loop_runs) {
    for (int i = 0; i < 10; ++i) {
      if (i == 0 && loop_runs) {
        to_drive.send(makeFrame(kSyncCobId, {}));
        deliver();
        const std::uint16_t cw = supervisor.update(drive.statusword(), static_cast<std::int8_t>(drive.od().get(0x6061)));
        std::uint8_t d[4];
        putU16(d, cw);
        putU16(d + 2, static_cast<std::uint16_t>(supervisor.torqueActive() ? kTorquePm : 0));
        to_drive.send(makeFrame(rpdoCobId(1, 1), d, 4));
        watchdog.beat();
        watchdog.arm();
        ++loop_cycles;
      }
      t += 1e-4;
      if (t >= next_poll - 1e-12) {
        watchdog.poll(t, to_drive);
        next_poll += poll;
      }
      deliver();
      drive.poll(t, to_master);
      deliver();
    }
  };
  for (int i = 0; i < 100; ++i) step(true);
  ASSERT_EQ(drive.appliedTorque(), kTorquePm);
  const double t_last = t - 1e-3;  // the loop's last cycle: at the start of the last step
  int ms = 0;
  for (; ms < 500 && !(drive.state() != DriveState::kOperationEnabled || drive.appliedTorque() == 0); ++ms) step(false);
  ASSERT_LT(ms, 500) << "the drive still pushes after a 0.5 s stall";
  const double dt = t - t_last;
  EXPECT_GT(dt, stall_timeout);
  for (int i = 0; i < 400; ++i) step(false);
  EXPECT_NE(drive.state(), DriveState::kOperationEnabled);
  // The loop resumes: no torque on the old enable (the backend reports FAULT_DRIVE, CanDriveBackend's part), and
  // the supervisor walks up again only on a new request.
  supervisor.requestDisable();
  for (int i = 0; i < 10; ++i) step(true);
  EXPECT_EQ(drive.appliedTorque(), 0);
  supervisor.requestEnable();
  for (int i = 0; i < 20; ++i) step(true);
  EXPECT_EQ(drive.appliedTorque(), kTorquePm);
  record({"loop_stall", "the loop stops advancing for 0.5 s while the process lives (explicit time, heartbeat thread polling every 5 ms)",
          "the hardware loop thread", "LoopWatchdog (no loop cycle for loop_stall_timeout 20 ms): heartbeat off, SDO 0x6040 = 0; the drive's RPDO event timer 50 ms as the second path",
          realTimeCycles(dt), 25, true, true, "the loop resumes: FAULT_DRIVE; the node drops its wish (safety/reset), then hw/enable true"});
}

}  // namespace
}  // namespace active_yoke
