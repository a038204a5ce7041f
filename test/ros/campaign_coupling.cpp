// The fault campaign's coupling rows (issue 18, docs/safety.md section 4): the coupling node's death, hang and
// unload under two spring-coupled yokes whose hands push against each other (campaign_stack_coupling.launch;
// campaign_coupling_{sim,can}_{one_process,per_yoke}.test). One-process layout: the coupling nodelet unloaded from
// /yokes_manager; per-yoke layout (the coupling a process of its own): SIGKILLed, then SIGSTOPped.
//
// What "zero torque" means here: the coupling is no source of torque of its own; it adds a torque to each
// yoke's admittance input (controller/state external_torque). Without it the controllers hold the last coupling
// torque and fade it linearly to zero over ~coupling_fade_time (100 cycles), the yokes keeping their own feel and
// their drives enabled. A row counts the cycles from the last coupling torque the controllers took (the clock
// waits for this test at a cycle whose torques were all delivered, then the fault) until the coupling's term is
// zero on both yokes for good, and bounds the largest torque step at the drive of either yoke (sim: the simulated
// drive's torque; CAN: the drive's torque actual in hw/state, which campaign_chain checks against the bus).
#include "campaign_chain_fixture.h"

#include "active_yoke/ControllerState.h"

namespace {

constexpr std::uint64_t kFadeCycles = 100;  // the controllers' ~coupling_fade_time 0.1 s at 1 kHz
constexpr std::uint64_t kWindow = kFadeCycles + 50;
constexpr std::uint64_t kEngageCycles = 500;  // the coupling's engage_time 0.5 s (CouplingLawConfig)
constexpr double kCoupled = 0.2;  // [N.m] |coupling term| above this: the coupling acts
// [N.m] the largest torque step at a drive between two cycles allowed around the fault: a hundredth of the
// coupling term per cycle through the admittance (Ja 1 kg.m^2) and the position servo moves the drive's torque by
// far less; an abrupt loss of the term would show as the servo's answer to a reference acceleration step.
// On the CAN bench the drive's torque actual has a resolution of rated_torque / 1000 at the motor (0.032 N.m at
// the yoke): there the bound is two of its steps.
double stepBound(const Setup& s) { return std::max(0.02, 2.0 * s.per_mille); }
const std::string kCoupling = "/coupling";

struct Yoke {
  Yoke(ros::NodeHandle& nh, const std::string& y)
      : name(y),
        state(nh, "/" + y + "/hw/state"),
        command(nh, "/" + y + "/hw/command"),
        controller(nh, "/" + y + "/controller/state"),
        coupling(nh, "/" + y + "/coupling/torque") {}
  std::string name;
  Recorder<YokeState> state;
  Recorder<MotorCommand> command;
  Recorder<ControllerState> controller;
  Recorder<CouplingTorque> coupling;

  std::uint64_t lastCommand() const {
    const auto m = command.last();
    return m ? m->cycle : 0;
  }
  std::uint64_t lastCoupling() const {
    std::uint64_t k = 0;
    for (const auto& m : coupling.snapshot())
      if (m->sender == senderId(kCoupling)) k = std::max(k, m->cycle);
    return k;
  }
  std::map<std::uint64_t, double> term() const {
    std::map<std::uint64_t, double> t;
    for (const auto& m : controller.snapshot()) t[m->cycle] = m->external_torque;
    return t;
  }
  // The largest |torque step| at the drive over (from, to].
  double peakStep(std::uint64_t from, std::uint64_t to) const {
    const auto s = byCycle(state.snapshot());
    double m = 0.0;
    for (std::uint64_t k = from + 1; k <= to; ++k)
      if (s.count(k) && s.count(k - 1)) m = std::max(m, std::fabs(s.at(k)->torque_applied - s.at(k - 1)->torque_applied));
    return m;
  }
};

}  // namespace

TEST(CampaignCoupling, TheCouplingGoneTheYokesKeepTheirOwnFeel) {
  ros::NodeHandle nh;
  Yoke pilot(nh, "pilot"), copilot(nh, "copilot");
  Campaign c([&] { return copilot.state.connected() && copilot.controller.connected() && copilot.coupling.connected(); });
  const std::string fixture = "CampaignCoupling.TheCouplingGoneTheYokesKeepTheirOwnFeel";
  Yoke* yokes[] = {&pilot, &copilot};
  const double kStepBound = stepBound(c.setup());
  ASSERT_TRUE(c.waitFor(2000)) << "the stack did not start";
  c.findOffset(250, 1500);  // CAN: the pilot's drive on the bus agrees with its hw/state
  ASSERT_FALSE(HasFatalFailure());
  std::unique_ptr<Restarted> restarted;

  std::vector<int> faults;  // 0: unload; else a signal
  if (c.setup().layout == "one_process") faults = {0};
  else faults = {SIGKILL, SIGSTOP};
  for (const int fault : faults) {
    const std::string id = fault == 0 ? "coupling_unload" : fault == SIGKILL ? "coupling_kill" : "coupling_hang";
    // The coupling engaged and the yokes settled (when the coupling started, in cycles of the clock, depends on
    // its process start: the controllers answer without it until then): the last 200 cycles of both terms steady.
    // (Steady also means that no coupling torque came late, under load, the last 200 cycles: a late one dips the
    // weight by 1 % for a cycle, and a fade from a dipped weight would be shorter.)
    const auto steadyAt = [&](std::uint64_t k) {
      for (Yoke* y : yokes) {
        const auto t = y->term();
        for (std::uint64_t j = k - 200; j <= k; ++j)
          if (!t.count(j) || !t.count(j - 1) || std::fabs(t.at(j)) < kCoupled || std::fabs(t.at(j) - t.at(j - 1)) > 1e-4)
            return false;
      }
      return true;
    };
    std::uint64_t before = 0;
    ASSERT_TRUE(waitUntil([&] {
      before = std::min(pilot.controller.last()->cycle, copilot.controller.last()->cycle);
      return steadyAt(before);
    }, 120.0)) << id << ": the coupling's term never steady on both yokes";
    double before_term[2] = {0.0, 0.0};
    for (Yoke* y : yokes) {
      const auto t = y->term();
      if (t.count(before)) before_term[y == &copilot] = t.at(before);
      ASSERT_TRUE(t.count(before) && std::fabs(t.at(before)) > kCoupled)
          << id << ": " << y->name << ": no coupling term before the fault (" << (t.count(before) ? t.at(before) : 0.0)
          << " N.m): the row would prove nothing";
      // The controller's state of a cycle can reach this test before the hardware's (per-yoke layout: two
      // processes, two connections): wait for the hardware's state of that cycle too.
      ASSERT_TRUE(waitUntil([&] { return byCycle(y->state.snapshot()).count(before) > 0; }, 20.0))
          << id << ": " << y->name << ": no hw/state of cycle " << before;
      const auto s = byCycle(y->state.snapshot());
      ASSERT_TRUE(s.count(before) && std::fabs(s.at(before)->torque_applied) > kOn) << id << ": " << y->name;
    }
    int pid = 0;
    if (fault != 0) {
      std::string why;
      pid = nodePid(kCoupling, why);
      ASSERT_GT(pid, 0) << why;
    }
    const auto answered = [&](std::uint64_t k) {
      for (Yoke* y : yokes)
        if (y->lastCommand() < k || y->lastCoupling() < k || y->controller.last()->cycle < k) return false;
      return steadyAt(k);
    };
    const auto held_at = fault == 0 ? c.unloadHeld(kCoupling, answered)
                                    : c.held(id, [&] { return ::kill(pid, fault) == 0; }, answered);
    ASSERT_TRUE(waitUntil([&] { return c.now() >= std::max(pilot.lastCoupling(), copilot.lastCoupling()) + kWindow; },
                          120.0))
        << id << ": the yokes stopped advancing without the coupling";
    const std::uint64_t ref = held_at ? *held_at : std::min(pilot.lastCoupling(), copilot.lastCoupling());
    const std::uint64_t until = ref + kWindow;
    ASSERT_TRUE(waitUntil([&] {
      for (Yoke* y : yokes)
        if (!y->controller.last() || y->controller.last()->cycle < until) return false;
      return true;
    }, 30.0)) << id << ": controller/state of cycle " << until << " missing";
    for (Yoke* y : yokes) EXPECT_EQ(y->lastCoupling(), ref) << id << ": " << y->name << ": a coupling torque after the fault";

    // The coupling's term: held, faded linearly (no step larger than a hundredth of it), gone for good.
    std::int64_t cycles = 0;
    double step = 0.0, term0 = 0.0, baseline = 0.0;
    for (Yoke* y : yokes) {
      const auto t = y->term();
      // The controllers take the coupling torque computed from cycle k's states with their state k + 1: the
      // coupling's last torque is in force at ref + 1, then held and faded.
      ASSERT_TRUE(t.count(ref + 1)) << y->name;
      const double at_ref = t.at(ref + 1);
      term0 = std::max(term0, std::fabs(at_ref));
      std::uint64_t last_on = ref;
      for (std::uint64_t k = ref + 2; k <= until; ++k) {
        ASSERT_TRUE(t.count(k) && t.count(k - 1)) << y->name << ": controller/state " << k << " missing";
        EXPECT_LE(std::fabs(t.at(k)), std::fabs(t.at(k - 1)) + 1e-6) << id << ": " << y->name << " at " << k;
        EXPECT_LE(std::fabs(t.at(k) - t.at(k - 1)), std::fabs(at_ref) / kFadeCycles + 1e-9)
            << id << ": " << y->name << ": a coupling-term step at " << k;
        if (t.at(k) != 0.0) last_on = k;
      }
      ASSERT_LT(last_on, until) << id << ": " << y->name << ": the coupling's term is still on " << kWindow
                                << " cycles after the coupling's last torque";
      cycles = std::max(cycles, static_cast<std::int64_t>(last_on + 1 - ref));
      step = std::max(step, y->peakStep(ref - 100, until));
      baseline = std::max(baseline, y->peakStep(ref - 400, ref - 100));
      // The yoke keeps its own feel: enabled, torque on, no fault.
      const auto s = byCycle(y->state.snapshot());
      ASSERT_TRUE(s.count(until));
      EXPECT_EQ(s.at(until)->drive_state, YokeState::DRIVE_ENABLED) << id << ": " << y->name;
      EXPECT_EQ(s.at(until)->fault_bits, 0u) << id << ": " << y->name << ": " << bitsText(s.at(until)->fault_bits);
      EXPECT_GT(std::fabs(s.at(until)->torque_applied), kOn) << id << ": " << y->name << ": the yoke lost its feel";
    }
    std::printf("campaign: %s: coupling term %.3f N.m gone after %lld cycles; the largest torque step at a drive "
                "%.5f N.m (bound %.3f; 300 cycles before the fault: %.5f N.m)\n", id.c_str(), term0,
                static_cast<long long>(cycles), step, kStepBound, baseline);
    EXPECT_LE(step, kStepBound) << id << ": a torque step at the drive";

    // Back: the coupling runs again and its term fades in, without a step at the drives.
    std::string recovery;
    if (fault == 0) {
      ASSERT_TRUE(c.load(kCoupling, "active_yoke/Coupling"));
      recovery = "reload the coupling nodelet (load_nodelet): its term fades back in";
    } else if (fault == SIGKILL) {
      restarted = std::make_unique<Restarted>("coupling", "coupling", "/");
      ASSERT_TRUE(restarted->started());
      recovery = "start the coupling node again: its term fades back in";
    } else {
      ASSERT_EQ(::kill(pid, SIGCONT), 0);
      recovery = "none: continued (SIGCONT), its term fades back in";
    }
    ASSERT_TRUE(waitUntil([&] { return std::min(pilot.lastCoupling(), copilot.lastCoupling()) > until; }, 60.0))
        << id << ": the coupling did not speak again";
    // (A coupling that starts engages over its engage_time, 0.5 s; the yokes then settle back.)
    const std::uint64_t resumed = c.now(), settled = resumed + kEngageCycles + 200;
    ASSERT_TRUE(c.waitFor(settled + 10));
    ASSERT_TRUE(waitUntil([&] { return pilot.controller.last()->cycle >= settled && copilot.controller.last()->cycle >= settled; },
                          30.0));
    for (Yoke* y : yokes) {
      const auto t = y->term();
      EXPECT_TRUE(t.count(settled) && t.at(settled) * before_term[y == &copilot] > 0.0 &&
                  std::fabs(t.at(settled)) > 0.5 * std::fabs(before_term[y == &copilot]))
          << id << ": " << y->name << ": the coupling's term did not come back (" << t.at(settled) << " N.m, "
          << before_term[y == &copilot] << " N.m before the fault)";
      EXPECT_LE(y->peakStep(until, settled), kStepBound) << id << ": " << y->name << ": a torque step as it came back";
    }
    c.write({id,
             (fault == 0 ? std::string("the coupling nodelet unloaded (nodelet unload) from ") + c.setup().manager
                         : fault == SIGKILL ? std::string("the coupling node's process killed (SIGKILL)")
                                            : std::string("the coupling node's process stopped (SIGSTOP)")) +
                 " under two spring-coupled yokes pushed against each other [zero torque here: the coupling's term "
                 "at the controllers' admittance input gone; each drive keeps its yoke's own feel, enabled; the "
                 "largest torque step at a drive bounded by " + std::to_string(kStepBound).substr(0, 5) + " N.m]",
             "", "", "the coupling, " + std::string(fault == 0 ? "a nodelet in " + c.setup().manager : "its own process"),
             "CouplingTorqueInput (the controllers: no torque within ~coupling_timeout, the last one held and faded "
             "linearly over ~coupling_fade_time 100 cycles)",
             cycles, static_cast<std::int64_t>(kFadeCycles + 2), true, false, recovery, fixture});
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("campaign_test")
