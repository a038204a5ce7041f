// The fault campaign of issue 18, CAN devices, layer 2: the virtual CAN bench (sim_can.launch, lockstep, both
// yokes) in one layout (~layout: one_process = shared_manager:=true, per_yoke = false). As a bench user would,
// the test puts cansend-like frames on the pilot's bus (its own peer on the hub), one fault after the other:
//   NMT stop of the drive (000#0201), an EMCY of the drive (081#1023030000000000), NMT stop of the sensor module
//   (000#0211), a SYNC from a second producer (080#);
// for each it measures, AT THE DRIVE, the SYNCs from the frame to the drive's applied torque being 0 (the virtual
// drive's own readout, virtual_can_bench --torque-log, never the hardware node's view), checks the fault on
// hw/state and the monitor's trip, that the torque stays off until an operator acts (latched), and then brings the
// yoke back with the documented sequence (safety/reset, hw/enable true) until the drive pushes again. Each row's
// bound is asserted; with AY_FAULT_CAMPAIGN_DIR set the rows are written as <id>.can.<layout>.json.
// The injection comes from outside the lockstep loop, so the SYNC it lands before may differ by one from run to
// run: the rows are "deterministic": false (the CanDriveBackend gtest FaultCampaignCan.* has the exact counts).
#include "suite_fixture.h"

#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <sys/stat.h>
#include <time.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/candump.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

double monotonicNow() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// virtual_can_bench --torque-log: `<t> <syncs> <per mille> <N.m> <CiA 402 state> <NMT state> <sync|change>`.
struct TorqueLine {
  double t = 0.0;
  long long syncs = 0;
  int per_mille = 0;
  std::string state, nmt, why;
};

class TorqueLog {
 public:
  explicit TorqueLog(std::string path) : path_(std::move(path)) {}
  // Reads the complete lines written since the last call.
  void poll() {
    if (!in_.is_open()) {
      in_.open(path_);
      if (!in_.is_open()) return;
    }
    std::string line;
    for (;;) {
      const std::streampos at = in_.tellg();
      if (!std::getline(in_, line) || in_.eof()) {  // no complete line: read it again next time
        in_.clear();
        in_.seekg(at);
        return;
      }
      std::istringstream s(line);
      TorqueLine l;
      double nm;
      if (s >> l.t >> l.syncs >> l.per_mille >> nm >> l.state >> l.nmt >> l.why) lines_.push_back(l);
    }
  }
  const std::vector<TorqueLine>& lines() const { return lines_; }
  // The SYNC count at time t (the last line at or before it).
  long long syncsAt(double t) const {
    long long n = -1;
    for (const auto& l : lines_)
      if (l.t <= t) n = l.syncs;
    return n;
  }
  // The first line after t with zero torque.
  std::optional<TorqueLine> firstZeroAfter(double t) const {
    for (const auto& l : lines_)
      if (l.t > t && l.per_mille == 0) return l;
    return std::nullopt;
  }
  // Whether the drive applied a nonzero torque in each of the last n SYNC lines.
  bool pushingFor(int n) const {
    int k = 0;
    for (auto it = lines_.rbegin(); it != lines_.rend() && k < n; ++it) {
      if (it->per_mille == 0) return false;
      if (it->why == "sync") ++k;
    }
    return k >= n;
  }
  std::size_t syncLinesAfter(double t) const {
    std::size_t n = 0;
    for (const auto& l : lines_)
      if (l.t > t && l.why == "sync") ++n;
    return n;
  }
  bool nonzeroAfter(double t) const {
    for (const auto& l : lines_)
      if (l.t > t && l.per_mille != 0) return true;
    return false;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<TorqueLine> lines_;
};

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

struct Fault {
  std::string id, fault, frame, detected_by, recovery;
  std::uint32_t bit;  // the hw/state fault bit expected
  int bound;          // [SYNCs at the drive]
};

}  // namespace

TEST(CampaignCan, FaultsFromAnotherToolOnTheBusTakeTheTorqueOffAtTheDriveAndTheDocumentedSequenceBringsItBack) {
  ros::NodeHandle nh, pnh("~");
  std::string layout, bus, torque_log;
  ASSERT_TRUE(pnh.getParam("layout", layout));
  ASSERT_TRUE(pnh.getParam("bus", bus));
  ASSERT_TRUE(pnh.getParam("torque_log", torque_log));
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyState> safety(nh, "/pilot/safety/state");
  TorqueLog log(torque_log);
  can::CanTransport port;
  for (int i = 0;; ++i) {
    try {
      port = can::CanTransport::open(bus);
      break;
    } catch (const std::runtime_error& e) {
      ASSERT_LT(i, 600) << "no hub at " << bus << ": " << e.what();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  // Reads the torque log, and what the hub delivers to the test's own peer (not needed: read so the hub does not
  // queue and drop frames for a peer that never reads).
  auto poll = [&] {
    log.poll();
    can::CanFrame f;
    while (port.receive(f) == can::ReceiveResult::kFrame) {
    }
  };
  auto send = [&](const char* candump) {
    can::CanFrame f;
    ASSERT_TRUE(can::parseCandumpFrame(candump, f)) << candump;
    ASSERT_TRUE(port.send(f)) << candump;
  };
  auto call = [&](const std::string& name, bool is_enable, std::string& message) {
    if (!ros::service::waitForService(name, ros::Duration(10.0))) return false;
    if (is_enable) {
      std_srvs::SetBool srv;
      srv.request.data = true;
      if (!ros::service::call(name, srv)) return false;
      message = srv.response.message;
      return static_cast<bool>(srv.response.success);
    }
    std_srvs::Trigger srv;
    if (!ros::service::call(name, srv)) return false;
    message = srv.response.message;
    return static_cast<bool>(srv.response.success);
  };

  // The pilot pushes 0.5 N.m (the scenario): the drive holds the yoke against it with a nonzero torque.
  ASSERT_TRUE(waitUntil([&] { poll(); return log.pushingFor(200); }, 120.0))
      << "the drive never pushed steadily (" << log.lines().size() << " lines in " << torque_log << ")";

  const std::vector<Fault> faults = {
      {"nmt_stop_drive", "an NMT stop of the drive from another tool (cansend 000#0201)", "000#0201",
       "NmtWatch (the NMT command on the bus); the drive's own 0x6007 reaction to NMT stop",
       "the master sends NMT start once the node dropped its wish, the fault clears at the drive's operational "
       "heartbeat; safety/reset, hw/enable true",
       YokeState::FAULT_DRIVE, 2},
      {"emcy_drive", "an EMCY of the drive on the bus (cansend 081#1023030000000000: 0x2310 over-current), the drive itself not in fault",
       "081#1023030000000000", "the EMCY frame (decodeEmcy): FAULT_DRIVE, latched while the node wishes torque",
       "the node dropped its wish at the fault (the latch is released); safety/reset, hw/enable true",
       YokeState::FAULT_DRIVE, 3},
      {"nmt_stop_module", "an NMT stop of the sensor module from another tool (cansend 000#0211)", "000#0211",
       "NmtWatch of the module (the NMT command on the bus): FAULT_SENSOR",
       "the master sends NMT start once the node dropped its wish, the fault clears at the module's operational "
       "heartbeat; safety/reset, hw/enable true",
       YokeState::FAULT_SENSOR, 3},
      {"foreign_sync", "a SYNC from a second producer on the bus (cansend 080#)", "080#",
       "CanDriveBackend (a SYNC received is never this master's own): FAULT_DRIVE",
       "0.1 s after the last foreign SYNC; safety/reset, hw/enable true", YokeState::FAULT_DRIVE, 4},
  };
  for (const Fault& f : faults) {
    SCOPED_TRACE(f.id);
    ASSERT_TRUE(waitUntil([&] { poll(); return log.pushingFor(100); }, 60.0)) << "not pushing before " << f.id;
    const std::size_t hw_before = hw.size();
    const double t_inj = monotonicNow();
    send(f.frame.c_str());
    // At the drive: its applied torque reaches 0.
    ASSERT_TRUE(waitUntil([&] { poll(); return log.firstZeroAfter(t_inj).has_value(); }, 30.0))
        << f.id << ": the drive still pushes";
    const long long s0 = log.syncsAt(t_inj);
    const TorqueLine zero = *log.firstZeroAfter(t_inj);
    const int cycles = static_cast<int>(zero.syncs - s0);
    // The node saw it: the fault bit on hw/state, and the monitor tripped.
    ASSERT_TRUE(waitUntil([&] {
      const auto v = hw.snapshot();
      for (std::size_t i = hw_before; i < v.size(); ++i)
        if (v[i]->fault_bits & f.bit) return true;
      return false;
    }, 30.0)) << f.id << ": no fault bit " << f.bit << " on hw/state";
    ASSERT_TRUE(waitUntil([&] { const auto s = safety.last(); return s && s->tripped; }, 30.0)) << f.id << ": no trip";
    // Latched: no torque at the drive for 300 SYNCs (0.3 s of the bench) without an operator.
    ASSERT_TRUE(waitUntil([&] { poll(); return log.syncLinesAfter(zero.t) >= 300; }, 60.0));
    const bool latched = !log.nonzeroAfter(zero.t);
    EXPECT_TRUE(latched) << f.id << ": the torque came back at the drive without safety/reset and hw/enable";
    // Recovery, the documented sequence: safety/reset (once the cause is gone and the fault cleared), hw/enable true.
    std::string message;
    ASSERT_TRUE(waitUntil([&] { return call("/pilot/safety/reset", false, message); }, 30.0))
        << f.id << ": safety/reset refused: " << message;
    ASSERT_TRUE(waitUntil([&] { return call("/pilot/hw/enable", true, message); }, 30.0))
        << f.id << ": hw/enable refused: " << message;
    const double t_enable = monotonicNow();
    ASSERT_TRUE(waitUntil([&] { poll(); return log.nonzeroAfter(t_enable); }, 30.0))
        << f.id << ": the drive does not push again after safety/reset and hw/enable true";
    EXPECT_LE(cycles, f.bound) << f.id << ": " << cycles << " SYNCs to zero torque at the drive";
    EXPECT_GE(cycles, 0);
    std::printf("fault campaign row %s (%s): cycles_to_zero_torque %d (bound %d), latched %d\n", f.id.c_str(),
                layout.c_str(), cycles, f.bound, latched ? 1 : 0);
    const char* dir = std::getenv("AY_FAULT_CAMPAIGN_DIR");
    if (dir && *dir) {
      std::string d = dir;
      for (std::size_t i = 1; i <= d.size(); ++i)
        if (i == d.size() || d[i] == '/') ::mkdir(d.substr(0, i).c_str(), 0755);
      std::ofstream out(d + "/" + f.id + ".can." + layout + ".json");
      out << "{\"id\": " << jsonString(f.id) << ",\n \"fault\": " << jsonString(f.fault)
          << ",\n \"backend\": \"can\",\n \"layout\": " << jsonString(layout)
          << ",\n \"injected\": \"the pilot's bus (a cansend-like peer on the hub)\",\n \"detected_by\": "
          << jsonString(f.detected_by) << ",\n \"cycles_to_zero_torque\": " << cycles << ",\n \"bound_cycles\": " << f.bound
          << ",\n \"deterministic\": false,\n \"latched\": " << (latched ? "true" : "false")
          << ",\n \"recovery\": " << jsonString(f.recovery) << ",\n \"test\": \"rostest campaign_can"
          << (layout == "one_process" ? "" : "_per_yoke") << ".test\" }\n";
      EXPECT_TRUE(out.good());
    }
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("campaign_can_test")
