// The fault campaign of the ROS chain (issue 18, docs/safety.md section 4): the fixture its tests share
// (campaign_chain.cpp: the nodelet layouts; campaign_chain_nodes.cpp: plain nodes). What "at the drive" means and
// how cycles are counted: campaign_chain.cpp's file comment.
#pragma once

#ifndef ACTIVE_YOKE_NODE_DIR
#define ACTIVE_YOKE_NODE_DIR ""  // Restarted: the devel space's node executables (cmake/rostests.cmake)
#endif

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
  std::string suite;  // the rows' test: rostest <suite>_<backend>_<layout>.test
  double per_mille = 0.0;  // CAN: N.m at the gear output per unit of the drive's torque actual
};

Setup readSetup() {
  ros::NodeHandle pnh("~"), nh;
  Setup s;
  pnh.param<std::string>("backend", s.backend, "sim");
  pnh.param<std::string>("layout", s.layout, "one_process");
  pnh.param<std::string>("manager", s.manager, "/yokes_manager");
  pnh.param<std::string>("bus", s.bus, "");
  pnh.param<std::string>("suite", s.suite, "campaign_chain");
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

// A node of the stack started again by this test under its old name `name` in `ns`, with `remap` (FROM:=TO or
// empty) and its parameters (they stay on the parameter server); ended (SIGINT) with this object.
class Restarted {
 public:
  Restarted(const std::string& type, const std::string& name, const std::string& ns, const std::string& remap = "") {
    const std::string exe = std::string(ACTIVE_YOKE_NODE_DIR) + "/" + type;
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string n = "__name:=" + name, s = "__ns:=" + ns;
      if (remap.empty())
        ::execl(exe.c_str(), exe.c_str(), n.c_str(), s.c_str(), static_cast<char*>(nullptr));
      else
        ::execl(exe.c_str(), exe.c_str(), n.c_str(), s.c_str(), remap.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Restarted() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGINT);
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      ::usleep(50000);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }

 private:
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
  // `also_ready`: what else must hold before this test takes part in the lockstep clock (nothing moves before).
  explicit Campaign(std::function<bool()> also_ready = [] { return true; })
      : setup_(readSetup()),
        hw_(nh_, "/pilot/hw/state"),
        commands_(nh_, "/pilot/hw/command"),
        verdicts_(nh_, "/pilot/safety/verdict"),
        safety_(nh_, "/pilot/safety/state") {
    if (setup_.backend == "can") spy_ = std::make_unique<CanSpy>(setup_.bus);
    gate_ = std::make_unique<HoldGate>(nh_, [this, ready = std::move(also_ready)] {
      return hw_.connected() && commands_.connected() && verdicts_.connected() && safety_.connected() && ready();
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
    return held("unload " + name, [&] { return unload(name); }, answered);
  }
  // The same with any action `act` (a signal to a node's process, ...), named `what`.
  std::optional<std::uint64_t> held(const std::string& what, const std::function<bool()>& act,
                                    const std::function<bool(std::uint64_t)>& answered) {
    const std::uint64_t k = now() + 3;
    gate_->holdAt(k);
    const bool was_held = waitUntil([&] { return gate_->withheld() == k && now() == k && answered(k); }, 10.0);
    const bool ok = act();
    const bool clean = was_held && now() == k;
    gate_->release();
    EXPECT_TRUE(ok) << what;
    if (!clean) std::printf("campaign: the clock went on during %s (slow)\n", what.c_str());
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
    if (ok && hw_.last()) {
      enable_accepted_at_ = hw_.last()->cycle;
      enable_accepted_cmes_ = hw_.last()->torque_measured;
    }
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
    ASSERT_GT(back, 0u) << what << ": the torque did not come back at the drive (" << recoveryText(from, end) << ")";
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

  // What hw/state said over [from, to] (for a recovery that failed: was the enable taken, what stopped it).
  std::string recoveryText(std::uint64_t from, std::uint64_t to) const {
    const auto s = byCycle(hw_.snapshot());
    std::uint64_t enabled = 0, first_enabled = 0, last_enabled = 0;
    std::uint32_t bits = 0;
    double cmes = 0.0;
    for (std::uint64_t k = from; k <= to; ++k) {
      if (!s.count(k)) continue;
      const auto& m = s.at(k);
      bits |= m->fault_bits;
      cmes = std::max(cmes, std::fabs(m->torque_measured));
      if (m->drive_state == YokeState::DRIVE_ENABLED) {
        ++enabled;
        if (!first_enabled) first_enabled = k;
        last_enabled = k;
      }
    }
    std::ostringstream o;
    o << "hw/state " << from << "-" << to << ": DRIVE_ENABLED in " << enabled << " cycles (" << first_enabled << "-"
      << last_enabled << "), fault bits " << bitsText(bits) << ", |C_mes| up to " << cmes << " N.m; hw/enable "
      << "accepted at cycle " << enable_accepted_at_ << " (|C_mes| " << enable_accepted_cmes_ << " N.m)";
    return o.str();
  }

  void write(campaign::Row r) {
    r.backend = setup_.backend;
    r.layout = setup_.layout;
    r.test = "rostest " + setup_.suite + "_" + setup_.backend + "_" + setup_.layout + ".test (" + r.test + ")";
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
  std::uint64_t enable_accepted_at_ = 0;  // the newest hw/state when hw/enable last answered success
  double enable_accepted_cmes_ = 0.0;
  double start_wall_ = ros::WallTime::now().toSec();
};

}  // namespace
