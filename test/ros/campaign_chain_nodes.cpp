// The fault campaign of the ROS chain in the plain-node layout (issue 18, docs/safety.md section 4; layout `nodes`,
// use_nodelets:=false): the faults only this layout allows, one after the other on one launch
// (campaign_stack_nodes.launch; campaign_chain_{sim,can}_nodes.test), one row each:
//   stale_state       hw/state withheld from the controller and the monitor for 40 cycles while the hardware runs
//                     (the relay in this test: the hardware's own loop and its hw/state go on, what reads them
//                     sees nothing);
//   controller_kill   the controller's process SIGKILLed, then started again by this test;
//   controller_hang   the controller's process SIGSTOPped, continued (SIGCONT) 45 cycles later;
//   monitor_kill      the monitor's process SIGKILLed, then started again by this test;
//   monitor_hang      the monitor's process SIGSTOPped, continued 40 cycles after its last verdict and 1 s (wall) after
//                     the stop (longer than its lockstep_stale_wall: its own stop is not the hardware's silence).
// "At the drive", the cycle counting and the rows: campaign_chain.cpp's file comment (the same fixture). A cut is
// measured from the last good cycle of what failed: the last state relayed, the last command (taken while the
// lockstep clock waits for this test, so the command was delivered everywhere before the signal), the monitor's
// last verdict in force at the hardware (hw/state verdict_cycle, which must then stay frozen).
#include <chrono>
#include <thread>

#include "campaign_chain_fixture.h"

namespace {

// hw/state on to the controller and the monitor (campaign/hw_state), except the states of cycles [from, to).
class StateRelay {
 public:
  explicit StateRelay(ros::NodeHandle& nh) {
    pub_ = nh.advertise<YokeState>("/pilot/campaign/hw_state", 100);
    sub_ = nh.subscribe<YokeState>("/pilot/hw/state", 100, [this](const YokeState::ConstPtr& m) {
      if (m->cycle >= from_.load() && m->cycle < to_.load()) {
        withheld_.fetch_add(1);
        return;
      }
      pub_.publish(m);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  // The controller and the monitor listen (their two processes).
  bool ready() const { return pub_.getNumSubscribers() >= 2; }
  void withhold(std::uint64_t from, std::uint64_t to) {
    withheld_ = 0;
    to_ = to;
    from_ = from;
  }
  std::uint64_t withheld() const { return withheld_.load(); }

 private:
  std::atomic<std::uint64_t> from_{~std::uint64_t{0}}, to_{0}, withheld_{0};
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

int pidOf(const std::string& node) {
  std::string why;
  const int pid = nodePid(node, why);
  EXPECT_GT(pid, 0) << why;
  return pid;
}

// Every subscriber of `topic` lists `node` among its publishers' connections (the master says `node` publishes it
// and the subscribers' count matches): a restarted node is back in the graph.
bool publishes(const std::string& node, const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
  const auto& pubs = payload[0];
  for (int i = 0; i < pubs.size(); ++i) {
    if (std::string(pubs[i][0]) != topic) continue;
    for (int j = 0; j < pubs[i][1].size(); ++j)
      if (std::string(pubs[i][1][j]) == node) return true;
  }
  return false;
}

}  // namespace

TEST(CampaignNodes, TheFaultsOfSeparateProcessesOneAfterTheOther) {
  ros::NodeHandle nh;
  StateRelay relay(nh);
  Campaign c([&] { return relay.ready(); });
  const std::string fixture = "CampaignNodes.TheFaultsOfSeparateProcessesOneAfterTheOther";
  ASSERT_TRUE(c.waitFor(1600)) << "the stack did not start";
  c.findOffset(250, 1500);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_TRUE(c.onAt(1590)) << "no torque held at the drive: the campaign would prove nothing";
  std::vector<std::unique_ptr<Restarted>> restarted;

  // 1. hw/state withheld from the controller and the monitor for 40 cycles; the hardware's loop runs on.
  {
    constexpr std::uint64_t kWithheld = 40;
    const std::uint64_t from = c.now() + 5, to = from + kWithheld, ref = from - 1;
    relay.withhold(from, to);
    ASSERT_TRUE(c.waitFor(to + 100)) << "the hardware stopped with its readers' input";
    EXPECT_EQ(relay.withheld(), kWithheld) << "the relay did not withhold the states of " << from << "-" << to - 1;
    for (const auto& m : c.commands().snapshot())
      if (m->sender == senderId(kController)) {
        ASSERT_FALSE(m->cycle >= from && m->cycle < to) << "a command for withheld state " << m->cycle;
      }
    const auto cut = c.cyclesToZero(ref, to);
    ASSERT_TRUE(cut.has_value()) << "the torque at the drive stayed on while hw/state was withheld";
    const std::string det = c.seen(ref, to + 100);
    EXPECT_NE(det.find("COMMAND_TIMEOUT"), std::string::npos) << det;
    EXPECT_NE(det.find("VERDICT_STALE"), std::string::npos) << det;
    const bool latched = !c.onAt(to + 100);
    EXPECT_TRUE(latched) << "the torque came back by itself when hw/state flowed again";
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(det.find("SAFETY_TRIP") != std::string::npos);
    ASSERT_TRUE(err.empty()) << err << " (" << det << ")";
    c.expectBack(enabling, "after the stale hw/state");
    c.write({"stale_state", "hw/state withheld from the controller and the monitor for 40 cycles while the hardware "
             "loop runs (a relay in their input)", "", "", "hw/state between the hardware and its readers",
             "HardwareGuard command watchdog (safety.watchdog_cycles 5), then VerdictHeartbeat (" + det + ")",
             cut, static_cast<std::int64_t>(kWatchdogCycles + 2), true, latched,
             det.find("SAFETY_TRIP") != std::string::npos ? "the input back, safety/reset, hw/enable true"
                                                          : "the input back, hw/enable true",
             fixture});
  }

  // 2, 3. The controller's process killed (then started again) and stopped (then continued).
  for (const int sig : {SIGKILL, SIGSTOP}) {
    const bool kill = sig == SIGKILL;
    const std::string id = kill ? "controller_kill" : "controller_hang";
    const int pid = pidOf(kController);
    ASSERT_GT(pid, 0);
    const auto held_at = c.held(id, [&] { return ::kill(pid, sig) == 0; },
                                [&](std::uint64_t k) { return c.lastCommand() >= k; });
    ASSERT_TRUE(waitUntil([&] { return c.now() >= c.lastCommand() + 45; }, 60.0));
    const std::uint64_t ref = held_at ? *held_at : c.lastCommand(), until = ref + 45;
    if (!kill) ::kill(pid, SIGCONT);
    const auto cut = c.cyclesToZero(ref, until);
    ASSERT_TRUE(cut.has_value()) << id << ": the torque at the drive stayed on";
    if (kill) {
      restarted.push_back(std::make_unique<Restarted>("controller", "controller", "/pilot", "hw/state:=campaign/hw_state"));
      ASSERT_TRUE(restarted.back()->started());
      ASSERT_TRUE(waitUntil([&] { return c.lastCommand() > until; }, 60.0)) << "the restarted controller is silent";
    }
    const std::uint64_t back = c.now();
    ASSERT_TRUE(c.waitFor(back + 100));
    const std::string det = c.seen(ref, c.now());
    EXPECT_NE(det.find("COMMAND_TIMEOUT"), std::string::npos) << det;
    EXPECT_NE(det.find("DEADLINE_MISS"), std::string::npos) << det;
    const bool latched = !c.onAt(c.now());
    EXPECT_TRUE(latched) << id << ": the torque came back by itself with the controller";
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(true);
    ASSERT_TRUE(err.empty()) << err;
    c.expectBack(enabling, id);
    c.write({id, kill ? "the controller's process killed (SIGKILL)"
                      : "the controller's process stopped (SIGSTOP), continued (SIGCONT) 45 cycles after its last "
                        "command",
             "", "", "the controller node /pilot/controller (its own process)",
             "HardwareGuard command watchdog (safety.watchdog_cycles 5), the monitor's deadline check (" + det + ")",
             cut, static_cast<std::int64_t>(kWatchdogCycles + 2), true, latched,
             kill ? "start the controller again, safety/reset, hw/enable true" : "safety/reset, hw/enable true",
             fixture});
  }

  // 4, 5. The monitor's process killed (then started again) and stopped (then continued).
  for (const int sig : {SIGKILL, SIGSTOP}) {
    const bool kill = sig == SIGKILL;
    const std::string id = kill ? "monitor_kill" : "monitor_hang";
    const int pid = pidOf(kMonitor);
    ASSERT_GT(pid, 0);
    // Signalled while the clock waits for this test at a cycle whose verdict was delivered: the monitor is idle,
    // not between its publications to the hardware and to the controller (a controller one verdict behind the
    // hardware cuts a cycle earlier: 21 cycles instead of 22 in about one run of eight before this).
    const std::uint32_t run = c.monitorRun();
    const auto stopped = std::chrono::steady_clock::now();
    const auto held_at = c.held(id, [&] { return ::kill(pid, sig) == 0; },
                                [&](std::uint64_t k) { return c.lastVerdict(run) >= k; });
    const std::uint64_t ref = c.frozenVerdict(40), until = ref + 40;
    if (held_at && ref != *held_at)
      std::printf("campaign: %s: the hardware's verdict in force %llu, the held cycle %llu\n", id.c_str(),
                  static_cast<unsigned long long>(ref), static_cast<unsigned long long>(*held_at));
    if (!kill) {
      // Stopped longer than the monitor's lockstep_stale_wall (0.5 s): after SIGCONT its stale check may run before
      // the states of the stop are read from its socket, and it must not blame its own stop on the hardware.
      std::this_thread::sleep_until(stopped + std::chrono::seconds(1));
      ::kill(pid, SIGCONT);
    }
    ASSERT_GT(ref, 0u) << id << ": the hardware's verdict in force kept moving without the monitor";
    c.expectVerdictFrozen(ref, until, id);
    const auto cut = c.cyclesToZero(ref, until);
    ASSERT_TRUE(cut.has_value()) << id << ": the torque stayed on without the monitor";
    if (kill) {
      restarted.push_back(std::make_unique<Restarted>("monitor", "monitor", "/pilot", "hw/state:=campaign/hw_state"));
      ASSERT_TRUE(restarted.back()->started());
      ASSERT_TRUE(waitUntil([&] { return publishes(kMonitor, "/pilot/safety/verdict") && c.hw().last()->verdict_cycle > until; },
                            60.0))
          << "the restarted monitor judges nothing";
    }
    const std::uint64_t back = c.now();
    ASSERT_TRUE(c.waitFor(back + 100));
    const std::string det = c.seen(ref, c.now());
    EXPECT_NE(det.find("VERDICT_STALE"), std::string::npos) << det;
    const bool latched = !c.onAt(c.now());
    EXPECT_TRUE(latched) << id << ": the torque came back by itself with the monitor";
    const std::uint64_t enabling = c.now();  // the torque is off here
    const std::string err = c.resetAndEnable(det.find("SAFETY_TRIP") != std::string::npos);
    ASSERT_TRUE(err.empty()) << err << " (" << det << ")";
    c.expectBack(enabling, id);
    c.write({id, kill ? "the monitor's process killed (SIGKILL)"
                      : "the monitor's process stopped (SIGSTOP), continued (SIGCONT) 40 cycles after its last verdict "
                        "and 1 s (wall) after the stop",
             "", "", "the monitor node /pilot/monitor (its own process)",
             "VerdictHeartbeat (safety.verdict_timeout 20 cycles; " + det + ")", cut,
             static_cast<std::int64_t>(kVerdictTimeoutCycles + 2), true, latched,
             std::string(kill ? "start the monitor again, " : "") +
                 (det.find("SAFETY_TRIP") != std::string::npos ? "safety/reset, hw/enable true" : "hw/enable true"),
             fixture});
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("campaign_test")
