// The fault campaign of the ROS chain (issue 18, docs/safety.md section 4): one launch (campaign_stack.launch),
// one fault after the other on the running yoke: inject, measure the cycles to zero torque at the drive, find
// whether it is latched, bring the yoke back, next fault. The same test runs on the four stacks
// campaign_chain_{sim,can}_{one_process,per_yoke}.test (~backend, ~layout, ~manager, ~bus).
//
// "At the drive": on the sim backend the simulated drive's applied torque (hw/state torque_applied, the drive lives
// in the hardware's process); on the virtual CAN bench the torque actual (0x6077) of the drive's TPDO1 after each
// SYNC, read on the bus by this test (can_spy.h), not from the hardware node. The hardware's cycle k is the
// (k + offset)-th SYNC on the bus; the offset is found once, on the start-up transient, where hw/state and the
// bus must agree sample for sample, and checked again at each recovery (where the torque comes back).
//
// Everything counts cycles of the lockstep clock, so the rows are the same on every run; a fault is measured from
// the last good cycle of what failed (its last command, its last verdict), which does not depend on when, in wall
// time, the test injected it.
#include "suite_fixture.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include <optional>
#include <sstream>

#include "active_yoke/CouplingTorque.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "campaign_row.h"
#include "can_spy.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

constexpr std::uint64_t kWatchdogCycles = 5;         // config/yoke.yaml safety.watchdog_cycles
constexpr std::uint64_t kVerdictTimeoutCycles = 20;  // safety.verdict_timeout / T
constexpr double kOn = 0.3;                          // [N.m] |torque| above this: the motor holds the hand
constexpr std::uint64_t kSettle = 500;               // cycles after a recovery before the next fault

const std::string kController = "/pilot/controller", kMonitor = "/pilot/monitor";

struct Setup {
  std::string backend, layout, manager, bus;
  double per_mille = 0.0;  // CAN: N.m at the gear output per unit of the drive's torque actual
};

Setup readSetup() {
  ros::NodeHandle pnh("~"), nh;
  Setup s;
  pnh.param<std::string>("backend", s.backend, "sim");
  pnh.param<std::string>("layout", s.layout, "one_process");
  pnh.param<std::string>("manager", s.manager, "/yokes_manager");
  pnh.param<std::string>("bus", s.bus, "");
  if (s.backend == "can") {
    double rated = 0.0, gear = 0.0;
    nh.getParam("/pilot/hardware/bench_config/yokes/pilot/drive/rated_torque", rated);
    nh.getParam("/pilot/yoke_config/plant/gear_ratio", gear);
    s.per_mille = rated * gear / 1000.0;
  }
  return s;
}

std::string bitsText(std::uint32_t bits) {
  static const std::pair<std::uint32_t, const char*> names[] = {
      {YokeState::FAULT_COMMAND_TIMEOUT, "COMMAND_TIMEOUT"}, {YokeState::FAULT_NONFINITE_COMMAND, "NONFINITE_COMMAND"},
      {YokeState::FAULT_UNAUTHORIZED_COMMAND, "UNAUTHORIZED_COMMAND"}, {YokeState::FAULT_TORQUE_CLAMPED, "TORQUE_CLAMPED"},
      {YokeState::FAULT_SAFETY_TRIP, "SAFETY_TRIP"}, {YokeState::FAULT_SENSOR, "SENSOR"}, {YokeState::FAULT_DRIVE, "DRIVE"},
      {YokeState::FAULT_VERDICT_STALE, "VERDICT_STALE"}};
  std::string t;
  for (const auto& [b, n] : names)
    if (bits & b) t += (t.empty() ? "" : " ") + std::string(n);
  return t.empty() ? "none" : t;
}

const char* reasonText(std::uint8_t r) {
  static const char* names[] = {"NONE", "PEAK_CURRENT", "I2T", "TORQUE_OVERLOAD", "POSITION_LIMIT", "VELOCITY_LIMIT",
                                "STALE_STATE", "DEADLINE_MISS", "INSTABILITY", "NONFINITE", "DRIVE_FAULT",
                                "SENSOR_FAULT"};
  return r < sizeof(names) / sizeof(names[0]) ? names[r] : "?";
}

// The nodes the master lists as subscribers of `topic`.
int subscriberNodes(const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return -1;
  const auto& subs = payload[1];
  for (int i = 0; i < subs.size(); ++i)
    if (std::string(subs[i][0]) == topic) return subs[i][1].size();
  return 0;
}

// A stand-in controller or monitor (test/ros/campaign_voice.py) under the real node's name; silent until speak().
class Voice {
 public:
  Voice(const std::string& role, const std::string& mode) : role_(role) {
    ros::NodeHandle().deleteParam(param());  // an earlier stand-in's
    const std::string script = std::string(ACTIVE_YOKE_SOURCE_DIR) + "/test/ros/campaign_voice.py";
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string name = "__name:=" + role, ns = "__ns:=/pilot";
      ::execl(ACTIVE_YOKE_PYTHON, ACTIVE_YOKE_PYTHON, script.c_str(), "--role", role.c_str(), "--mode", mode.c_str(), name.c_str(),
               ns.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Voice() { stop(); }
  bool started() const { return pid_ > 0; }
  // The stand-in is registered and subscribes hw/state (the master says so).
  bool listening() const {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
    const auto& subs = payload[1];
    for (int i = 0; i < subs.size(); ++i) {
      if (std::string(subs[i][0]) != "/pilot/hw/state") continue;
      for (int j = 0; j < subs[i][1].size(); ++j)
        if (std::string(subs[i][1][j]) == "/pilot/" + role_) return true;
    }
    return false;
  }
  // Every subscriber of its topic is connected to it (the stand-in reports its connections as a parameter).
  bool connected(const std::string& topic) const {
    int n = -1;
    ros::NodeHandle nh;
    if (!nh.getParam(param(), n)) return false;
    const int want = subscriberNodes(topic);
    return want > 0 && n >= want;
  }
  void speak() const { ::kill(pid_, SIGUSR1); }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGINT);
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        ros::NodeHandle().deleteParam(param());
        return;
      }
      ::usleep(50000);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  std::string param() const { return "/pilot/" + role_ + "/campaign_connections"; }

 private:
  std::string role_;
  pid_t pid_ = -1;
};

// The test node as a participant of the lockstep clock (like suite_fixture.h's LockstepGate), which can also
// withhold its answer from a cycle on: the clock then waits (up to its timeout) with every message of that cycle
// delivered and nothing of the next produced, the moment to unload a nodelet that is idle.
class HoldGate {
 public:
  HoldGate(ros::NodeHandle& nh, std::function<bool()> ready) : ready_(std::move(ready)) {
    pub_ = nh.advertise<MotorCommand>("/rostest_gate/hw/command", 16);
    sub_ = nh.subscribe<rosgraph_msgs::Clock>("/clock", 16, [this](const rosgraph_msgs::Clock::ConstPtr& c) {
      const long long k = std::llround(c->clock.toSec() / 1e-3);
      std::lock_guard<std::mutex> l(m_);
      if (k < 0 || (!open_ && !(open_ = ready_()))) return;
      if (static_cast<std::uint64_t>(k) >= hold_at_) {
        withheld_ = static_cast<std::uint64_t>(k);
        return;
      }
      answer(static_cast<std::uint64_t>(k));
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  void holdAt(std::uint64_t k) {
    std::lock_guard<std::mutex> l(m_);
    hold_at_ = k;
    withheld_ = 0;
  }
  std::uint64_t withheld() const {
    std::lock_guard<std::mutex> l(m_);
    return withheld_;
  }
  void release() {
    std::lock_guard<std::mutex> l(m_);
    hold_at_ = ~std::uint64_t{0};
    if (withheld_) answer(withheld_);
    withheld_ = 0;
  }

 private:
  void answer(std::uint64_t k) {
    MotorCommand m;
    m.cycle = k;
    pub_.publish(m);
  }
  std::function<bool()> ready_;
  mutable std::mutex m_;
  bool open_ = false;
  std::uint64_t hold_at_ = ~std::uint64_t{0}, withheld_ = 0;
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

// A diagnostics value of a node (its status name, "pilot/controller: ...", contains `node`), -1 until seen. The
// nodes publish diagnostics once a second.
class DiagnosticsValue {
 public:
  DiagnosticsValue(ros::NodeHandle& nh, std::string node, std::string key) : node_(std::move(node)), key_(std::move(key)) {
    sub_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100, [this](const auto& m) {
      for (const auto& st : m->status) {
        if (st.name.find(node_) == std::string::npos) continue;
        for (const auto& kv : st.values)
          if (kv.key == key_) value_ = std::atof(kv.value.c_str());
      }
    });
  }
  double value() const { return value_; }

 private:
  std::string node_, key_;
  std::atomic<double> value_{-1.0};
  ros::Subscriber sub_;
};

class Campaign {
 public:
  Campaign()
      : setup_(readSetup()),
        hw_(nh_, "/pilot/hw/state"),
        commands_(nh_, "/pilot/hw/command"),
        verdicts_(nh_, "/pilot/safety/verdict"),
        safety_(nh_, "/pilot/safety/state") {
    if (setup_.backend == "can") spy_ = std::make_unique<CanSpy>(setup_.bus);
    gate_ = std::make_unique<HoldGate>(nh_, [this] {
      return hw_.connected() && commands_.connected() && verdicts_.connected() && safety_.connected();
    });
  }

  const Setup& setup() const { return setup_; }
  CanSpy* spy() { return spy_.get(); }
  Recorder<YokeState>& hw() { return hw_; }
  Recorder<MotorCommand>& commands() { return commands_; }
  Recorder<SafetyVerdict>& verdicts() { return verdicts_; }
  ros::NodeHandle& nh() { return nh_; }
  std::uint64_t now() const { return hw_.last() ? hw_.last()->cycle : 0; }
  bool waitFor(std::uint64_t k) { return waitCycle(hw_, k, simBudget((k > now() ? k - now() : 0) * 1e-3) + 60.0); }

  // The drive's torque in effect after each hardware cycle [N.m] (see the file comment).
  std::map<std::uint64_t, double> drive() const {
    std::map<std::uint64_t, double> t;
    if (!spy_) {
      for (const auto& s : hw_.snapshot()) t[s->cycle] = s->torque_applied;
      return t;
    }
    for (const auto& [i, raw] : busTorques())
      if (static_cast<std::int64_t>(i) - offset_ >= 0) t[i - offset_] = raw * setup_.per_mille;
    return t;
  }

  // CAN: the SYNC number of hardware cycle 0, from the start-up transient [start, end] (the torque changes there
  // every cycle): the one offset at which the bus and hw/state agree on every cycle.
  void findOffset(std::uint64_t start, std::uint64_t end) {
    if (!spy_) return;
    const auto hw = byCycle(hw_.snapshot());
    const auto bus = busTorques();
    std::vector<std::int64_t> found;
    for (std::int64_t d = -200; d <= 20000; ++d) {
      bool all = true;
      for (std::uint64_t k = start; k <= end && all; ++k) {
        const auto b = bus.find(static_cast<std::uint64_t>(static_cast<std::int64_t>(k) + d));
        all = hw.count(k) && b != bus.end() &&
              std::lround(hw.at(k)->torque_applied / setup_.per_mille) == b->second;
      }
      if (all) found.push_back(d);
    }
    ASSERT_EQ(found.size(), 1u) << "no single SYNC offset at which the bus agrees with hw/state (" << found.size()
                                << " found)";
    offset_ = found[0];
    std::printf("campaign: hardware cycle k is SYNC number k + %lld on the bus\n", static_cast<long long>(offset_));
  }

  // CAN: the drive's torques with the offset re-checked over [from, to]: the bus must agree with hw/state on
  // every cycle there at the start-up offset or one within 3 SYNCs of it (a TPDO the hardware took late shifts
  // hw/state by a cycle), else the test fails: hw/state would not say what the drive did.
  std::map<std::uint64_t, double> driveAt(std::uint64_t from, std::uint64_t to) const {
    if (!spy_) return drive();
    waitUntil([&] { return busTorques().count(static_cast<std::uint64_t>(static_cast<std::int64_t>(to) + offset_)) > 0; },
              5.0);
    const auto hw = byCycle(hw_.snapshot());
    const auto bus = busTorques();
    for (const std::int64_t delta : {0, -1, 1, -2, 2, -3, 3}) {
      const std::int64_t d = offset_ + delta;
      bool all = true;
      for (std::uint64_t k = from; k <= to && all; ++k) {
        const auto b = bus.find(static_cast<std::uint64_t>(static_cast<std::int64_t>(k) + d));
        all = hw.count(k) && b != bus.end() && std::lround(hw.at(k)->torque_applied / setup_.per_mille) == b->second;
      }
      if (!all) continue;
      if (delta != 0)
        std::printf("campaign: cycles %llu-%llu: the bus agrees with hw/state at offset %lld (start-up: %lld)\n",
                    static_cast<unsigned long long>(from), static_cast<unsigned long long>(to),
                    static_cast<long long>(d), static_cast<long long>(offset_));
      std::map<std::uint64_t, double> t;
      for (const auto& [i, raw] : bus)
        if (static_cast<std::int64_t>(i) - d >= 0) t[i - d] = raw * setup_.per_mille;
      return t;
    }
    ADD_FAILURE() << "cycles " << from << "-" << to << ": the drive's torque on the bus does not agree with hw/state";
    return drive();
  }

  // Cycles from `ref` (the last good cycle of what failed) until the drive's torque is zero for good (up to
  // `until`); nothing if it is not zero at `until`. The torque must have been on at `ref`.
  std::optional<std::int64_t> cyclesToZero(std::uint64_t ref, std::uint64_t until) const {
    const auto t = driveAt(ref > 30 ? ref - 30 : 0, until);
    EXPECT_TRUE(t.count(ref) && std::fabs(t.at(ref)) > kOn) << "no torque on at cycle " << ref << ": nothing to cut";
    std::uint64_t last_on = ref;
    for (std::uint64_t k = ref; k <= until; ++k) {
      if (!t.count(k)) {
        ADD_FAILURE() << "no drive torque known for cycle " << k;
        return std::nullopt;
      }
      if (t.at(k) != 0.0) last_on = k;
    }
    if (last_on == until) return std::nullopt;
    return static_cast<std::int64_t>(last_on + 1 - ref);
  }

  // The largest |torque| at the drive over [from, to].
  double peak(std::uint64_t from, std::uint64_t to) const {
    double m = 0.0;
    for (const auto& [k, v] : drive())
      if (k >= from && k <= to) m = std::max(m, std::fabs(v));
    return m;
  }
  // (Waits until the drive's torque of cycle k is known: on the bus it may come after hw/state.)
  bool onAt(std::uint64_t k) const {
    std::map<std::uint64_t, double> t;
    waitUntil([&] {
      t = drive();
      return t.count(k) > 0;
    }, 5.0);
    return t.count(k) && std::fabs(t.at(k)) > kOn;
  }

  // Fault bits of hw/state and the monitor's trip reason seen over [from, to].
  std::string seen(std::uint64_t from, std::uint64_t to) const {
    std::uint32_t bits = 0;
    for (const auto& s : hw_.snapshot())
      if (s->cycle >= from && s->cycle <= to) bits |= s->fault_bits;
    std::string reason;
    for (const auto& s : safety_.snapshot())
      if (s->tripped && s->cycle >= from && s->cycle <= to) {
        reason = reasonText(s->reason);
        break;
      }
    return "hw/state " + bitsText(bits) + (reason.empty() ? "" : "; monitor trip " + reason);
  }

  // The newest cycle of a command from the controller with a finite torque / a verdict of the real monitor.
  std::uint64_t lastCommand() const {
    std::uint64_t c = 0;
    for (const auto& m : commands_.snapshot())
      if (m->sender == senderId(kController) && m->cycle > 0 && std::isfinite(m->torque)) c = std::max(c, m->cycle);
    return c;
  }
  std::uint64_t lastVerdict(std::uint32_t monitor_run) const {
    std::uint64_t c = 0;
    for (const auto& v : verdicts_.snapshot())
      if (v->sender == senderId(kMonitor) && v->monitor_run == monitor_run) c = std::max(c, v->cycle);
    return c;
  }
  std::uint32_t monitorRun() const {
    for (auto v = verdicts_.snapshot(); !v.empty(); v.pop_back())
      if (v.back()->sender == senderId(kMonitor) && v.back()->monitor_run != 0x5EED) return v.back()->monitor_run;
    return 0;
  }

  // Unloads `name` while the clock waits for this test at a cycle K that `answered(K)` says was fully answered:
  // its last message is then K, delivered everywhere. Returns K; nothing if the clock went on past K meanwhile
  // (its timeout: a slow unload), when the caller falls back on what it recorded.
  std::optional<std::uint64_t> unloadHeld(const std::string& name, const std::function<bool(std::uint64_t)>& answered) {
    const std::uint64_t k = now() + 3;
    gate_->holdAt(k);
    const bool held = waitUntil([&] { return gate_->withheld() == k && now() == k && answered(k); }, 10.0);
    const bool ok = unload(name);
    const bool clean = held && now() == k;
    gate_->release();
    EXPECT_TRUE(ok) << "unload " << name;
    if (!clean) std::printf("campaign: the clock went on while %s was unloaded (slow unload)\n", name.c_str());
    return clean ? std::optional<std::uint64_t>(k) : std::nullopt;
  }
  // The hardware's newest verdict in force (hw/state verdict_cycle), once it has not moved for `quiet` cycles: the
  // last verdict the hardware took, whatever this test's subscription received; 0 if it keeps moving.
  std::uint64_t frozenVerdict(std::uint64_t quiet) const {
    std::uint64_t v = 0;
    waitUntil([&] {
      const auto l = hw_.last();
      v = l->verdict_cycle;
      return l->cycle >= v + quiet;
    }, 60.0);
    const auto l = hw_.last();
    return l->cycle >= l->verdict_cycle + quiet ? l->verdict_cycle : 0;
  }
  // hw/state verdict_cycle == ref over (ref, until]: nothing else was taken for a heartbeat.
  void expectVerdictFrozen(std::uint64_t ref, std::uint64_t until, const std::string& what) const {
    const auto st = byCycle(hw_.snapshot());
    for (std::uint64_t k = ref + 1; k <= until; ++k) {
      ASSERT_TRUE(st.count(k)) << "hw/state " << k << " missing";
      ASSERT_EQ(st.at(k)->verdict_cycle, ref) << what << ": another verdict was taken at cycle " << k;
    }
  }
  bool unload(const std::string& name) {
    nodelet::NodeletUnload u;
    u.request.name = name;
    return ros::service::call(setup_.manager + "/unload_nodelet", u) && u.response.success;
  }
  bool load(const std::string& name, const std::string& type) {
    nodelet::NodeletLoad l;
    l.request.name = name;
    l.request.type = type;
    return ros::service::call(setup_.manager + "/load_nodelet", l) && l.response.success;
  }
  // safety/reset (retried: a reset is refused while a cause is present), then hw/enable true.
  std::string resetAndEnable(bool reset) {
    if (reset) {
      std_srvs::Trigger r;
      const bool ok = waitUntil([&] {
        ros::WallDuration(0.05).sleep();
        return ros::service::call("/pilot/safety/reset", r) && r.response.success;
      }, 30.0);
      if (!ok) return "safety/reset refused: " + r.response.message;
    }
    std_srvs::SetBool e;
    e.request.data = true;
    const bool ok = waitUntil([&] {
      ros::WallDuration(0.05).sleep();
      return ros::service::call("/pilot/hw/enable", e) && e.response.success;
    }, 30.0);
    return ok ? "" : "hw/enable refused: " + e.response.message;
  }
  bool enableRefused(std::string& message) {
    std_srvs::SetBool e;
    e.request.data = true;
    if (!ros::service::call("/pilot/hw/enable", e)) return false;
    message = e.response.message;
    return !e.response.success;
  }

  // After a recovery: the torque is back at the drive and steady; on CAN the bus and hw/state agree where it
  // came back (the offset still holds).
  // (`from`: a cycle at or after which the torque was off, before the recovery.)
  void expectBack(std::uint64_t from, const std::string& what) {
    ASSERT_TRUE(waitFor(now() + kSettle)) << what << ": the yoke stopped advancing";
    const std::uint64_t end = now() - 10;
    const auto t = driveAt(from, end);
    std::uint64_t back = 0;
    for (const auto& [k, v] : t)
      if (k > from && v != 0.0) {
        back = k;
        break;
      }
    ASSERT_GT(back, 0u) << what << ": the torque did not come back at the drive";
    EXPECT_TRUE(onAt(end)) << what << ": no torque at the drive " << kSettle << " cycles after the recovery";
    const auto s = byCycle(hw_.snapshot());
    ASSERT_TRUE(s.count(back));
    EXPECT_NE(s.at(back)->torque_applied, 0.0) << what << ": hw/state and the drive disagree on the cycle " << back
                                               << " the torque came back";
    if (s.count(back - 1)) {
      EXPECT_EQ(s.at(back - 1)->torque_applied, 0.0) << what << " at " << back - 1;
    }
    ASSERT_TRUE(s.count(end));
    EXPECT_EQ(s.at(end)->drive_state, YokeState::DRIVE_ENABLED) << what;
  }

  void write(campaign::Row r) {
    r.backend = setup_.backend;
    r.layout = setup_.layout;
    r.test = "rostest campaign_chain_" + setup_.backend + "_" + setup_.layout + ".test (" + r.test + ")";
    if (r.cycles_to_zero_torque) {
      EXPECT_LE(*r.cycles_to_zero_torque, r.bound_cycles) << r.id << ": over its bound";
    }
    std::printf("campaign: [wall %.1f s, cycle %llu] %s.%s.%s: %s cycles (bound %lld), latched %s, detected by %s\n",
                ros::WallTime::now().toSec() - start_wall_, static_cast<unsigned long long>(now()), r.id.c_str(),
                r.backend.c_str(), r.layout.c_str(),
                r.cycles_to_zero_torque ? std::to_string(*r.cycles_to_zero_torque).c_str() : "never on",
                static_cast<long long>(r.bound_cycles), r.latched ? "yes" : "no", r.detected_by.c_str());
    std::fflush(stdout);
    const std::string err = campaign::writeCampaignRow(r);
    EXPECT_TRUE(err.empty()) << err;
  }

 private:
  // SYNC number -> the drive's torque actual in the TPDO1 that followed it.
  std::map<std::uint64_t, std::int64_t> busTorques() const {
    std::map<std::uint64_t, std::int64_t> t;
    std::int64_t syncs = -1;
    for (const auto& x : spy_->snapshot()) {
      if (can::isErrorFrame(x.f)) continue;
      const std::uint32_t id = can::frameId(x.f);
      if (id == can::kSyncCobId && x.f.len <= 1) ++syncs;
      if (id == can::tpdoCobId(1, 1) && x.f.len == 8 && syncs >= 0)
        t[static_cast<std::uint64_t>(syncs)] = static_cast<std::int16_t>(x.f.data[2] | (x.f.data[3] << 8));
    }
    return t;
  }

  ros::NodeHandle nh_;
  Setup setup_;
  std::unique_ptr<CanSpy> spy_;  // before the gate: it listens from the first SYNC
  Recorder<YokeState> hw_;
  Recorder<MotorCommand> commands_;
  Recorder<SafetyVerdict> verdicts_;
  Recorder<SafetyState> safety_;
  std::unique_ptr<HoldGate> gate_;
  std::int64_t offset_ = 0;
  double start_wall_ = ros::WallTime::now().toSec();
};

}  // namespace

TEST(Campaign, TheRosChainFaultsOneAfterTheOther) {
  Campaign c;
  const std::string fixture = "Campaign.TheRosChainFaultsOneAfterTheOther";
  ASSERT_TRUE(c.waitFor(1600)) << "the stack did not start";
  c.findOffset(250, 1500);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_TRUE(c.onAt(1590)) << "no torque held at the drive: the campaign would prove nothing";
  const double held = c.peak(1500, 1600);
  std::unique_ptr<Voice> nan_voice, monitor_voice;  // started a fault ahead (python's start-up takes seconds)

  // 1. A second voice on hw/command, claiming the controller's name from another process: 15 N.m.
  {
    ros::Publisher rogue = c.nh().advertise<MotorCommand>("/pilot/hw/command", 16);
    ASSERT_TRUE(waitUntil([&] { return rogue.getNumSubscribers() > 0; }, 10.0));
    const std::uint64_t from = c.now();
    std::uint64_t flagged = 0;  // the first cycle the hardware saw the rogue: from then on it speaks for sure
    ASSERT_TRUE(waitUntil([&] {
      MotorCommand m;
      m.cycle = 0;  // an old cycle: the lockstep clock does not take it for the yoke's answer
      m.torque = 15.0;
      m.sender = senderId(kController);
      rogue.publish(m);
      ros::WallDuration(0.002).sleep();
      if (!flagged && (c.hw().last()->fault_bits & YokeState::FAULT_UNAUTHORIZED_COMMAND)) flagged = c.now();
      return flagged && c.now() >= flagged + 150;
    }, 60.0)) << "the hardware never saw the rogue's commands";
    const std::uint64_t to = c.now();
    const double p = c.peak(from, to);
    EXPECT_LT(p, held + 0.5) << "the rogue's 15 N.m reached the drive";
    EXPECT_TRUE(c.onAt(to)) << "the rogue took the torque off";
    const std::string det = c.seen(from, to);
    EXPECT_NE(det.find("UNAUTHORIZED_COMMAND"), std::string::npos) << det;
    EXPECT_EQ(det.find("SAFETY_TRIP"), std::string::npos) << det;
    c.write({"rogue_command", "a second publisher on hw/command claiming the controller's name (15 N.m)", "", "",
             "hw/command, from another process", "HardwareGuard publisher + sender check (" + det + ")",
             std::nullopt, 0, true, false, "none needed: ignored and counted (diagnostics 'unauthorized commands')",
             fixture});
  }

  // 2. A second voice on coupling/torque with the coupling node's name: 10 N.m would move the feel's reference by
  // 10 / Ka = 1 rad.
  {
    ros::Publisher rogue = c.nh().advertise<CouplingTorque>("/pilot/coupling/torque", 16);
    ASSERT_TRUE(waitUntil([&] { return rogue.getNumSubscribers() > 0; }, 10.0));
    const std::uint64_t from = c.now();
    const double theta = c.hw().last()->theta_y;
    double worst = 0.0;
    DiagnosticsValue refused(c.nh(), "pilot/controller", "refused coupling torques (not the coupling node, non-finite)");
    ASSERT_TRUE(waitUntil([&] {
      CouplingTorque t;
      t.cycle = c.now();
      t.torque = 10.0;
      t.mode = 2;
      t.sender = senderId("/coupling");
      rogue.publish(t);
      worst = std::max(worst, std::fabs(c.hw().last()->theta_y - theta));
      ros::WallDuration(0.002).sleep();
      return refused.value() > 0 && c.now() >= from + 150;
    }, 60.0)) << "the controller never counted the rogue's torques (diagnostics)";
    const std::uint64_t to = c.now();
    EXPECT_LT(c.peak(from, to), held + 0.5) << "the rogue coupling torque reached the drive";
    EXPECT_LT(worst, 0.02) << "the yoke moved under the rogue coupling torque";
    EXPECT_TRUE(c.onAt(to));
    std::printf("campaign: rogue_coupling_torque: the yoke moved %.6f rad at most\n", worst);
    c.write({"rogue_coupling_torque", "a second publisher on coupling/torque with the coupling node's sender (10 N.m)",
             "", "", "coupling/torque, from another process",
             "ControllerNodelet coupling_publisher check (the yoke did not move: a taken 10 N.m moves the reference "
             "by 1 rad)",
             std::nullopt, 0, true, false, "none needed: ignored and counted", fixture});
  }

  // 3. The controller unloaded from its manager (nodelet unload).
  {
    const auto held_at = c.unloadHeld(kController, [&](std::uint64_t k) { return c.lastCommand() >= k; });
    nan_voice = std::make_unique<Voice>("controller", "nan");  // for fault 4: python starts meanwhile
    ASSERT_TRUE(waitUntil([&] { return c.now() >= c.lastCommand() + 45; }, 60.0));
    const std::uint64_t ref = held_at ? *held_at : c.lastCommand(), until = ref + 45;
    EXPECT_EQ(c.lastCommand(), ref) << "a command after the unload";
    const auto cut = c.cyclesToZero(ref, until);
    ASSERT_TRUE(cut.has_value()) << "the torque at the drive stayed on after the controller was unloaded";
    const std::string det = c.seen(ref, until);
    ASSERT_TRUE(c.load(kController, "active_yoke/Controller"));
    const std::uint64_t reloaded = c.now();
    ASSERT_TRUE(c.waitFor(reloaded + 100));
    const bool latched = !c.onAt(c.now());
    EXPECT_TRUE(latched) << "the torque came back by itself after the controller's reload";
    ASSERT_NE(det.find("SAFETY_TRIP"), std::string::npos) << "no trip to keep through the monitor's reload: " << det;

    // 3b. The monitor reloaded while tripped (issue 18 item 11): the new monitor's "not tripped" must not re-arm
    // the drive; the hardware keeps the trip latched until a reset on the new monitor.
    ASSERT_TRUE(c.unload(kMonitor));
    ASSERT_TRUE(c.load(kMonitor, "active_yoke/Monitor"));
    const std::uint64_t mreloaded = c.now();
    ASSERT_TRUE(c.waitFor(mreloaded + 100));
    {
      const std::uint64_t end = c.now() - 5;
      const auto t = c.driveAt(until, end);
      for (std::uint64_t k = until; k <= end; ++k)
        ASSERT_TRUE(t.count(k) && t.at(k) == 0.0) << "torque at the drive at cycle " << k << " after the reload";
      std::string msg;
      EXPECT_TRUE(c.enableRefused(msg)) << "hw/enable accepted after the tripped monitor's reload";
      EXPECT_NE(msg.find("tripped"), std::string::npos) << msg;
      const auto s = byCycle(c.hw().snapshot());
      EXPECT_TRUE(s.at(end)->fault_bits & YokeState::FAULT_SAFETY_TRIP) << "the latch was lost";
      c.write({"monitor_reload_tripped", "the monitor reloaded (unload, load) while tripped", "", "",
               "the monitor, in the yoke's manager " + c.setup().manager,
               "TripLatch in the hardware (the new monitor's \"not tripped\" is no reset: hw/state keeps "
               "SAFETY_TRIP, hw/enable is refused naming the trip)",
               std::nullopt, 0, true, true, "safety/reset on the new monitor, hw/enable true", fixture});
    }
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(true);
    ASSERT_TRUE(err.empty()) << err;
    c.expectBack(enabling, "controller reload");
    c.write({"controller_unload", "the controller nodelet unloaded (nodelet unload)", "", "",
             "the controller, in the yoke's manager " + c.setup().manager,
             "HardwareGuard command watchdog (safety.watchdog_cycles 5), the monitor's deadline check (" + det + ")",
             cut, static_cast<std::int64_t>(kWatchdogCycles + 2), true, latched,
             "reload the controller nodelet (load_nodelet), safety/reset, hw/enable true", fixture});
  }

  // 4. NaN commands from the controller's own name (a stand-in under /pilot/controller, the real one unloaded):
  // 30 NaN, then finite again.
  {
    Voice& v = *nan_voice;
    ASSERT_TRUE(v.started());
    ASSERT_TRUE(waitUntil([&] { return v.listening() && v.connected("/pilot/hw/command"); }, 30.0))
        << "the stand-in controller did not start, or not every hw/command subscriber connected to it";
    ASSERT_TRUE(c.unload(kController));
    v.speak();
    std::uint64_t first_nan = 0, first_finite = 0;
    ASSERT_TRUE(waitUntil([&] {
      for (const auto& m : c.commands().snapshot()) {
        if (m->sender != senderId(kController)) continue;
        if (!first_nan && !std::isfinite(m->torque)) first_nan = m->cycle;
        if (first_nan && !first_finite && m->cycle > first_nan && std::isfinite(m->torque)) first_finite = m->cycle;
      }
      return first_finite && c.now() >= first_finite + 100;
    }, 120.0)) << "no NaN burst seen on hw/command";
    const auto cut = c.cyclesToZero(first_nan, first_finite);
    ASSERT_TRUE(cut.has_value()) << "a NaN command left torque on at the drive";
    const std::string det = c.seen(first_nan, first_finite + 100);
    EXPECT_NE(det.find("NONFINITE_COMMAND"), std::string::npos) << det;
    const bool latched = !c.onAt(first_finite + 100);
    // Back to the real controller (both speak finite commands for a moment), then the stand-in leaves.
    ASSERT_TRUE(c.load(kController, "active_yoke/Controller"));
    ASSERT_TRUE(c.waitFor(c.now() + 50));
    v.stop();
    std::uint64_t enabling = 0;
    if (latched) {
      enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(det.find("SAFETY_TRIP") != std::string::npos);
      ASSERT_TRUE(err.empty()) << err;
    }
    c.expectBack(latched ? enabling : first_nan, "after the NaN burst");
    c.write({"nan_command", "NaN torque commands from the authorized controller (30 cycles)", "", "",
             "hw/command, a stand-in under the controller's name", "CommandGuard non-finite check (" + det + ")",
             cut, 1, true, latched,
             latched ? "safety/reset, hw/enable true" : "none: the next finite command acts", fixture});
  }

  // 5. The monitor unloaded, with a stray "not tripped" voice on safety/verdict from another process.
  {
    const std::uint32_t run = c.monitorRun();
    ASSERT_NE(run, 0u);
    ros::Publisher fake = c.nh().advertise<SafetyVerdict>("/pilot/safety/verdict", 100);
    ros::WallTimer lie = c.nh().createWallTimer(ros::WallDuration(0.002), [&](const ros::WallTimerEvent&) {
      SafetyVerdict v;
      v.cycle = c.now();
      v.samples_judged = 1000000;
      v.run_id = c.hw().last()->run_id;
      v.monitor_run = run;
      v.sender = senderId(kMonitor);
      fake.publish(v);
    });
    ASSERT_TRUE(waitUntil([&] { return static_cast<int>(fake.getNumSubscribers()) >= subscriberNodes("/pilot/safety/verdict"); }, 30.0))
        << "not every safety/verdict subscriber connected to the stray publisher";
    ASSERT_TRUE(c.unload(kMonitor));
    monitor_voice = std::make_unique<Voice>("monitor", "future");  // for fault 6: python starts meanwhile
    const std::uint64_t ref = c.frozenVerdict(40), until = ref + 40;
    ASSERT_GT(ref, 0u) << "the hardware's verdict in force kept moving without the monitor";
    c.expectVerdictFrozen(ref, until, "stray verdicts");
    const auto cut = c.cyclesToZero(ref, until);
    ASSERT_TRUE(cut.has_value()) << "the torque stayed on without the monitor";
    std::string msg;
    EXPECT_TRUE(c.enableRefused(msg)) << "hw/enable accepted on the stray verdicts";
    lie.stop();
    const std::string det = c.seen(ref, until);
    ASSERT_TRUE(c.load(kMonitor, "active_yoke/Monitor"));
    const std::uint64_t reloaded = c.now();
    ASSERT_TRUE(c.waitFor(reloaded + 100));
    const bool latched = !c.onAt(c.now());
    EXPECT_TRUE(latched) << "the torque came back by itself with the reloaded monitor";
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(false);
    ASSERT_TRUE(err.empty()) << err;
    c.expectBack(enabling, "monitor reload");
    c.write({"monitor_unload", "the monitor nodelet unloaded (nodelet unload) while a stray process publishes "
             "\"not tripped\" verdicts with the monitor's sender", "", "",
             "the monitor, in the yoke's manager " + c.setup().manager,
             "VerdictHeartbeat (safety.verdict_timeout 20 cycles; stray verdicts refused by the publisher check; " +
                 det + ")",
             cut, static_cast<std::int64_t>(kVerdictTimeoutCycles + 2), true, latched,
             "reload the monitor nodelet (load_nodelet), hw/enable true", fixture});
  }

  // 6, 7. A monitor stand-in under the monitor's own name (passes the identity check) that judges a cycle the
  // hardware has not produced, or another run of the hardware.
  for (const std::string mode : {"future", "other_run"}) {
    const std::uint32_t run = c.monitorRun();
    Voice& v = *monitor_voice;
    ASSERT_TRUE(v.started());
    ASSERT_TRUE(waitUntil([&] { return v.listening() && v.connected("/pilot/safety/verdict"); }, 30.0))
        << "the stand-in monitor did not start, or not every safety/verdict subscriber connected to it";
    ASSERT_TRUE(c.unload(kMonitor));
    v.speak();
    const std::uint64_t ref = c.frozenVerdict(40), until = ref + 40;
    ASSERT_GT(ref, 0u) << mode << ": the stand-in's verdicts kept the hardware's verdict in force moving";
    EXPECT_LE(ref, c.lastVerdict(run) + 1) << "the last verdict the hardware took is not the monitor's";
    std::uint64_t fakes = 0;
    ASSERT_TRUE(waitUntil([&] {
      fakes = 0;
      for (const auto& m : c.verdicts().snapshot()) fakes += m->monitor_run == 0x5EED;
      return fakes > 30;
    }, 120.0)) << mode << ": the stand-in monitor did not speak";
    c.expectVerdictFrozen(ref, until, mode);
    const auto cut = c.cyclesToZero(ref, until);
    ASSERT_TRUE(cut.has_value()) << mode << ": the stand-in's verdicts kept the torque on";
    std::string msg;
    EXPECT_TRUE(c.enableRefused(msg)) << mode << ": hw/enable accepted on the stand-in's verdicts";
    const std::string det = c.seen(ref, until);
    v.stop();
    if (mode == "future") monitor_voice = std::make_unique<Voice>("monitor", "other_run");
    ASSERT_TRUE(c.load(kMonitor, "active_yoke/Monitor"));
    const std::uint64_t reloaded = c.now();
    ASSERT_TRUE(c.waitFor(reloaded + 100));
    const bool latched = !c.onAt(c.now());
    EXPECT_TRUE(latched) << mode;
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(false);
    ASSERT_TRUE(err.empty()) << err;
    c.expectBack(enabling, mode);
    const bool future = mode == "future";
    c.write({future ? "verdict_future_cycle" : "verdict_other_run",
             future ? "\"not tripped\" verdicts for a cycle 1000 ahead of the hardware's, under the monitor's name"
                    : "\"not tripped\" verdicts on another run_id of the hardware, under the monitor's name",
             "", "", "safety/verdict, a stand-in under the monitor's name (the real one unloaded)",
             "VerdictHeartbeat (only a verdict on an existing state of this run is a heartbeat; " + det + ")", cut,
             static_cast<std::int64_t>(kVerdictTimeoutCycles + 2), true, latched,
             "the stand-in gone, reload the monitor nodelet, hw/enable true", fixture});
  }

  // 8. The recorder killed (SIGKILL): the clock stops waiting for it, the yoke does not notice.
  {
    std::string why;
    const int pid = nodePid("/record", why);
    ASSERT_GT(pid, 0) << why;
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    const std::uint64_t from = c.now();
    ASSERT_TRUE(c.waitFor(from + 300)) << "the yoke stopped with the recorder";
    const std::uint64_t to = c.now();
    const auto t = c.driveAt(from, to);
    for (std::uint64_t k = from; k <= to; ++k) ASSERT_TRUE(t.count(k) && std::fabs(t.at(k)) > kOn) << k;
    const std::string det = c.seen(from, to);
    EXPECT_EQ(det, "hw/state none") << det;
    c.write({"recorder_kill", "the lockstep recorder killed (SIGKILL)", "", "", "the recorder's process",
             "LockstepGate recorder_timeout (the clock stops waiting for its acknowledgements); the yoke: " + det,
             std::nullopt, 0, true, false, "none needed: the bag ends there, the yoke runs on", fixture});
  }

  // 9, 10 (CAN only: the simulated drive lives in the yoke's process and stops with it). The process that hosts
  // the yoke's hardware (the CAN master), controller and monitor hung (SIGSTOP), then continued; then killed
  // (SIGKILL). Nothing in it can act: the drive's own consumer of the master's heartbeat (0x1016) must quick-stop
  // it. Wall time, read on the bus: the drive's EMCY 0x8130, then its torque actual 0x6077 and statusword by SDO.
  // In lockstep the hardware configures no RPDO deadline (0x1400:05), so the consumer acts alone; in real time
  // the 50 ms RPDO deadline acts first (docs/safety.md section 0, the loop stall row).
  if (!c.spy()) return;
  ros::NodeHandle nh;
  int consumer_ms = 0, master_hb_ms = 0;
  nh.getParam("/pilot/hardware/bench_config/yokes/pilot/drive/master_heartbeat_consumer_ms", consumer_ms);
  nh.getParam("/pilot/hardware/bench_config/master/heartbeat_ms", master_hb_ms);
  ASSERT_GT(consumer_ms, 0);
  // The consumer counts from the master's last heartbeat, at most one period before the signal; + 100 ms for the
  // virtual drive's polling and the hub on a loaded host.
  const std::int64_t bound_ms = consumer_ms + 100;
  std::string why;
  const int pid = nodePid(c.setup().manager, why);
  ASSERT_GT(pid, 0) << why;
  auto drive_stop = [&](int sig, const std::string& id, const std::string& what) -> std::optional<std::int64_t> {
    const double t_sig = monotonicNow();
    EXPECT_EQ(::kill(pid, sig), 0);
    double t_emcy = 0.0;
    const bool seen = waitUntil([&] {
      for (const auto& x : c.spy()->snapshot()) {
        can::EmcyMessage m;
        if (x.t > t_sig && can::decodeEmcy(x.f, m) && m.node_id == 1 && m.error_code == 0x8130) {
          t_emcy = x.t;
          return true;
        }
      }
      return false;
    }, 10.0);
    EXPECT_TRUE(seen) << id << ": no EMCY 0x8130 (heartbeat consumer) from the drive";
    if (!seen) return std::nullopt;
    const auto torque = c.spy()->upload(1, 0x6077, 0);
    const auto sw = c.spy()->upload(1, 0x6041, 0);
    EXPECT_TRUE(torque && *torque == 0u) << id << ": torque actual after the quick stop";
    EXPECT_TRUE(sw && can::driveStateFromStatusword(static_cast<std::uint16_t>(*sw)) ==
                          can::DriveState::kQuickStopActive)
        << id << ": statusword";
    const auto ms = static_cast<std::int64_t>(std::lround((t_emcy - t_sig) * 1e3));
    std::printf("campaign: %s: %s: the drive quick-stopped %lld ms after the signal (0x1016: %d ms, master heartbeat "
                "%d ms)\n", id.c_str(), what.c_str(), static_cast<long long>(ms), consumer_ms, master_hb_ms);
    return ms;
  };
  const std::string rt = " [real time: cycles = ms at 1 kHz]";
  {
    ASSERT_TRUE(c.onAt(c.now() - 1));
    const auto ms = drive_stop(SIGSTOP, "yoke_process_hang", "SIGSTOP");
    ::kill(pid, SIGCONT);  // whatever happened, never leave it stopped
    ASSERT_TRUE(ms.has_value());
    const std::uint64_t cont = c.now();
    ASSERT_TRUE(c.waitFor(cont + 100)) << "the yoke did not run again after SIGCONT";
    const std::string det = c.seen(cont, c.now());
    EXPECT_FALSE(c.onAt(c.now())) << "the torque came back by itself after SIGCONT";
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(det.find("SAFETY_TRIP") != std::string::npos);
    ASSERT_TRUE(err.empty()) << err << " (" << det << ")";
    c.expectBack(enabling, "after SIGCONT");
    c.write({"yoke_process_hang", "the process of the yoke's hardware (CAN master), controller and monitor stopped "
             "(SIGSTOP) for the drive's heartbeat consumer time, then continued" + rt, "", "",
             "the manager " + c.setup().manager + " (SIGSTOP)",
             "the drive's consumer of the master heartbeat (0x1016 " + std::to_string(consumer_ms) +
                 " ms, 0x6007 quick stop, EMCY 0x8130); after SIGCONT: " + det,
             ms, bound_ms, false, true,
             det.find("SAFETY_TRIP") != std::string::npos ? "safety/reset, hw/enable true" : "hw/enable true",
             fixture});
  }
  {
    ASSERT_TRUE(c.onAt(c.now() - 1));
    const auto ms = drive_stop(SIGKILL, "yoke_process_kill", "SIGKILL");
    ASSERT_TRUE(ms.has_value());
    c.write({"yoke_process_kill", "the process of the yoke's hardware (CAN master), controller and monitor killed "
             "(SIGKILL: a crash of any of its nodelets)" + rt, "", "", "the manager " + c.setup().manager + " (SIGKILL)",
             "the drive's consumer of the master heartbeat (0x1016 " + std::to_string(consumer_ms) +
                 " ms, 0x6007 quick stop, EMCY 0x8130)",
             ms, bound_ms, false, true, "restart the launch (the drive then needs hw/enable true)", fixture});
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("campaign_test")
