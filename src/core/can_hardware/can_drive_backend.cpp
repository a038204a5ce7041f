#include "active_yoke/core/can_hardware/can_drive_backend.h"

#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/eds.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/can/error_frame.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/safety/command_guard.h"

namespace active_yoke {

using namespace can;

namespace {

double monotonicS() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Waits until `fd` is readable or the monotonic time `deadline_s` passes (sub-millisecond resolution).
bool waitUntil(int fd, double deadline_s) {
  const double left = deadline_s - monotonicS();
  if (left <= 0.0) return false;
  pollfd p{fd, POLLIN, 0};
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(left);
  ts.tv_nsec = static_cast<long>((left - static_cast<double>(ts.tv_sec)) * 1e9);
  return ::ppoll(&p, 1, &ts, nullptr) > 0;
}

DriveScaling withGear(DriveScaling s, double gear) {
  s.gear_ratio = gear;
  return s;
}

std::string where(const CanDriveBackendConfig& c) {
  return "yoke " + c.bus.yoke + " on " + c.bus.can_interface;
}

// A hub started by the same launch may not listen yet: retry a unix: bus until `timeout_s`; SocketCAN at once.
CanTransport openBus(const std::string& can_interface, double timeout_s) {
  const double until = monotonicS() + timeout_s;
  for (;;) {
    try {
      return CanTransport::open(can_interface);
    } catch (const std::runtime_error&) {
      if (can_interface.compare(0, 5, "unix:") != 0 || monotonicS() > until) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace

CanDriveBackend::CanDriveBackend(const CanDriveBackendConfig& config)
    : c_(config),
      units_(withGear(config.bus.drive.scaling, config.gear_ratio)),
      torque_in_(config.bus.sensor.torque),
      pot_in_(config.bus.sensor.potentiometer),
      drive_hb_(config.bus.drive.node_id, config.bus.drive.heartbeat_ms * 1e-3, config.bus.drive.heartbeat_timeout),
      sensor_hb_(config.bus.sensor.node_id, config.bus.sensor.heartbeat_ms * 1e-3,
                 config.bus.sensor.heartbeat_timeout),
      drive_nmt_(config.bus.drive.node_id, true),
      sensor_nmt_(config.bus.sensor.node_id, false),
      sdo_(config.bus.drive.node_id, config.bus.sdo_timeout),
      watchdog_(LoopWatchdogConfig{config.master_node_id, config.master_heartbeat_ms * 1e-3, config.bus.drive.node_id,
                                   config.loop_stall_timeout}) {
  // Lockstep turns the loop watchdog and the drive's RPDO deadline off: never on a real drive.
  if (c_.lockstep && c_.bus.can_interface.compare(0, 5, "unix:") != 0)
    throw std::invalid_argument(where(c_) + ": can_interface = '" + c_.bus.can_interface + "': lockstep "
                                "(/active_yoke/lockstep true) is refused on a real CAN interface; it is for the virtual "
                                "bench (unix:<path>) only");
  if (c_.lockstep && (c_.loop_stall_timeout > 0.0 || c_.rpdo_timeout_ms > 0))
    throw std::invalid_argument(where(c_) + ": lockstep with loop_stall_timeout = " +
                                std::to_string(c_.loop_stall_timeout) + " s and rpdo_timeout_ms = " +
                                std::to_string(c_.rpdo_timeout_ms) + ": both must be 0 in lockstep (the loop waits "
                                "for /clock there, which the watchdog would take for a stall)");
  std::vector<PdoConfig> tpdos = c_.bus.drive.tpdos;
  tpdos.insert(tpdos.end(), c_.bus.sensor.tpdos.begin(), c_.bus.sensor.tpdos.end());
  cycle_ = std::make_unique<SyncCycle>(compilePdoSet(tpdos), compilePdoSet(c_.bus.drive.rpdos));
  for (std::size_t i = 0; i < cycle_->tpdoCount(); ++i) {
    const PdoCodec& p = cycle_->tpdo(i);
    const bool is_drive = i < c_.bus.drive.tpdos.size();
    (is_drive ? drive_mask_ : sensor_mask_) |= 1u << i;
    const std::pair<const char*, Slot*> slots[] = {
        {"statusword", &statusword_}, {"mode_display", &mode_},       {"position_actual", &position_},
        {"velocity_actual", &velocity_}, {"torque_actual", &torque_actual_}, {"current_actual", &current_},
        {"torque_sensor", &torque_sensor_}, {"potentiometer", &pot_}};
    for (const auto& s : slots) {
      const int f = p.fieldIndex(s.first);
      if (f >= 0) *s.second = Slot{static_cast<int>(i), f};
    }
  }
  for (std::size_t i = 0; i < cycle_->rpdoCount(); ++i) {
    const int cw = cycle_->rpdo(i).fieldIndex("controlword");
    const int tq = cycle_->rpdo(i).fieldIndex("target_torque");
    if (cw >= 0 && tq >= 0) {
      rpdo_index_ = static_cast<int>(i);
      rpdo_cw_field_ = cw;
      rpdo_torque_field_ = tq;
    }
  }
  if (statusword_.pdo < 0 || mode_.pdo < 0 || position_.pdo < 0 || torque_actual_.pdo < 0 || current_.pdo < 0 ||
      torque_sensor_.pdo < 0 || pot_.pdo < 0 || cycle_->rpdo(rpdo_index_).fieldIndex("controlword") < 0)
    throw std::invalid_argument(where(c_) + ": the PDO mapping lacks a required field (config/bench.yaml)");
  receive_window_ = c_.receive_timeout > 0.0 ? c_.receive_timeout : c_.bus.receive_deadline;
  // The drive's own deadline on the command RPDO (CiA 301 event timer of RPDO i = 0x1400 + i, sub 5): written
  // last, so that the RPDO only starts to be watched once the drive is configured.
  if (c_.rpdo_timeout_ms > 0)
    c_.startup_writes.push_back(SdoWrite{static_cast<std::uint16_t>(0x1400 + rpdo_index_), 5, 2, c_.rpdo_timeout_ms,
                                         "RPDO event timer: the drive's deadline on the master's command [ms]"});
  // The drive's EDS, before any frame: every object the start-up writes or the PDOs map must be there.
  // The drive's identity 0x1018: bench.yaml's drive.identity, each sub it leaves out from the EDS's DefaultValue.
  drive_identity_ = c_.bus.drive.identity;
  static const char* const kIdentityKeys[4] = {"vendor_id", "product_code", "revision", "serial_number"};
  for (int i = 0; i < 4; ++i)
    drive_identity_source_[i] = "yokes." + c_.bus.yoke + ".drive.identity." + kIdentityKeys[i];
  if (!c_.bus.drive.eds_file.empty()) {
    const Eds eds = Eds::load(c_.bus.drive.eds_file);
    const DeviceIdentity from_eds = identityFromEds(eds);
    for (int i = 0; i < 4; ++i)
      if (!drive_identity_.expected[i] && from_eds.expected[i])
        drive_identity_source_[i] = "DefaultValue of [1018sub" + std::to_string(i + 1) + "] in " + c_.bus.drive.eds_file;
    drive_identity_ = drive_identity_.orElse(from_eds);
    const auto problems = checkAgainstEds(eds, c_.bus.drive.node_id, c_.startup_writes,
                                          c_.bus.drive.tpdos, c_.bus.drive.rpdos);
    if (!problems.empty()) {
      std::string m = where(c_) + ": the configuration does not fit the drive's EDS (drive.eds_file):";
      for (const auto& p : problems) m += "\n  " + p;
      throw std::runtime_error(m + "\nthe drive was not enabled");
    }
  }
  const double background = heartbeatBitsPerSecond(c_.bus.drive.heartbeat_ms * 1e-3) +
                            heartbeatBitsPerSecond(c_.bus.sensor.heartbeat_ms * 1e-3) +
                            heartbeatBitsPerSecond(c_.master_heartbeat_ms * 1e-3);
  load_ = estimateBusLoad(*cycle_, 1.0 / c_.sample_period, c_.bus.bitrate, background);
  port_ = openBus(c_.bus.can_interface, c_.bus.boot_timeout);
  hb_running_ = true;
  hb_thread_ = std::thread(&CanDriveBackend::heartbeatLoop, this);
  try {
    startUp();
  } catch (...) {
    hb_running_ = false;
    hb_thread_.join();
    throw;
  }
}

CanDriveBackend::~CanDriveBackend() {
  if (port_.isOpen() && !starting_) {
    // Normal stop: zero torque and the drive disabled, applied at a SYNC, before the heartbeat stops.
    for (int i = 0; i < 3; ++i) {
      sendCommand(controlword::kDisableVoltage.apply(cia402_.controlword()), 0.0);
      cycle_->beginCycle(port_);
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    port_.send(nmtFrame(NmtCommand::kEnterPreOperational, c_.bus.drive.node_id));
    port_.send(nmtFrame(NmtCommand::kEnterPreOperational, c_.bus.sensor.node_id));
  }
  hb_running_ = false;
  if (hb_thread_.joinable()) hb_thread_.join();
}

namespace {

// Counts what the bus refused, and whether the last frame was refused, so that a failing heartbeat connection is
// loud: a fault of every cycle while it refuses, until a frame is sent again (a fault of the cycle).
struct CountingSink : FrameSink {
  FrameSink& out;
  std::atomic<std::uint64_t>& failures;
  std::atomic<bool>& refusing;
  CountingSink(FrameSink& o, std::atomic<std::uint64_t>& f, std::atomic<bool>& r) : out(o), failures(f), refusing(r) {}
  bool send(const CanFrame& frame) override {
    const bool ok = out.send(frame);
    if (!ok) failures.fetch_add(1, std::memory_order_relaxed);
    refusing.store(!ok, std::memory_order_release);
    return ok;
  }
};

}  // namespace

void CanDriveBackend::heartbeatLoop() {
  if (c_.heartbeat_priority > 0) {  // at the loop's priority: a busy host must not starve the heartbeat
    sched_param sp{};
    sp.sched_priority = c_.heartbeat_priority;
    hb_priority_error_.store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp), std::memory_order_release);
  }
  CanTransport hb;
  try {
    hb = openBus(c_.bus.can_interface, 1.0);
  } catch (const std::exception&) {
    hb_bus_failed_.store(true, std::memory_order_release);  // loud: a drive fault from the next cycle on
    return;
  }
  CountingSink sink(hb, hb_send_failures_, hb_refusing_);
  CanFrame f;
  while (hb_running_.load(std::memory_order_relaxed)) {
    watchdog_.poll(monotonicS(), sink);  // the heartbeat while the loop advances; the drive disabled when it stalls
    for (;;) {  // this connection only sends; what the bus delivers to it is discarded
      const ReceiveResult r = hb.receive(f);
      if (r == ReceiveResult::kClosed) {
        hb_bus_failed_.store(true, std::memory_order_release);
        return;
      }
      if (r != ReceiveResult::kFrame) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void CanDriveBackend::startUp() {
  const double t0 = monotonicS();
  const BenchDriveConfig& d = c_.bus.drive;
  const BenchSensorConfig& s = c_.bus.sensor;
  SdoClient* active_sdo = nullptr;
  auto pump = [&](double until_s) {
    waitUntil(port_.fd(), until_s);
    CanFrame f;
    while (port_.receive(f) == ReceiveResult::kFrame) {
      const double now = monotonicS();
      if (active_sdo && active_sdo->onFrame(f, now, port_)) continue;
      handleFrame(f, now);
    }
  };
  SdoClient sensor_sdo(s.node_id, c_.bus.sdo_timeout);
  // 1. Both nodes present: a heartbeat or boot-up, or (a node whose 0x1017 is 0 and that was powered before the
  //    master sends neither) an answer to an SDO upload of 0x1000, sent once a heartbeat period has passed
  //    without one. Retried every sdo_timeout until boot_timeout.
  SdoClient* probe[2] = {&sdo_, &sensor_sdo};
  HeartbeatConsumer* hbs[2] = {&drive_hb_, &sensor_hb_};
  const double probe_after[2] = {1.5e-3 * d.heartbeat_ms, 1.5e-3 * s.heartbeat_ms};
  bool answered[2] = {false, false};
  auto present = [&](int i) { return hbs[i]->status() == HeartbeatStatus::kAlive || answered[i]; };
  auto pumpProbes = [&](double until_s) {
    waitUntil(port_.fd(), until_s);
    CanFrame f;
    while (port_.receive(f) == ReceiveResult::kFrame) {
      const double now = monotonicS();
      if (sdo_.onFrame(f, now, port_) || sensor_sdo.onFrame(f, now, port_)) continue;
      handleFrame(f, now);
    }
  };
  while ((!present(0) || !present(1)) && monotonicS() - t0 < c_.bus.boot_timeout) {
    const double now = monotonicS();
    for (int i = 0; i < 2; ++i) {
      SdoClient& p = *probe[i];
      if (p.state() == SdoState::kDone) answered[i] = true;
      if (present(i) || p.busy() || now - t0 < probe_after[i]) continue;
      p.startUpload(0x1000, 0, now, port_);
    }
    pumpProbes(monotonicS() + 0.005);
    sdo_.poll(monotonicS(), port_);
    sensor_sdo.poll(monotonicS(), port_);
    drive_hb_.poll(monotonicS());
    sensor_hb_.poll(monotonicS());
    for (int i = 0; i < 2; ++i)
      if (probe[i]->state() == SdoState::kDone) answered[i] = true;
  }
  if (!present(0) || !present(1)) {
    char buf[240];
    const bool drive_missing = !present(0);
    std::snprintf(buf, sizeof buf, "%s: node %u (%s): neither a heartbeat nor an SDO answer (0x1000) within "
                  "boot_timeout = %.3g s", where(c_).c_str(), drive_missing ? d.node_id : s.node_id,
                  drive_missing ? "drive" : "sensor module", c_.bus.boot_timeout);
    throw std::runtime_error(buf);
  }
  for (int i = 0; i < 2; ++i)
    while (probe[i]->busy()) {  // a probe still out: let it end (answer or timeout) before the next request
      pumpProbes(monotonicS() + 0.002);
      probe[i]->poll(monotonicS(), port_);
    }
  drive_hb_.takeBootUp();
  sensor_hb_.takeBootUp();
  // 1b. Identity: the device type 0x1000 of each node (CiA 402 drive; CiA 401 module with analogue inputs).
  auto deviceType = [&](SdoClient& client, std::uint8_t node, const char* what) {
    client.startUpload(0x1000, 0, monotonicS(), port_);
    while (client.busy()) {
      pumpProbes(monotonicS() + 0.002);
      client.poll(monotonicS(), port_);
    }
    if (client.state() != SdoState::kDone) {
      char why[200];
      client.describe(why, sizeof why);
      throw std::runtime_error(where(c_) + ": " + what + " start-up configuration failed: " + why +
                               " (device type 0x1000:00, node " + std::to_string(node) + "); the drive was not enabled");
    }
    return client.valueU32();
  };
  checkIdentity(deviceType(sdo_, d.node_id, "drive"), deviceType(sensor_sdo, s.node_id, "sensor module"));
  // 1c. Identity 0x1018 (vendor ID, product code, revision, serial) where the configuration or the EDS gives it.
  {
    std::string sensor_source[4];
    static const char* const kKeys[4] = {"vendor_id", "product_code", "revision", "serial_number"};
    for (int i = 0; i < 4; ++i) sensor_source[i] = "yokes." + c_.bus.yoke + ".sensor.identity." + kKeys[i];
    const std::function<void()> pumpOnce = [&] { pumpProbes(monotonicS() + 0.002); };
    const std::string problems = identityProblems(sdo_, d.node_id, drive_identity_, drive_identity_source_, pumpOnce) +
                                 identityProblems(sensor_sdo, s.node_id, s.identity, sensor_source, pumpOnce);
    if (!problems.empty())
      throw std::runtime_error(where(c_) + ": the devices on the bus are not the configured ones (identity 0x1018):" +
                               problems + "\nthe drive was not enabled");
  }
  // 2. Configuration by SDO, in pre-operational.
  port_.send(nmtFrame(NmtCommand::kEnterPreOperational, d.node_id));
  port_.send(nmtFrame(NmtCommand::kEnterPreOperational, s.node_id));
  auto runSequence = [&](SdoClient& client, const std::vector<SdoWrite>& writes, const char* what) {
    SdoSequence seq(client, writes);
    active_sdo = &client;
    while (seq.poll(monotonicS(), port_)) pump(monotonicS() + 0.002);
    active_sdo = nullptr;
    if (seq.failed())
      throw std::runtime_error(where(c_) + ": " + what + " start-up configuration failed: " + seq.error() +
                               "; the drive was not enabled");
  };
  validateSdoWrites(c_.startup_writes);
  runSequence(sdo_, c_.startup_writes, "drive");
  // Read back: the PDO mapping and the safety writes (limits, 0x6007, 0x1016, the RPDO deadline) took effect. A
  // drive that acknowledges a write and keeps another value (a clamped limit, a read-only copy) stops the start-up.
  for (const SdoWrite& w : c_.startup_writes) {
    sdo_.startUpload(w.index, w.sub_index, monotonicS(), port_);
    active_sdo = &sdo_;
    while (sdo_.busy()) {
      pump(monotonicS() + 0.002);
      sdo_.poll(monotonicS(), port_);
    }
    active_sdo = nullptr;
    const std::uint32_t mask = w.size >= 4 ? 0xFFFFFFFFu : ((1u << (8 * w.size)) - 1u);
    char buf[300];
    if (sdo_.state() != SdoState::kDone) {
      char why[200];
      sdo_.describe(why, sizeof why);
      std::snprintf(buf, sizeof buf, "%s: drive start-up read-back failed: %s (%s); the drive was not enabled",
                    where(c_).c_str(), why, w.what.c_str());
      throw std::runtime_error(buf);
    }
    if ((sdo_.valueU32() & mask) != (w.value & mask)) {
      std::snprintf(buf, sizeof buf, "%s: node %u 0x%04X:%02X (%s): written %u, read back %u; the drive was not "
                    "enabled", where(c_).c_str(), d.node_id, w.index, w.sub_index, w.what.c_str(), w.value & mask,
                    sdo_.valueU32() & mask);
      throw std::runtime_error(buf);
    }
  }
  // A CiA 301 heartbeat consumer starts with the first heartbeat it receives after 0x1016 is set. The producer
  // thread's next one may come a whole period later, after the drive is already enabled: a master that died in
  // that window would leave the drive running. One heartbeat now, on this connection and so in order before
  // NMT start, arms the drive's consumer (and its 0x6007 reaction) before it can ever be enabled.
  port_.send(heartbeatFrame(c_.master_node_id, NmtState::kOperational));
  // The module's heartbeat time from the configuration first (so it is watched even if it was 0), then its list.
  std::vector<SdoWrite> sensor_writes{{0x1017, 0, 2, s.heartbeat_ms, "producer heartbeat time"}};
  sensor_writes.insert(sensor_writes.end(), s.startup_sdo.begin(), s.startup_sdo.end());
  runSequence(sensor_sdo, sensor_writes, "sensor module");
  // 3. Operational; the first SYNCs give sample 0 and confirm the mode (0x6061 in the TPDO).
  port_.send(nmtFrame(NmtCommand::kStart, d.node_id));
  port_.send(nmtFrame(NmtCommand::kStart, s.node_id));
  // Three heartbeat periods for a heartbeat that crossed the start on the bus to be followed by an operational one.
  drive_nmt_.arm(drive_hb_, monotonicS(), 3e-3 * d.heartbeat_ms + 0.05);
  sensor_nmt_.arm(sensor_hb_, monotonicS(), 3e-3 * s.heartbeat_ms + 0.05);
  bool ok = false;
  for (int attempt = 0; attempt < 20 && !ok; ++attempt) {
    sendCommand(controlword::kDisableVoltage.apply(0), 0.0);
    cycle_->beginCycle(port_);
    const double until = monotonicS() + std::max(receive_window_, 0.05);
    while (!cycle_->allArrived() && monotonicS() < until) pump(until);
    ok = cycle_->endReceive() == (drive_mask_ | sensor_mask_);
  }
  if (!ok) throw std::runtime_error(where(c_) + ": no TPDOs from the drive or the sensor module after NMT start");
  const int mode = static_cast<int>(cycle_->values(mode_.pdo)[mode_.field]);
  if (mode != kModeCyclicSynchronousTorque) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: node %u 0x6061:00 modes of operation display = %d after 0x6060:00 = 10: "
                  "the drive does not confirm cyclic synchronous torque; the drive was not enabled",
                  where(c_).c_str(), d.node_id, mode);
    throw std::runtime_error(buf);
  }
  starting_ = false;
  k_ = 0;
  decodeSample();
}

void CanDriveBackend::checkIdentity(std::uint32_t drive_type, std::uint32_t sensor_type) const {
  // CiA 301 0x1000: bits 0..15 the device profile number, bits 16..31 additional information (CiA 401: bit 2 of
  // it (bit 18) = analogue inputs).
  std::string m;
  char buf[240];
  if ((drive_type & 0xFFFF) != 402) {
    std::snprintf(buf, sizeof buf, "\n  node %u 0x1000:00 device type = 0x%08X: profile %u, not CiA 402 (drive)",
                  c_.bus.drive.node_id, drive_type, drive_type & 0xFFFF);
    m += buf;
  }
  if ((sensor_type & 0xFFFF) != 401 || (sensor_type & (1u << 18)) == 0) {
    std::snprintf(buf, sizeof buf, "\n  node %u 0x1000:00 device type = 0x%08X: not a CiA 401 module with "
                  "analogue inputs (expected profile 401 and bit 18 set, e.g. 0x00040191)", c_.bus.sensor.node_id,
                  sensor_type);
    m += buf;
  }
  if (!m.empty())
    throw std::runtime_error(where(c_) + ": the devices on the bus are not the configured ones (config/bench.yaml "
                             "node_id):" + m + "\nthe drive was not enabled");
}

std::string CanDriveBackend::identityProblems(SdoClient& client, std::uint8_t node, const DeviceIdentity& id,
                                              const std::string (&source)[4], const std::function<void()>& pump) {
  std::string m;
  for (unsigned sub = 1; sub <= 4; ++sub) {
    if (!id.expected[sub - 1]) continue;
    client.startUpload(0x1018, static_cast<std::uint8_t>(sub), monotonicS(), port_);
    while (client.busy()) {
      pump();
      client.poll(monotonicS(), port_);
    }
    if (client.state() != SdoState::kDone) {
      char why[200], buf[400];
      client.describe(why, sizeof why);
      std::snprintf(buf, sizeof buf, "\n  node %u 0x1018:%02X (%s) could not be read: %s; expected 0x%08X (%s)", node,
                    sub, identityFieldName(sub), why, *id.expected[sub - 1], source[sub - 1].c_str());
      m += buf;
      continue;
    }
    const std::string wrong = identityMismatch(node, sub, client.valueU32(), id, source[sub - 1]);
    if (!wrong.empty()) m += "\n  " + wrong;
  }
  return m;
}

void CanDriveBackend::sendCommand(std::uint16_t controlword, double torque) {
  rpdo_values_[rpdo_cw_field_] = controlword;
  bool saturated = false;
  rpdo_values_[rpdo_torque_field_] = units_.targetTorque(torque, &saturated);
  cycle_->sendRpdo(static_cast<std::size_t>(rpdo_index_), rpdo_values_, cycle_->rpdo(rpdo_index_).fieldCount(),
                   port_);
}

void CanDriveBackend::raise(std::uint32_t bit, const char* text) {
  latched_ |= bit;
  if (!fault_active_ || std::strncmp(fault_text_, text, sizeof fault_text_) != 0) {
    std::snprintf(fault_text_, sizeof fault_text_, "%s", text);
  }
  fault_active_ = true;
}

void CanDriveBackend::handleFrame(const CanFrame& f, double now_s) {
  if (isErrorFrame(f)) {
    CanErrorInfo info;
    decodeErrorFrame(f, info);
    if (info.fatal()) {
      bus_off_ = true;
      char buf[120];
      char text[160];
      std::snprintf(text, sizeof text, "CAN %s on %s: zero torque, drive disabled",
                    describeErrorFrame(f, buf, sizeof buf), c_.bus.can_interface.c_str());
      raise(fault::kDrive, text);
    } else if (info.restarted || info.back_to_active) {
      bus_off_ = false;  // the bus is back; torque still needs a new enable
    }
    return;
  }
  if (cycle_->onFrame(f) != FrameUse::kNotPdo) return;
  if (drive_hb_.onFrame(f, now_s) || sensor_hb_.onFrame(f, now_s)) return;
  EmcyMessage m;
  if (decodeEmcy(f, m)) {
    const bool drive = m.node_id == c_.bus.drive.node_id;
    if (!drive && m.node_id != c_.bus.sensor.node_id) return;
    bool& latch = drive ? emcy_latched_ : sensor_emcy_latched_;
    if (m.isErrorReset()) {
      latch = false;
      return;
    }
    ++emcy_count_;
    latch = true;
    char buf[160];
    raise(drive ? fault::kDrive : fault::kSensor, describeEmcy(m, buf, sizeof buf));
    return;
  }
  if (drive_nmt_.onFrame(f) | sensor_nmt_.onFrame(f)) return;  // an NMT command: never this master's own
  const std::uint32_t id = frameId(f);
  if (id == kSyncCobId && !isRemote(f) && !isExtended(f) && f.len <= 1) {
    // The master never receives its own frames: this SYNC came from a second producer, whose SYNCs make the
    // drive and the module run (and sample) at the wrong rate.
    ++foreign_syncs_;
    last_foreign_sync_s_ = now_s;
    return;
  }
  std::uint8_t node = 0;
  NmtState st;
  if (decodeHeartbeat(f, node, st)) return;  // the master's own, or another node's
  if (id == 0 || id == kSyncCobId || (id >= 0x580 && id <= 0x67F)) return;  // NMT, SYNC, SDO traffic
  ++malformed_;  // a frame of no service this master knows (unknown COB-ID, wrong DLC): ignored, counted
}

void CanDriveBackend::drain() {
  CanFrame f;
  while (port_.receive(f) == ReceiveResult::kFrame) handleFrame(f, monotonicS());
}

void CanDriveBackend::collect(double deadline_s) {
  CanFrame f;
  while (!cycle_->allArrived()) {
    if (!waitUntil(port_.fd(), deadline_s)) break;
    while (port_.receive(f) == ReceiveResult::kFrame) handleFrame(f, monotonicS());
  }
  // Frames that came with the last TPDO (EMCY, heartbeats) are taken now, not a cycle late.
  while (port_.receive(f) == ReceiveResult::kFrame) handleFrame(f, monotonicS());
}

void CanDriveBackend::decodeSample() {
  auto v = [&](const Slot& s) { return cycle_->values(s.pdo)[s.field]; };
  const double now = monotonicS();
  std::uint32_t bits = 0;
  char text[160];
  text[0] = '\0';
  sample_.cycle = k_;
  sample_.t = static_cast<double>(k_) * c_.sample_period;
  sample_.theta_m = units_.positionFromDrive(static_cast<std::int32_t>(v(position_)));
  sample_.omega_m = velocity_.pdo >= 0 ? units_.velocityFromDrive(static_cast<std::int32_t>(v(velocity_))) : 0.0;
  sample_.torque_applied = units_.torqueFromDrive(static_cast<std::int16_t>(v(torque_actual_)));
  sample_.motor_current = units_.currentFromDrive(static_cast<std::int16_t>(v(current_)));
  const AnalogReading tq = torque_in_.convert(static_cast<std::int16_t>(v(torque_sensor_)));
  const AnalogReading pot = pot_in_.convert(static_cast<std::int16_t>(v(pot_)));
  sample_.torque_measured = tq.value;
  sample_.theta_y = pot.value;

  const std::uint16_t sw = static_cast<std::uint16_t>(v(statusword_));
  const DriveState ds = driveStateFromStatusword(sw);
  const bool faulted = ds == DriveState::kFault || ds == DriveState::kFaultReactionActive;
  if (!faulted) reset_requested_ = false;
  if (was_faulted_ && !faulted) emcy_latched_ = false;  // reset done: the EMCY's cause is gone
  // An EMCY that left the drive out of fault (a warning, a quick stop by 0x6007, an RPDO timeout) and is never
  // followed by "error reset" must not lock the yoke until a restart: the latch holds while the node still
  // wishes the drive enabled (so the old wish is never taken again) and is released once it has dropped it;
  // torque then needs a new enable, as after every fault.
  if (emcy_latched_ && !faulted && !enable_wish_) emcy_latched_ = false;
  if (sensor_emcy_latched_ && !enable_wish_) sensor_emcy_latched_ = false;
  was_faulted_ = faulted;

  if (faulted || emcy_latched_) {
    bits |= fault::kDrive;
    if (!emcy_latched_) std::snprintf(text, sizeof text, "drive node %u in %s (statusword 0x%04X)",
                                      c_.bus.drive.node_id, driveStateName(ds), sw);
  }
  if (sensor_emcy_latched_) bits |= fault::kSensor;
  if (drive_hb_.poll(now) == HeartbeatStatus::kLost) {
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "drive node %u heartbeat lost (none for %.3f s)", c_.bus.drive.node_id,
                  drive_hb_.deadlineS());
  }
  if (sensor_hb_.poll(now) == HeartbeatStatus::kLost) {
    bits |= fault::kSensor;
    std::snprintf(text, sizeof text, "sensor module node %u heartbeat lost (none for %.3f s)",
                  c_.bus.sensor.node_id, sensor_hb_.deadlineS());
  }
  const bool drive_boot = drive_hb_.takeBootUp();
  const bool sensor_boot = sensor_hb_.takeBootUp();
  if (drive_boot || sensor_boot) {
    if (!rebooted_) rebooted_node_ = drive_boot ? c_.bus.drive.node_id : c_.bus.sensor.node_id;
    rebooted_ = true;
  }
  if (rebooted_) {
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "%s node %u on %s rebooted (boot-up seen): restart the hardware node to "
                  "configure it again", rebooted_node_ == c_.bus.drive.node_id ? "drive" : "sensor module",
                  rebooted_node_, c_.bus.can_interface.c_str());
  }
  if (bus_off_) bits |= fault::kDrive;
  if (now - last_foreign_sync_s_ < 0.1) {  // for 0.1 s after the last foreign SYNC
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "a SYNC on %s that this master did not send (%llu so far): a second SYNC "
                  "producer on the bus (two masters?): zero torque, drive disabled", c_.bus.can_interface.c_str(),
                  static_cast<unsigned long long>(foreign_syncs_));
  }
  // NMT: a node out of operational takes no PDO; the watch takes the drive's torque off by NMT + SDO, and restarts
  // the node once the node dropped its enable wish (never after a reboot: it lost its configuration).
  const bool may_restart = !enable_wish_ && !rebooted_;
  // A rebooted node is pre-operational too; its reboot text (a restart is needed) is the one the operator must read.
  if (drive_nmt_.update(drive_hb_, may_restart, now, port_)) {
    bits |= fault::kDrive;
    if (!rebooted_) std::snprintf(text, sizeof text, "drive %.150s", drive_nmt_.text());
  }
  if (sensor_nmt_.update(sensor_hb_, may_restart, now, port_)) {
    bits |= fault::kSensor;
    if (!rebooted_) std::snprintf(text, sizeof text, "sensor module %.140s", sensor_nmt_.text());
  }
  // The drive left operation enabled by itself: a fault while the node still wishes it enabled (the old wish is
  // never taken again; a new enable walks the normal path).
  if (cia402_.unexpectedExit() && enable_wish_) {
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "drive node %u: %s", c_.bus.drive.node_id, cia402_.unexpectedExitReason());
  } else if (enable_wish_ && !cia402_.enableRequested() && !starting_) {
    // Issue 18 item 13: any other way the enable was dropped here (a mode change, a fault already cleared):
    // the node must never show DRIVE_ENABLED for a limp drive, and one new enable must bring it back.
    // Only when no cause is present: every fault drops the enable request, and this text written over the
    // cause's ("enable again" while the bus is still off) misled the operator (FaultCampaignCan.TheCausesText...).
    if (bits == 0)
      std::snprintf(text, sizeof text, "drive node %u is disabled by the CAN backend (%s, 0x6061 %s) although the "
                    "node asks for torque: enable again", c_.bus.drive.node_id, driveStateName(cia402_.state()),
                    cia402_.modeConfirmed() ? "confirmed" : "not the target mode");
    bits |= fault::kDrive;
  }
  const std::uint64_t hb_failures = hb_send_failures_.load(std::memory_order_relaxed);
  // While the bus refuses them (not only in the cycle a refusal was counted: HeartbeatBusFailure.Refused...), so
  // that the cause's text stays until a heartbeat is sent again.
  const bool hb_refusing = hb_refusing_.load(std::memory_order_acquire);
  if (hb_bus_failed_.load(std::memory_order_acquire) || hb_refusing || hb_failures != hb_send_failures_seen_) {
    hb_send_failures_seen_ = hb_failures;
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "the master's heartbeat thread %s on %s: the drive's consumer will stop it",
                  hb_bus_failed_.load() ? "lost its connection" : "could not send", c_.bus.can_interface.c_str());
  }
  const std::uint64_t stalls = watchdog_.trips();
  if (stalls != watchdog_trips_seen_) {  // one cycle of FAULT_DRIVE: the drive comes back only by a new enable
    watchdog_trips_seen_ = stalls;
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "the control loop stalled for %.3f s (> loop_stall_timeout %.3f s): the "
                  "watchdog stopped the master heartbeat and disabled drive node %u by SDO (0x6040 = 0)",
                  watchdog_.lastStallS(), c_.loop_stall_timeout, c_.bus.drive.node_id);
  }
  if (drive_missing_run_ >= c_.missing_cycles_fault) {
    bits |= fault::kDrive;
    std::snprintf(text, sizeof text, "no TPDO from drive node %u for %d cycles", c_.bus.drive.node_id,
                  drive_missing_run_);
  }
  // A frozen module (TPDOs lost, its NMT stopped) would leave theta_y and C_mes at their last values.
  if (sensor_missing_run_ >= c_.missing_cycles_fault) {
    bits |= fault::kSensor;
    std::snprintf(text, sizeof text, "no TPDO from sensor module node %u for %d cycles: theta_y and the torque "
                  "sensor are frozen", c_.bus.sensor.node_id, sensor_missing_run_);
  }
  if (!tq.in_range || !pot.in_range) {
    bits |= fault::kSensor;
    std::snprintf(text, sizeof text, "%s out of range: %.4g (allowed %.4g .. %.4g)",
                  !tq.in_range ? "torque sensor" : "potentiometer", !tq.in_range ? tq.value : pot.value,
                  !tq.in_range ? torque_in_.config().min : pot_in_.config().min,
                  !tq.in_range ? torque_in_.config().max : pot_in_.config().max);
  }
  if (text[0] != '\0') raise(bits, text);
  if (bits != 0) {
    latched_ |= bits;
    fault_active_ = true;
  } else {
    fault_active_ = false;
  }
  // On any fault: zero torque and the drive disabled now, by the backend itself.
  if (bits != 0) cia402_.requestDisable();
  // One fault reset per fault entry, only while the node has the drive disabled (torque needs a new enable).
  if (faulted && !enable_wish_ && !reset_requested_) {
    cia402_.requestFaultReset();
    reset_requested_ = true;
  }
  sample_.fault_bits = bits;
  sample_.fault_text = bits != 0 ? fault_text_ : "";
  sample_.publish = true;
  publishDiagnostics();
}

BackendSample CanDriveBackend::measure() { return sample_; }

void CanDriveBackend::apply(double torque, bool drive_enabled) {
  if (drive_enabled && !enable_wish_ && sample_.fault_bits == 0) {
    cia402_.requestEnable();
    if (c_.tare_on_enable)
      torque_in_.tare(static_cast<std::int16_t>(cycle_->values(torque_sensor_.pdo)[torque_sensor_.field]));
  }
  if (!drive_enabled && enable_wish_) cia402_.requestDisable();
  // A wish while faulted is not taken: the node must send a new one once the cause is gone.
  enable_wish_ = drive_enabled && (enable_wish_ || sample_.fault_bits == 0);
  torque_ = std::isfinite(torque) ? torque : 0.0;
}

void CanDriveBackend::advance() {
  drain();  // late TPDOs, heartbeats and EMCY since the receive deadline
  const std::uint16_t sw = static_cast<std::uint16_t>(cycle_->values(statusword_.pdo)[statusword_.field]);
  const std::int8_t mode = static_cast<std::int8_t>(cycle_->values(mode_.pdo)[mode_.field]);
  const std::uint16_t cw = cia402_.update(sw, mode);
  const bool torque_on = enable_wish_ && sample_.fault_bits == 0 && cia402_.torqueActive();
  sendCommand(cw, torque_on ? torque_ : 0.0);
  cycle_->beginCycle(port_);
  collect(monotonicS() + receive_window_);
  const std::uint32_t arrived = cycle_->endReceive();
  drive_missing_run_ = (arrived & drive_mask_) == drive_mask_ ? 0 : drive_missing_run_ + 1;
  sensor_missing_run_ = (arrived & sensor_mask_) == sensor_mask_ ? 0 : sensor_missing_run_ + 1;
  ++k_;
  if (k_ == 1) watchdog_.arm();  // from the first cycle on, not from start-up (the loop may start later)
  watchdog_.beat();
  decodeSample();
}

void CanDriveBackend::publishDiagnostics() {
  std::unique_lock<std::mutex> lock(diag_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the diagnostics thread is copying: next cycle
  diag_.transport = port_.counters();
  diag_.cycle = cycle_->counters();
  diag_.emcy = emcy_count_;
  diag_.loop_stalls = watchdog_trips_seen_;
  diag_.foreign_syncs = foreign_syncs_;
  diag_.heartbeat_send_failures = hb_send_failures_seen_;
  diag_.heartbeat_priority_error = hb_priority_error_.load(std::memory_order_relaxed);
  diag_.foreign_nmt = drive_nmt_.foreignCommands() + sensor_nmt_.foreignCommands();
  diag_.heartbeat_losses = drive_hb_.lostEvents() + sensor_hb_.lostEvents();
  diag_.malformed_ignored = malformed_ + cycle_->counters().malformed;
  diag_.load = load_;
  diag_.bitrate = c_.bus.bitrate;
  std::snprintf(diag_.drive_state, sizeof diag_.drive_state, "%s", driveStateName(cia402_.state()));
  std::memcpy(diag_.fault_text, fault_text_, sizeof diag_.fault_text);
  diag_.fault_active = fault_active_;
}

CanDiagnostics CanDriveBackend::diagnostics() const {
  std::lock_guard<std::mutex> lock(diag_mutex_);
  return diag_;
}

}  // namespace active_yoke
