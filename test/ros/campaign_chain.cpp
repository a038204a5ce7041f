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
#include "campaign_chain_fixture.h"

namespace {
// How long each "gone" window lasts [cycles], from the last good cycle of what failed: long enough for every
// row's cut and detection, no longer (CI time: without the controller the clock waits its timeout, 0.1 s wall,
// for every cycle, and without the monitor the hardware waits its lockstep_timeout and then the controller goes
// quiet too). The controller's: the watchdog cuts at 6, the monitor's deadline trip (command_slack_cycles 20)
// comes at 31 and shows in hw/state at 32. The monitor's: the verdict timeout cuts at 22.
constexpr std::uint64_t kControllerGone = 36;
constexpr std::uint64_t kMonitorGone = 30;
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
    ASSERT_TRUE(waitUntil([&] { return c.now() >= c.lastCommand() + kControllerGone; }, 60.0));
    const std::uint64_t ref = held_at ? *held_at : c.lastCommand(), until = ref + kControllerGone;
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
    const std::uint64_t ref = c.frozenVerdict(kMonitorGone), until = ref + kMonitorGone;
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
    const std::uint64_t ref = c.frozenVerdict(kMonitorGone), until = ref + kMonitorGone;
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

  // 9. The hardware's loop stopped for ~loop_stall_duration (0.5 s) inside its cycle while its process lives
  // (issue 18 item 1; hw/fault/stall_loop, the node's test-only hook, on with ~fault_injection in
  // campaign_stack.launch): the cycle sleeps after publishing its state. In lockstep nothing takes the torque off,
  // by design, and nothing has to: the plant steps with the loop (the simulated drive inside the stalled loop; the
  // virtual bench one plant period per SYNC of the master), so the stall pauses the simulated world; the heartbeat
  // is not tied to the loop and the drive has no RPDO deadline in lockstep (they cannot tell a stall from a wait
  // for /clock). What acts when time goes on is the real-time row loop_stall_rt (scripts/fault_campaign_realtime).
  // Checked here: the stall happened (no hardware cycle for half the stall or more; CAN: no SYNC on the bus), the
  // process lived (CAN: the master's heartbeat on the bus all through the gap), the drive pushed through it (CAN:
  // its torque actual and statusword by SDO in the gap), no plant time passed (the torque at the drive goes on
  // from where it was, no step), no fault bit, no recovery needed.
  {
    struct Arrivals {
      std::mutex m;
      std::vector<std::pair<std::uint64_t, double>> v;  // (hw/state cycle, CLOCK_MONOTONIC receipt)
    } arrivals;
    ros::Subscriber sub = c.nh().subscribe<YokeState>("/pilot/hw/state", 4000, [&](const YokeState::ConstPtr& s) {
      std::lock_guard<std::mutex> l(arrivals.m);
      arrivals.v.emplace_back(s->cycle, monotonicNow());
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    ASSERT_TRUE(waitUntil([&] { return sub.getNumPublishers() > 0; }, 10.0));
    ASSERT_TRUE(c.waitFor(c.now() + 100));
    double stall_s = 0.0;
    ASSERT_TRUE(ros::NodeHandle().getParam("/pilot/hardware/loop_stall_duration", stall_s));
    const std::uint64_t before = c.now();
    ASSERT_TRUE(c.onAt(before)) << "no torque on before the stall: nothing to show";
    const double t_call = monotonicNow();
    std_srvs::Trigger stall;
    ASSERT_TRUE(ros::service::call("/pilot/hw/fault/stall_loop", stall)) << "no hw/fault/stall_loop (~fault_injection?)";
    ASSERT_TRUE(stall.response.success) << stall.response.message;
    std::optional<std::uint32_t> torque_mid, sw_mid;
    std::size_t heartbeats = 0;
    double sync_gap = 0.0;
    if (c.spy()) {
      // In the gap (no SYNC for 0.1 s), what the drive has in effect, read by SDO as a bench engineer would.
      auto last_sync = [&] {
        double t = 0.0;
        for (const auto& x : c.spy()->snapshot())
          if (!can::isErrorFrame(x.f) && can::frameId(x.f) == can::kSyncCobId && x.f.len <= 1) t = x.t;
        return t;
      };
      ASSERT_TRUE(waitUntil([&] { return monotonicNow() - last_sync() > 0.1; }, 10.0)) << "the SYNCs never stopped";
      torque_mid = c.spy()->upload(1, 0x6077, 0);
      sw_mid = c.spy()->upload(1, 0x6041, 0);
    }
    ASSERT_TRUE(waitUntil([&] { return monotonicNow() > t_call + stall_s; }, 10.0));
    ASSERT_TRUE(c.waitFor(c.now() + 300)) << "the yoke did not run again after the stall";
    const std::uint64_t after = c.now();
    // The stall: the longest wait between two consecutive hardware states after the call.
    double gap = 0.0;
    std::uint64_t stalled_at = 0;
    {
      std::lock_guard<std::mutex> l(arrivals.m);
      for (std::size_t i = 1; i < arrivals.v.size(); ++i)
        if (arrivals.v[i].second > t_call && arrivals.v[i].first == arrivals.v[i - 1].first + 1 &&
            arrivals.v[i].second - arrivals.v[i - 1].second > gap) {
          gap = arrivals.v[i].second - arrivals.v[i - 1].second;
          stalled_at = arrivals.v[i - 1].first;
        }
    }
    EXPECT_GE(gap, 0.5 * stall_s) << "no hardware cycle stalled (the longest wait between two states " << gap << " s)";
    ASSERT_GT(stalled_at, before);
    if (c.spy()) {
      // The loop's last SYNC before the stall, the next after it, and the master's heartbeats between.
      const auto frames = c.spy()->snapshot();
      int master_hb_ms = 0;
      ros::NodeHandle().getParam("/pilot/hardware/bench_config/master/heartbeat_ms", master_hb_ms);
      const std::uint32_t hb_cob = 0x700 + 0x7F;
      double prev = 0.0, from = 0.0, to = 0.0;
      for (const auto& x : frames)
        if (x.t > t_call - 1.0 && !can::isErrorFrame(x.f) && can::frameId(x.f) == can::kSyncCobId && x.f.len <= 1) {
          if (prev > 0.0 && x.t - prev > sync_gap) {
            sync_gap = x.t - prev;
            from = prev;
            to = x.t;
          }
          prev = x.t;
        }
      for (const auto& x : frames) heartbeats += x.t > from && x.t < to && can::frameId(x.f) == hb_cob;
      EXPECT_GE(sync_gap, 0.5 * stall_s) << "no SYNC gap on the bus: the loop did not stall";
      ASSERT_GT(master_hb_ms, 0);
      // (Half of them at least: a starved heartbeat thread sends late, not twice; a dead one sends none.)
      EXPECT_GE(static_cast<double>(heartbeats), std::max(2.0, 0.5 * sync_gap / (1e-3 * master_hb_ms)))
          << "the master's heartbeat stopped during the stall: the process did not live on";
      EXPECT_TRUE(torque_mid && static_cast<std::int16_t>(*torque_mid) != 0)
          << "the drive's torque went off in the stall: lockstep has no watchdog, something else acted";
      EXPECT_TRUE(sw_mid && can::driveStateFromStatusword(static_cast<std::uint16_t>(*sw_mid)) ==
                                can::DriveState::kOperationEnabled)
          << "statusword in the stall";
    }
    // No plant time passed: the torque at the drive on every cycle around the stall, with no step across it.
    const std::uint64_t from = stalled_at > 50 ? stalled_at - 50 : 0;
    const auto t = c.driveAt(from, after);
    const double step_max = c.spy() ? 2.0 * c.setup().per_mille + 1e-9 : 0.02;
    double worst_step = 0.0;
    for (std::uint64_t k = from; k <= after; ++k) {
      ASSERT_TRUE(t.count(k) && std::fabs(t.at(k)) > kOn) << "the torque at the drive went off at cycle " << k;
      if (k > from) worst_step = std::max(worst_step, std::fabs(t.at(k) - t.at(k - 1)));
    }
    EXPECT_LE(worst_step, step_max) << "the torque at the drive stepped around the stall";
    const std::string det = c.seen(from, after);
    EXPECT_EQ(det, "hw/state none") << det;
    std::printf("campaign: loop_stall: no hardware cycle for %.3f s after cycle %llu (asked %.3f s); largest torque "
                "step at the drive %.4f N.m; CAN: SYNC gap %.3f s, %zu master heartbeats in it, torque actual in it "
                "%d per mille\n", gap, static_cast<unsigned long long>(stalled_at), stall_s, worst_step, sync_gap,
                heartbeats, torque_mid ? static_cast<int>(static_cast<std::int16_t>(*torque_mid)) : 0);
    const std::string lockstep_why =
        c.spy() ? "the virtual bench's plant advances one period per SYNC of the master and no SYNC came; the "
                  "master's heartbeat went on from its own thread (not tied to the loop in lockstep) and the drive "
                  "has no RPDO deadline in lockstep, so the drive held its torque (read by SDO in the gap: operation "
                  "enabled, torque on)"
                : "the simulated drive lives in the stalled loop";
    c.write({"loop_stall", "the hardware's loop stopped for " + std::to_string(static_cast<int>(std::lround(stall_s * 1e3))) +
                 " ms inside its cycle, its process and other threads alive (hw/fault/stall_loop, ~fault_injection)",
             "", "", "the hardware node's loop thread (the cycle sleeps after publishing its state)",
             "nothing, by design in lockstep: the stall pauses the simulated world (" + lockstep_why + "); no plant "
                 "time passed with the torque on, the torque went on without a step; " + det +
                 ". In real time: loop_stall_rt",
             std::nullopt, 0, true, false, "none needed: the yoke goes on where it was", fixture});
  }

  // 10, 11 (CAN only: the simulated drive lives in the yoke's process and stops with it). The process that hosts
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
