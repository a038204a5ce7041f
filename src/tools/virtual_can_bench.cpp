// virtual_can_bench: one yoke's drive (CiA 402, VirtualCanDrive) and sensor module (CiA 401,
// VirtualSensorModule) simulated on the CAN level, attached to a bus (a can_hub's unix:<path>), with the core
// plant simulator (YokePlantSim) and a scenario's pilot behind them. One plant period per SYNC: on each SYNC the
// plant advances with the torque the drive had in effect, is sampled, and then the drive applies the RPDO it
// latched (so a command acts one cycle after it is sent: command_delay 1). Time for the pilot and for the fault
// schedule is the SYNC count times the period, so a lockstep master makes the whole bench load-independent.
// Fault injection from options. Runs until SIGINT/SIGTERM; prints what the drive did on exit.
// --torque-log FILE: the drive's applied torque as the drive has it in effect (not what the master commanded,
// not through the hardware node), for the fault campaign (issue 18): one line per SYNC and one per change.
#include <linux/can/error.h>
#include <poll.h>
#include <unistd.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/error_frame.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/virtual_drive.h"
#include "active_yoke/core/can/virtual_sensor_module.h"
#include "active_yoke/core/config/bench_config.h"
#include "active_yoke/core/config/package_root.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"
#include "active_yoke/core/util/realtime_priority.h"  // ROS-free: pthread only

using namespace active_yoke;
using namespace active_yoke::can;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

double monotonicS() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::int32_t saturate32(double v) {
  if (!std::isfinite(v)) return 0;
  return static_cast<std::int32_t>(std::fmax(-2147483647.0, std::fmin(2147483647.0, std::round(v))));
}
// A CiA 401 converter: beyond its range it sits at the end stops 0x7FFF / 0x8000.
std::int16_t converter(double value, const AnalogInputConfig& c) {
  const double raw = std::round((value - c.offset) / c.gain);
  if (!std::isfinite(raw) || raw >= 32767.0) return 32767;
  if (raw <= -32768.0) return -32768;
  return static_cast<std::int16_t>(raw);
}

struct Faults {
  double emcy_at = -1.0;
  std::string emcy_code = "0x2310";
  double heartbeat_stop_at = -1.0;
  double bus_off_at = -1.0;
  double bus_restart_at = -1.0;
  std::string sdo_abort;  // "0x6060:00" or "0x6060:00=0x06090030"
  bool sdo_silence = false;
  double malformed_at = -1.0;
  int malformed_count = 10;
  double drop_tpdos_at = -1.0;
  int drop_tpdos_count = 5;
  double master_heartbeat_lost_at = -1.0;
  double sensor_out_of_range_at = -1.0;
};

// The applied-torque readout (--torque-log): one line per SYNC received and one per change of the applied torque,
// the CiA 402 state or the NMT state between SYNCs, each line written out at once (line-buffered):
//   <CLOCK_MONOTONIC [s]> <SYNCs received> <applied torque [per mille of 0x6076]> <at the yoke [N.m]>
//   <CiA 402 state> <NMT state> <sync|change>
// State names without spaces (switch_on_disabled). The monotonic time is the system's, so a test compares it with
// its own injection time; the SYNC count includes every SYNC on the bus (a foreign one too).
class TorqueLog {
 public:
  TorqueLog(const std::string& path, double yoke_nm_per_mille) : per_mille_nm_(yoke_nm_per_mille) {
    if (path.empty()) return;
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("--torque-log " + path + ": " + std::strerror(errno));
    std::setvbuf(file_, nullptr, _IOLBF, 0);
  }
  ~TorqueLog() {
    if (file_) std::fclose(file_);
  }
  // `sync`: a SYNC was just processed; otherwise writes only when something changed.
  void note(double now, std::uint64_t syncs, std::int16_t applied, DriveState ds, NmtState ns, bool sync) {
    if (!file_) return;
    const bool changed = applied != applied_ || ds != ds_ || ns != ns_;
    if (!sync && !changed) return;
    applied_ = applied;
    ds_ = ds;
    ns_ = ns;
    char a[40], b[24];
    name(driveStateName(ds), a, sizeof a);
    name(nmtStateName(ns), b, sizeof b);
    std::fprintf(file_, "%.6f %llu %d %.4f %s %s %s\n", now, static_cast<unsigned long long>(syncs), applied,
                 applied * per_mille_nm_, a, b, sync ? "sync" : "change");
  }

 private:
  static void name(const char* in, char* out, std::size_t n) {
    std::size_t i = 0;
    for (; in[i] && i + 1 < n; ++i) out[i] = in[i] == ' ' ? '_' : in[i];
    out[i] = 0;
  }
  std::FILE* file_ = nullptr;
  double per_mille_nm_;
  std::int16_t applied_ = -32768;
  DriveState ds_ = DriveState::kNotReadyToSwitchOn;
  NmtState ns_ = NmtState::kBootUp;
};

// Counts frames the bench sends (for the exit report) and lets an injected bus-off go out as an error frame.
class CountingSink : public FrameSink {
 public:
  explicit CountingSink(CanTransport& t) : t_(t) {}
  bool send(const CanFrame& f) override {
    ++sent;
    return t_.send(f);
  }
  std::uint64_t sent = 0;

 private:
  CanTransport& t_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Virtual CAN bench: one yoke's CiA 402 drive and CiA 401 sensor module on a CAN bus, with the plant "
               "simulator and a scenario's pilot behind them"};
  std::string bus, yoke = "pilot", bench_path, yoke_path, scenario_path;
  Faults f;
  app.add_option("bus", bus, "can_interface to attach to: unix:<path> of a can_hub, or can0/vcan0")->required();
  app.add_option("--yoke", yoke, "which yoke of bench.yaml (node IDs, scalings)");
  app.add_option("--bench-config", bench_path, "config/bench.yaml (default: the package's)");
  app.add_option("--yoke-config", yoke_path, "config/yoke.yaml (default: the package's)");
  app.add_option("--scenario", scenario_path,
                 "a scenario YAML (its pilot, sensors, true_plant and fixture keys); default: free yoke");
  std::string true_plant_path, fixture_file;
  app.add_option("--true-plant", true_plant_path,
                 "a YAML with a plant: section (any subset of k, f, Jm, Jy, coulomb_friction, torque_offset, "
                 "motor_kt): the plant simulated instead of the yoke config's (issue 19)");
  app.add_option("--fixture-file", fixture_file,
                 "the blocked-yoke fixture is mounted (where the yoke is) while this file exists, checked at each "
                 "SYNC (the identify node creates it: docs/identification.md)");
  app.add_option("--emcy-at", f.emcy_at, "drive fault with its EMCY at this plant time [s]");
  app.add_option("--emcy-code", f.emcy_code, "EMCY error code of --emcy-at (hex), e.g. 0x2310 over-current");
  app.add_option("--heartbeat-stop-at", f.heartbeat_stop_at, "the drive's heartbeat stops at this time [s]");
  app.add_option("--bus-off-at", f.bus_off_at, "a bus-off error frame on the bus at this time [s]");
  app.add_option("--bus-restart-at", f.bus_restart_at,
                 "a 'controller restarted' error frame at this time (the bus is back after --bus-off-at) [s]");
  app.add_option("--sdo-abort", f.sdo_abort, "the drive aborts SDO access to index:sub[=code], e.g. 0x6060:00");
  app.add_flag("--sdo-silence", f.sdo_silence, "the drive answers no SDO request");
  app.add_option("--malformed-at", f.malformed_at, "send malformed frames (short TPDO, unknown COB-ID) from [s]");
  app.add_option("--malformed-count", f.malformed_count, "how many SYNCs get a pair of malformed frames [-]");
  app.add_option("--drop-tpdos-at", f.drop_tpdos_at, "the drive sends no TPDOs from this time [s]");
  app.add_option("--drop-tpdos-count", f.drop_tpdos_count, "for this many SYNCs [-]");
  app.add_option("--master-heartbeat-lost-at", f.master_heartbeat_lost_at,
                 "the drive stops hearing the master's heartbeat from this wall time after start-up [s]");
  app.add_option("--sensor-out-of-range-at", f.sensor_out_of_range_at,
                 "the torque-sensor converter sits at its end stop from this time [s]");
  std::string torque_log;
  app.add_option("--torque-log", torque_log,
                 "write the drive's applied torque (what it has in effect, at each SYNC and each change) to this "
                 "file, one line each: monotonic time [s], SYNC count, per mille, N.m at the yoke, CiA 402 state, "
                 "NMT state, sync|change");
  int priority = 0;
  app.add_option("--realtime-priority", priority,
                 "SCHED_FIFO priority (1-99; 0 = normal scheduling). In real time the virtual drive stands for "
                 "hardware that always answers: at normal priority behind a SCHED_FIFO master on a busy machine "
                 "it stalls, and the master rightly reports its TPDOs missing")
      ->check(CLI::Range(0, 99));
  // roslaunch appends __name:= and __log:= to a <node>'s command line: not ours to parse.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i)
    if (std::strncmp(argv[i], "__", 2) != 0 || std::strstr(argv[i], ":=") == nullptr) args.push_back(argv[i]);
  argc = static_cast<int>(args.size());
  argv = args.data();
  CLI11_PARSE(app, argc, argv);

  try {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    auto found = findPackageRoot(ec ? std::string(argv[0]) : exe.string());
    if (!found) found = findPackageRoot(std::filesystem::current_path().string());
    if (!found && (bench_path.empty() || yoke_path.empty()))
      throw std::runtime_error("no package directory above the executable: pass --bench-config and --yoke-config");
    const std::string root = found ? *found : std::string();
    if (bench_path.empty()) bench_path = root + "/config/bench.yaml";
    if (yoke_path.empty()) yoke_path = root + "/config/yoke.yaml";
    const BenchConfig bench = loadBenchConfig(bench_path);
    const BenchYokeConfig& by = bench.yoke(yoke, bench_path);
    const YokeConfig yc = loadYokeConfig(yoke_path);
    ScenarioConfig scenario;
    bool have_scenario = false;
    if (!scenario_path.empty()) {
      scenario = loadScenarioConfig(scenario_path);
      have_scenario = true;
    }
    PlantSimConfig psc = have_scenario ? makeScenarioPlantSimConfig(yc, scenario) : makePlantSimConfig(yc, SensorModelSpec{});
    if (!true_plant_path.empty()) applyTruePlant(psc, loadTruePlantFile(true_plant_path));
    psc.command_delay = 0;  // the drive's SYNC timing is the delay
    YokePlantSim plant(psc, have_scenario ? scenario.pilot : PilotModel{});
    bool fixture_on = false;
    const double T = plant.samplePeriod();

    const BenchDriveConfig& d = by.drive;
    VirtualDriveConfig vdc;
    vdc.node_id = d.node_id;
    vdc.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(d.scaling.rated_torque * 1000.0));
    vdc.rated_current_ma = static_cast<std::uint32_t>(std::lround(d.scaling.rated_current * 1000.0));
    vdc.heartbeat_ms = d.heartbeat_ms;
    VirtualCanDrive drive(vdc);
    // PDO communication parameters (transmission type) that the start-up list writes.
    for (std::uint16_t idx : {0x1400, 0x1800, 0x1801}) {
      drive.od().addInteger(idx, 0, 1, OdAccess::kConst, idx == 0x1400 ? 5 : 2);  // 0x1400:05 is the drive's
      drive.od().addInteger(idx, 2, 1, OdAccess::kReadWrite, 0xFF);
    }
    VirtualSensorConfig vsc;
    vsc.node_id = by.sensor.node_id;
    vsc.heartbeat_ms = by.sensor.heartbeat_ms;
    VirtualSensorModule sensor(vsc);

    if (!f.sdo_abort.empty()) {
      const auto colon = f.sdo_abort.find(':');
      const auto eq = f.sdo_abort.find('=');
      if (colon == std::string::npos) throw std::invalid_argument("--sdo-abort = '" + f.sdo_abort + "': use index:sub[=code]");
      const auto index = static_cast<std::uint16_t>(std::stoul(f.sdo_abort.substr(0, colon), nullptr, 0));
      const auto sub = static_cast<std::uint8_t>(std::stoul(f.sdo_abort.substr(colon + 1, eq - colon - 1), nullptr, 16));
      const std::uint32_t code =
          eq == std::string::npos ? 0x06090030u : static_cast<std::uint32_t>(std::stoul(f.sdo_abort.substr(eq + 1), nullptr, 0));
      drive.sdoServer().setAbort(index, sub, code);
    }
    drive.sdoServer().setSilent(f.sdo_silence);
    const auto emcy_code = static_cast<std::uint16_t>(std::stoul(f.emcy_code, nullptr, 16));

    CanTransport port;
    for (int attempt = 0;; ++attempt) {  // the hub of the same launch may not listen yet
      try {
        port = CanTransport::open(bus);
        break;
      } catch (const std::runtime_error&) {
        if (attempt >= 200) throw;
        ::usleep(50000);
      }
    }
    CountingSink sink(port);
    const std::string refused = setRealtimePriority(priority);
    if (!refused.empty())
      std::fprintf(stderr, "virtual_can_bench: cannot set SCHED_FIFO priority %d: %s (running at normal priority)\n",
                   priority, refused.c_str());
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const double t_start = monotonicS();
    drive.powerOn(t_start, sink);
    sensor.powerOn(t_start, sink);
    std::fprintf(stderr, "virtual_can_bench: yoke %s on %s, drive node %u, sensor node %u, scenario %s%s%s\n",
                 yoke.c_str(), bus.c_str(), d.node_id, by.sensor.node_id,
                 have_scenario ? scenario.name.c_str() : "(free yoke)",
                 true_plant_path.empty() ? "" : ", true plant ", true_plant_path.c_str());

    const double rad_to_counts = d.scaling.counts_per_rev * yc.plant.gear_ratio / (2.0 * M_PI);
    const double torque_per_mille = 1.0 / (d.scaling.rated_torque * yc.plant.gear_ratio / 1000.0);  // [1/N.m]
    TorqueLog tlog(torque_log, 1.0 / torque_per_mille);
    std::uint64_t bus_syncs = 0;
    auto effective = [&drive] {
      return drive.state() == DriveState::kOperationEnabled ? drive.appliedTorque() : std::int16_t{0};
    };
    std::uint64_t syncs = 0;
    bool emcy_done = false, bus_off_done = false, bus_restart_done = false, master_lost_reported = false;
    int malformed_left = 0, drop_left = 0;
    std::uint64_t master_hb_ignored = 0;
    DriveState last_state = drive.state();
    CanFrame fr;
    while (!g_stop.load()) {
      port.waitReadable(5);
      for (;;) {
        const ReceiveResult r = port.receive(fr);
        if (r == ReceiveResult::kClosed) {
          std::fprintf(stderr, "virtual_can_bench: the bus closed\n");
          g_stop = true;
          break;
        }
        if (r != ReceiveResult::kFrame) break;
        const double now = monotonicS();
        const std::uint32_t id = frameId(fr);
        if (f.master_heartbeat_lost_at >= 0.0 && now - t_start >= f.master_heartbeat_lost_at &&
            id == heartbeatCobId(bench.master_node_id)) {
          ++master_hb_ignored;
          continue;  // the drive no longer hears the master
        }
        if (id == kSyncCobId && !isErrorFrame(fr) && drive.nmtState() == NmtState::kOperational) {
          // One plant period per SYNC, with the torque in effect over it; then sample.
          if (syncs > 0) {
            const double applied = drive.state() == DriveState::kOperationEnabled
                                       ? drive.appliedTorque() / torque_per_mille : 0.0;
            plant.command(applied);
            if (!fixture_file.empty()) {
              // Checked between two periods: in lockstep the identify node creates it before the command that
              // lets this SYNC come, so the fixture's cycle is deterministic.
              const bool want = ::access(fixture_file.c_str(), F_OK) == 0;
              if (want != fixture_on) {
                fixture_on = want;
                plant.setFixture(want ? 1e7 : 0.0, want ? 2.0 * std::sqrt(1e7 * psc.plant.Jy) : 0.0);
                std::fprintf(stderr, "virtual_can_bench: t = %.3f s: fixture %s\n", static_cast<double>(syncs) * T,
                             want ? "mounted" : "removed");
              }
            }
            plant.advance();
          }
          const double t = static_cast<double>(syncs) * T;
          ++syncs;
          const PlantMeasurement m = plant.measure();
          const double current_pm = m.motor_current / d.scaling.rated_current * 1000.0;
          drive.setFeedback(saturate32(m.theta_m * rad_to_counts),
                            saturate32(m.omega_m * rad_to_counts / d.scaling.velocity_per_count),
                            static_cast<std::int16_t>(std::fmax(-32768.0, std::fmin(32767.0, std::round(current_pm)))));
          const bool out_of_range = f.sensor_out_of_range_at >= 0.0 && t >= f.sensor_out_of_range_at;
          sensor.setInputs(out_of_range ? std::int16_t{32767} : converter(m.torque_measured, by.sensor.torque),
                           converter(m.theta_y, by.sensor.potentiometer));
          if (f.emcy_at >= 0.0 && !emcy_done && t >= f.emcy_at) {
            emcy_done = true;
            drive.injectFault(emcy_code, now, sink);
            std::fprintf(stderr, "virtual_can_bench: t = %.3f s: drive fault, EMCY 0x%04X\n", t, emcy_code);
          }
          if (f.heartbeat_stop_at >= 0.0 && t >= f.heartbeat_stop_at) drive.setHeartbeatStopped(true);
          if (f.bus_off_at >= 0.0 && !bus_off_done && t >= f.bus_off_at) {
            bus_off_done = true;
            sink.send(makeErrorFrame(CAN_ERR_BUSOFF));
            std::fprintf(stderr, "virtual_can_bench: t = %.3f s: bus-off error frame\n", t);
          }
          if (f.bus_restart_at >= 0.0 && !bus_restart_done && t >= f.bus_restart_at) {
            bus_restart_done = true;
            sink.send(makeErrorFrame(CAN_ERR_RESTARTED));
            std::fprintf(stderr, "virtual_can_bench: t = %.3f s: controller-restarted error frame\n", t);
          }
          if (f.drop_tpdos_at >= 0.0 && t >= f.drop_tpdos_at && drop_left == 0 && f.drop_tpdos_count > 0) {
            drop_left = f.drop_tpdos_count;
            f.drop_tpdos_at = -1.0;
          }
          drive.setTpdosSuppressed(drop_left > 0);
          if (drop_left > 0) --drop_left;
          if (f.malformed_at >= 0.0 && t >= f.malformed_at && malformed_left == 0 && f.malformed_count > 0) {
            malformed_left = f.malformed_count;
            f.malformed_at = -1.0;
          }
        }
        drive.onFrame(fr, now, sink);
        sensor.onFrame(fr, now, sink);
        const bool is_sync = id == kSyncCobId && !isErrorFrame(fr);
        if (is_sync) ++bus_syncs;
        tlog.note(now, bus_syncs, effective(), drive.state(), drive.nmtState(), is_sync);
        if (id == kSyncCobId && malformed_left > 0) {
          --malformed_left;
          // A TPDO1 of the drive with 3 bytes instead of 8, and a frame on a COB-ID nobody uses.
          sink.send(makeFrame(tpdoCobId(1, d.node_id), {0x37, 0x06, 0x00}));
          sink.send(makeFrame(0x3F0, {1, 2, 3, 4, 5, 6, 7, 8}));
        }
      }
      const double now = monotonicS();
      drive.poll(now, sink);
      sensor.poll(now, sink);
      tlog.note(now, bus_syncs, effective(), drive.state(), drive.nmtState(), false);
      if (drive.masterHeartbeatLosses() > 0 && !master_lost_reported) {
        master_lost_reported = true;
        std::fprintf(stderr, "virtual_can_bench: the master's heartbeat was lost: drive reaction (0x6007 = %u), "
                     "state %s\n", drive.od().get(0x6007), driveStateName(drive.state()));
      }
      if (drive.state() != last_state) {
        std::fprintf(stderr, "virtual_can_bench: t = %.3f s: drive %s -> %s\n", static_cast<double>(syncs) * T,
                     driveStateName(last_state), driveStateName(drive.state()));
        last_state = drive.state();
      }
    }
    std::fprintf(stderr, "virtual_can_bench: %llu SYNCs, %llu frames sent, drive state %s, master heartbeat losses "
                 "%llu, master heartbeats ignored %llu, theta_y %.6f rad\n",
                 static_cast<unsigned long long>(syncs), static_cast<unsigned long long>(sink.sent),
                 driveStateName(drive.state()), static_cast<unsigned long long>(drive.masterHeartbeatLosses()),
                 static_cast<unsigned long long>(master_hb_ignored), plant.state()(0));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "virtual_can_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
