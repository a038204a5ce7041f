// Issue 9: no torque without a live monitor, whatever else speaks for it. Three stacks, one test each (the .test
// files pick theirs with --gtest_filter): the monitor killed (safety_chain.test), unloaded from its manager with a
// second monitor nodelet in the same manager (safety_chain_unload.test), and stopped with SIGSTOP, then continued
// (safety_chain_stop.test: a hung or starved monitor whose verdicts come late).
#include "suite_fixture.h"

#include <signal.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <std_srvs/SetBool.h>

#include "active_yoke/SafetyState.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/safety/sender_identity.h"

using namespace active_yoke;
using namespace active_yoke::rostest;


TEST(SafetyChain, MonitorKilledMeansZeroTorqueWithinTheVerdictTimeout) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyVerdict> verdicts(nh, "/pilot/safety/verdict");
  LockstepGate gate(nh, [&] { return hw.connected() && verdicts.connected(); });

  ASSERT_TRUE(waitCycle(hw, 1000, simBudget(1.0)));
  {
    const auto before = hw.last();
    EXPECT_EQ(before->drive_state, YokeState::DRIVE_ENABLED);
    EXPECT_GT(std::fabs(before->torque_applied), 0.5) << "no torque to cut: the test would prove nothing";
    EXPECT_GE(before->verdict_cycle + 2, before->cycle) << "the hardware steps ahead of its monitor";
  }
  // A second "not tripped" voice on the verdict topic, as a debugging monitor would be.
  ros::Publisher fake = nh.advertise<SafetyVerdict>("/pilot/safety/verdict", 100);
  std::string why;
  ASSERT_TRUE(killNode("/pilot/monitor", "rostest: monitor killed on purpose", why)) << why;
  ros::Timer lie = nh.createTimer(ros::Duration(0.001), [&](const ros::TimerEvent&) {
    SafetyVerdict v;
    v.cycle = hw.last() ? hw.last()->cycle : 0;
    v.samples_judged = 1000000;
    v.tripped = false;
    fake.publish(v);
  });

  std::uint64_t last_real = 0;
  ASSERT_TRUE(waitUntil([&] {
    last_real = 0;
    for (const auto& v : verdicts.snapshot())
      if (v->samples_judged < 1000000) last_real = std::max<std::uint64_t>(last_real, v->cycle);
    return hw.last()->cycle >= last_real + 60;
  }, 120.0)) << "the hardware stopped advancing after the monitor died";
  const auto states = byCycle(hw.snapshot());
  const std::uint64_t bound = last_real + 20 + 2;  // verdict_timeout = 20 cycles, + the cycle it is applied in
  for (std::uint64_t k = bound; k <= last_real + 60; ++k) {
    ASSERT_TRUE(states.count(k)) << "hw/state " << k << " missing";
    EXPECT_EQ(states.at(k)->torque_applied, 0.0) << "torque " << k - last_real << " cycles after the last verdict";
    EXPECT_NE(states.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
    EXPECT_TRUE(states.at(k)->fault_bits & YokeState::FAULT_VERDICT_STALE) << k;
    EXPECT_EQ(states.at(k)->verdict_cycle, last_real) << "a fake verdict was taken at " << k;
  }
  // Not a moment too early either: within the bound the monitor's last verdict still counts.
  EXPECT_EQ(states.at(last_real + 10)->drive_state, YokeState::DRIVE_ENABLED);

  std_srvs::SetBool enable;
  enable.request.data = true;
  ASSERT_TRUE(ros::service::call("/pilot/hw/enable", enable));
  EXPECT_FALSE(enable.response.success) << enable.response.message;
  EXPECT_NE(enable.response.message.find("verdict"), std::string::npos) << enable.response.message;
}

namespace {

constexpr std::uint64_t kVerdictTimeoutCycles = 20;  // config/yoke.yaml safety.verdict_timeout / T

// The newest cycle judged by verdicts of `monitor` (by their sender), 0 if none.
std::uint64_t lastVerdictOf(const Recorder<SafetyVerdict>& verdicts, const std::string& monitor) {
  std::uint64_t last = 0;
  for (const auto& v : verdicts.snapshot())
    if (v->sender == senderId(monitor) && v->samples_judged > 0) last = std::max<std::uint64_t>(last, v->cycle);
  return last;
}

// From the cycle the bound allows on, up to `until`: zero torque, drive off, FAULT_VERDICT_STALE, and the verdict in
// force still the monitor's last one (nothing else was taken).
void expectCutWithinTheVerdictTimeout(const Recorder<YokeState>& hw, std::uint64_t last_real, std::uint64_t until) {
  const auto states = byCycle(hw.snapshot());
  const std::uint64_t bound = last_real + kVerdictTimeoutCycles + 2;  // + the cycle it is applied in
  for (std::uint64_t k = bound; k <= until; ++k) {
    ASSERT_TRUE(states.count(k)) << "hw/state " << k << " missing";
    EXPECT_EQ(states.at(k)->torque_applied, 0.0) << "torque " << k - last_real << " cycles after the last verdict";
    EXPECT_NE(states.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
    EXPECT_TRUE(states.at(k)->fault_bits & YokeState::FAULT_VERDICT_STALE) << k;
    EXPECT_EQ(states.at(k)->verdict_cycle, last_real) << "another verdict was taken at " << k;
  }
  EXPECT_EQ(states.at(last_real + 10)->drive_state, YokeState::DRIVE_ENABLED) << "cut before the bound";
}

// The hardware's diagnostics value `key` (its status whose name contains `status_part`), -1 until seen.
class DiagnosticsValue {
 public:
  DiagnosticsValue(ros::NodeHandle& nh, std::string status_part, std::string key)
      : part_(std::move(status_part)), key_(std::move(key)) {
    sub_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100, [this](const auto& m) {
      for (const auto& st : m->status) {
        if (st.name.find(part_) == std::string::npos) continue;
        for (const auto& kv : st.values)
          if (kv.key == key_) value_ = std::atof(kv.value.c_str());
      }
    });
  }
  double value() const { return value_; }

 private:
  std::string part_, key_;
  std::atomic<double> value_{-1.0};
  ros::Subscriber sub_;
};

}  // namespace

TEST(SafetyChain, MonitorUnloadedFromItsManagerMeansZeroTorqueAndASecondMonitorNodeletIsRefused) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyVerdict> verdicts(nh, "/pilot/safety/verdict");
  DiagnosticsValue refused(nh, "hardware", "refused verdicts (not the monitor)");
  LockstepGate gate(nh, [&] { return hw.connected() && verdicts.connected(); });

  ASSERT_TRUE(waitCycle(hw, 1000, simBudget(1.0)));
  {
    const auto before = hw.last();
    EXPECT_EQ(before->drive_state, YokeState::DRIVE_ENABLED);
    EXPECT_GT(std::fabs(before->torque_applied), 0.5) << "no torque to cut: the test would prove nothing";
  }
  // The debugging monitor in the same manager speaks too: its verdicts share the manager's publisher name.
  ASSERT_TRUE(waitUntil([&] { return refused.value() > 0; }, 30.0))
      << "the second monitor nodelet's verdicts were not refused (or no diagnostics)";
  ASSERT_GT(lastVerdictOf(verdicts, "/pilot/monitor_debug"), 0u) << "the second monitor sent no verdicts";

  nodelet::NodeletUnload unload;
  unload.request.name = "/pilot/monitor";
  ASSERT_TRUE(ros::service::call("/pilot/manager/unload_nodelet", unload));
  ASSERT_TRUE(unload.response.success);

  std::uint64_t last_real = 0;
  ASSERT_TRUE(waitUntil([&] {
    last_real = lastVerdictOf(verdicts, "/pilot/monitor");
    return hw.last()->cycle >= last_real + 60;
  }, 120.0)) << "the hardware stopped advancing after the monitor was unloaded";
  // The second monitor kept judging and sending "not tripped" all along.
  EXPECT_GT(lastVerdictOf(verdicts, "/pilot/monitor_debug"), last_real + 30);
  expectCutWithinTheVerdictTimeout(hw, last_real, last_real + 60);
}

TEST(SafetyChain, MonitorStoppedThenContinuedMeansZeroTorqueThatStaysOff) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyVerdict> verdicts(nh, "/pilot/safety/verdict");
  LockstepGate gate(nh, [&] { return hw.connected() && verdicts.connected(); });

  ASSERT_TRUE(waitCycle(hw, 1000, simBudget(1.0)));
  ASSERT_GT(std::fabs(hw.last()->torque_applied), 0.5) << "no torque to cut: the test would prove nothing";
  std::string why;
  const int pid = nodePid("/pilot/monitor", why);
  ASSERT_GT(pid, 0) << why;
  ASSERT_EQ(::kill(pid, SIGSTOP), 0);
  std::uint64_t last_real = 0;
  const bool advanced = waitUntil([&] {
    last_real = lastVerdictOf(verdicts, "/pilot/monitor");
    return hw.last()->cycle >= last_real + 60;
  }, 120.0);
  ::kill(pid, SIGCONT);  // whatever happened, never leave the monitor stopped
  ASSERT_TRUE(advanced) << "the hardware stopped advancing while the monitor was stopped";
  expectCutWithinTheVerdictTimeout(hw, last_real, last_real + 60);

  // The monitor runs again and catches up: its verdicts are fresh again, but the drive stays off (a stale verdict
  // never re-enables by itself) until hw/enable.
  const std::uint64_t k_cont = hw.last()->cycle;
  ASSERT_TRUE(waitUntil([&] { return lastVerdictOf(verdicts, "/pilot/monitor") > k_cont + 50; }, 120.0))
      << "the continued monitor did not judge new states";
  const auto states = byCycle(hw.snapshot());
  for (std::uint64_t k = last_real + kVerdictTimeoutCycles + 2; k <= hw.last()->cycle; ++k) {
    if (!states.count(k)) continue;
    ASSERT_EQ(states.at(k)->torque_applied, 0.0) << "torque came back by itself at " << k;
  }
  std_srvs::SetBool enable;
  enable.request.data = true;
  ASSERT_TRUE(ros::service::call("/pilot/hw/enable", enable));
  EXPECT_TRUE(enable.response.success) << enable.response.message;
}

ACTIVE_YOKE_ROSTEST_MAIN("safety_chain_test")

// Issue 18 item 11. Seen failing before the fix: the reloaded monitor's "not tripped" re-armed the hardware (hw/enable
// accepted at once) and it started cold (no I2T trip).
TEST(SafetyChain, MonitorReloadedAfterATripKeepsTheLatchAndTheHeat) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<SafetyState> safety(nh, "/pilot/safety/state");
  LockstepGate gate(nh, [&] { return hw.connected() && safety.connected(); });
  ASSERT_TRUE(waitUntil([&] { return hw.last() && (hw.last()->fault_bits & YokeState::FAULT_SAFETY_TRIP); }, 120.0))
      << "the spike did not trip the monitor";
  // The old monitor's thermal state is on the parameter server (written once a second, wall clock).
  double energy = 0.0;
  ASSERT_TRUE(waitUntil([&] { return nh.getParam("/pilot/monitor/thermal_state/energy", energy) && energy > 10.0; },
                        30.0))
      << "no persisted I2t state (energy " << energy << ")";

  nodelet::NodeletUnload unload;
  unload.request.name = "/pilot/monitor";
  ASSERT_TRUE(ros::service::call("/pilot/manager/unload_nodelet", unload));
  ASSERT_TRUE(unload.response.success);
  const std::uint64_t unloaded_at = hw.last()->cycle;
  nodelet::NodeletLoad load;
  load.request.name = "/pilot/monitor";
  load.request.type = "active_yoke/Monitor";
  ASSERT_TRUE(ros::service::call("/pilot/manager/load_nodelet", load));
  ASSERT_TRUE(load.response.success);

  // The new monitor judges the run: the hardware's verdict in force moves on again.
  ASSERT_TRUE(waitUntil([&] { return hw.last()->verdict_cycle > unloaded_at + 100; }, 120.0))
      << "the reloaded monitor does not keep the hardware's heartbeat";
  const auto states = byCycle(hw.snapshot());
  for (const auto& [k, s] : states) {
    if (k <= unloaded_at) continue;
    ASSERT_NE(s->drive_state, YokeState::DRIVE_ENABLED) << k;
    ASSERT_TRUE(s->fault_bits & YokeState::FAULT_SAFETY_TRIP) << "the latch was lost at " << k;
  }
  std_srvs::SetBool enable;
  enable.request.data = true;
  ASSERT_TRUE(ros::service::call("/pilot/hw/enable", enable));
  EXPECT_FALSE(enable.response.success) << enable.response.message;
  EXPECT_NE(enable.response.message.find("tripped"), std::string::npos) << enable.response.message;
  // The new monitor resumed the heat: far beyond the I2t level, it trips I2T itself.
  ASSERT_TRUE(waitUntil([&] { return safety.last() && safety.last()->tripped; }, 30.0));
  EXPECT_EQ(safety.last()->reason, SafetyState::REASON_I2T) << safety.last()->detail;
}

