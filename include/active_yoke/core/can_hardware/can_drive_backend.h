// The hardware node's CAN backend: one yoke's CiA 402 drive (cyclic synchronous torque) and CiA 401 sensor
// module on one bus, behind the same HardwareBackend interface as the simulated plant.
//
// Start-up (constructor, off the cycle): waits for both nodes' heartbeat, NMT pre-operational, runs the start-up
// SDO writes (the drive model's list, then mode 10, 0x6007 quick stop, 0x1016, 0x6072/0x6073), NMT start, and
// one SYNC so that sample 0 exists. The drive is never enabled here. A failure throws std::runtime_error naming
// the node ID, the object index:subindex and the abort text or the timeout.
//
// Per cycle (allocation-free, never waits on an SDO):
//   measure()  the sample of the last SYNC, decoded (torque_applied and motor_current as the drive reports them)
//   apply()    stores the torque and the enable wish (CiA 402 controlword through Cia402Supervisor)
//   advance()  reads what arrived since, sends the RPDO then SYNC, collects that SYNC's TPDOs until the receive
//              deadline (late / missing counted, the cycle goes on)
// Faults (FAULT_DRIVE with a decoded cause in fault_text): EMCY, drive fault state, drive heartbeat lost, bus-off,
// a reboot of the drive, TPDOs missing for several cycles; FAULT_SENSOR: a CiA 401 value out of range, the
// module's heartbeat lost. On any fault the backend itself commands zero torque and disables the drive; torque
// comes back only after a new enable wish (a rising edge of drive_enabled) once the cause is gone.
//
// The master's heartbeat is produced by its own thread on its own connection to the bus, and stops when the
// process dies: the drive then quick-stops by itself (0x6007). In real time it is tied to the loop
// (LoopWatchdog, loop_stall_timeout): a loop that stops advancing silences it and the watchdog disables the drive
// by SDO; the drive's own RPDO deadline (0x1400:05 = rpdo_timeout_ms) is a third, independent path. In lockstep
// both are off (the loop waits for /clock as long as the clock source likes).
// The destructor commands zero torque, disables the drive and stops the nodes' PDOs.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "active_yoke/core/can/bus_load.h"
#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/cia401.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/heartbeat.h"
#include "active_yoke/core/can/nmt_watch.h"
#include "active_yoke/core/can/sdo_sequence.h"
#include "active_yoke/core/can/sync_cycle.h"
#include "active_yoke/core/can_hardware/loop_watchdog.h"
#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/hardware/hardware_backend.h"

namespace active_yoke {

struct CanDriveBackendConfig {
  BenchYokeConfig bus;                        // from config/bench.yaml (can_interface possibly overridden)
  std::uint8_t master_node_id = 0x7F;
  std::uint16_t master_heartbeat_ms = 50;     // [ms]
  std::vector<can::SdoWrite> startup_writes;  // benchDriveStartupWrites()
  double gear_ratio = 100.0;                  // config/yoke.yaml plant.gear_ratio [-]
  double sample_period = 1e-3;                // [s]
  double receive_timeout = 0.0;               // [s] wall: if > 0, replaces bus.receive_deadline (lockstep)
  bool tare_on_enable = false;                // tare the torque sensor at each enable (config/yoke.yaml)
  int missing_cycles_fault = 10;              // consecutive cycles without the drive's TPDOs -> FAULT_DRIVE
  // Issue 18 item 1 (docs/can.md "the loop watchdog"); both 0 in lockstep.
  double loop_stall_timeout = 0.02;           // [s] no loop cycle for this long: heartbeat off, drive disabled by SDO
  std::uint16_t rpdo_timeout_ms = 50;         // [ms] 0x1400+i:05 of the drive's command RPDO (event timer); 0: off
  int heartbeat_priority = 0;                 // SCHED_FIFO priority of the heartbeat thread (the loop's); 0: normal
  // Lockstep (the loop waits for /clock): refused on a real CAN interface, only a unix:<path> hub (issue 18); there
  // the loop watchdog and the drive's RPDO deadline must be off (0), as they cannot tell a wait from a stall.
  bool lockstep = false;
};

// What /diagnostics shows; copied out of the cycle without blocking it.
struct CanDiagnostics {
  can::CanCounters transport;
  can::CycleCounters cycle;
  std::uint64_t emcy = 0;
  std::uint64_t loop_stalls = 0;       // times the loop watchdog took the drive down
  std::uint64_t foreign_syncs = 0;     // SYNCs this master did not send (a second SYNC producer)
  std::uint64_t heartbeat_send_failures = 0;  // master heartbeats the bus refused
  int heartbeat_priority_error = 0;    // errno of setting the heartbeat thread's SCHED_FIFO priority (0: fine)
  std::uint64_t foreign_nmt = 0;       // NMT commands this master did not send, for the drive or the module
  std::uint64_t heartbeat_losses = 0;
  std::uint64_t malformed_ignored = 0;  // malformed PDOs and frames of no known service
  can::BusLoad load;
  double bitrate = 0.0;
  char drive_state[32] = "";
  char fault_text[160] = "";           // the newest fault cause ("" = none since start)
  bool fault_active = false;
};

class CanDriveBackend : public HardwareBackend {
 public:
  explicit CanDriveBackend(const CanDriveBackendConfig& config);
  ~CanDriveBackend() override;

  const char* name() const override { return "can"; }
  double samplePeriod() const override { return c_.sample_period; }
  BackendSample measure() override;
  void apply(double torque, bool drive_enabled) override;
  void advance() override;

  // Any thread; may wait for the cycle's short copy.
  CanDiagnostics diagnostics() const;
  const can::BusLoad& busLoad() const { return load_; }

 private:
  void startUp();
  void checkIdentity(std::uint32_t drive_type, std::uint32_t sensor_type) const;
  // 0x1018 of one node against what is expected: "" or one line per problem.
  std::string identityProblems(can::SdoClient& client, std::uint8_t node, const can::DeviceIdentity& id,
                               const std::string (&source)[4], const std::function<void()>& pump);
  void handleFrame(const can::CanFrame& f, double now_s);
  void collect(double deadline_s);
  void drain();
  void decodeSample();
  void raise(std::uint32_t bit, const char* text);
  void publishDiagnostics();
  void sendCommand(std::uint16_t controlword, double torque);
  void heartbeatLoop();

  CanDriveBackendConfig c_;
  can::CanTransport port_;
  std::unique_ptr<can::SyncCycle> cycle_;
  can::DriveUnits units_;
  can::AnalogInput torque_in_, pot_in_;
  can::Cia402Supervisor cia402_;
  can::HeartbeatConsumer drive_hb_, sensor_hb_;
  can::NmtWatch drive_nmt_, sensor_nmt_;  // NMT operational kept (issue 18 items 3, 4)
  can::SdoClient sdo_;  // start-up only
  can::BusLoad load_;
  can::DeviceIdentity drive_identity_;  // bench.yaml drive.identity, else the EDS's DefaultValue (issue 18 item 7)
  std::string drive_identity_source_[4];
  double receive_window_ = 6e-4;  // [s]

  // Where each value sits: TPDO index, field index.
  struct Slot { int pdo = -1; int field = -1; };
  Slot statusword_, mode_, position_, velocity_, torque_actual_, current_, torque_sensor_, pot_;
  int rpdo_index_ = 0, rpdo_cw_field_ = 0, rpdo_torque_field_ = 0;
  std::uint32_t drive_mask_ = 0, sensor_mask_ = 0;  // TPDO bits of each node
  double rpdo_values_[can::PdoCodec::kMaxFields] = {};

  // Cycle state.
  BackendSample sample_;
  std::uint64_t k_ = 0;
  double torque_ = 0.0;
  bool enable_wish_ = false;
  bool starting_ = true;
  std::uint32_t latched_ = 0;      // fault bits held until the cause is gone
  bool emcy_latched_ = false;
  bool sensor_emcy_latched_ = false;
  bool bus_off_ = false;
  bool rebooted_ = false;
  std::uint8_t rebooted_node_ = 0;
  bool was_faulted_ = false;
  bool reset_requested_ = false;
  int drive_missing_run_ = 0;
  int sensor_missing_run_ = 0;
  std::uint64_t foreign_syncs_ = 0;  // a SYNC received: never this master's own (issue 18 item 6)
  double last_foreign_sync_s_ = -1e9;  // the module's TPDOs, counted like the drive's (issue 18 item 4)
  std::uint64_t emcy_count_ = 0, malformed_ = 0;
  char fault_text_[160] = "";
  bool fault_active_ = false;

  // Diagnostics copy (cycle writes with try_lock).
  mutable std::mutex diag_mutex_;
  CanDiagnostics diag_;

  LoopWatchdog watchdog_;
  std::uint64_t watchdog_trips_seen_ = 0;
  std::atomic<bool> hb_running_{false};
  std::atomic<bool> hb_bus_failed_{false};        // the heartbeat thread could not open its connection, or it closed
  std::atomic<std::uint64_t> hb_send_failures_{0};  // heartbeats (or watchdog SDOs) the bus refused
  std::atomic<bool> hb_refusing_{false};            // the last of them was refused (cleared by one sent)
  std::uint64_t hb_send_failures_seen_ = 0;
  std::atomic<int> hb_priority_error_{0};  // pthread_setschedparam's error (EPERM: no real-time rights)
  std::thread hb_thread_;
};

}  // namespace active_yoke
