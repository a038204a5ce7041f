// Issue 18 items 10 and 11 (core side): which verdicts keep the hardware's heartbeat fresh, the hardware's own
// trip latch, and a monitor that judges a restarted hardware. Written first against the rule the hardware
// applied (any verdict that judged a sample, newest cycle wins; tripped = the newest verdict's flag), seen
// failing: a verdict on a cycle not produced, or on the run before a restart, kept the drive enabled, and a
// reloaded monitor's "not tripped" re-armed it.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "active_yoke/core/safety/deadline_judge.h"
#include "active_yoke/core/safety/safety_monitor.h"
#include "active_yoke/core/safety/trip_latch.h"
#include "active_yoke/core/safety/verdict_heartbeat.h"

namespace active_yoke {
namespace {

// The hardware's bookkeeping, as HardwareNodelet::onVerdict and decideDrive do it.
struct Heartbeat {
  std::uint32_t run;
  std::uint64_t produced = 0;
  std::int64_t judged = -1;
  void verdict(std::uint64_t samples, std::uint32_t run_id, std::uint64_t cycle) {
    if (takeVerdict(samples, run_id, cycle, run, produced) == VerdictTake::kHeartbeat &&
        static_cast<std::int64_t>(cycle) > judged)
      judged = static_cast<std::int64_t>(cycle);
  }
  bool fresh(std::uint64_t max_age = 20) const { return verdictFresh(judged, produced, max_age); }
};

TEST(VerdictHeartbeat, AVerdictForACycleNotYetProducedIsNoHeartbeatAndSilencesNothing) {
  Heartbeat h{7};
  h.produced = 100;
  h.verdict(50, 7, 100);
  EXPECT_TRUE(h.fresh());
  h.verdict(51, 7, 1000000);  // a cycle this run has not produced
  EXPECT_EQ(h.judged, 100);
  for (std::uint64_t k = 101; k < 200; ++k) {  // the real verdicts still count
    h.produced = k;
    h.verdict(k, 7, k);
    ASSERT_TRUE(h.fresh()) << k;
  }
  // And once the monitor stops, the heartbeat goes stale after max_age, whatever was said about the future.
  h.produced = 199 + 21;
  EXPECT_FALSE(h.fresh());
}

TEST(VerdictHeartbeat, AVerdictLeftFromBeforeARestartDoesNotEnableTheNewRun) {
  // The old run reached cycle 50000; its monitor's latched verdict says "judged 50000, not tripped".
  Heartbeat h{42};  // the restarted hardware: a new run id, cycles from 0
  h.produced = 0;
  h.verdict(50000, 41, 50000);  // the latched verdict of the old run
  EXPECT_FALSE(h.fresh());
  EXPECT_EQ(takeVerdict(50000, 41, 50000, 42, 0), VerdictTake::kForeignRun);
  h.produced = 10;
  h.verdict(50001, 41, 5);  // still the old run's (a monitor that has not seen the new run yet)
  EXPECT_FALSE(h.fresh());
  h.verdict(50002, 42, 10);  // the monitor judged a state of the new run
  EXPECT_TRUE(h.fresh());
}

TEST(VerdictHeartbeat, FreshnessIsJudgedOnTheHardwaresCycle) {
  EXPECT_FALSE(verdictFresh(-1, 0, 20));
  EXPECT_TRUE(verdictFresh(100, 120, 20));
  EXPECT_FALSE(verdictFresh(100, 121, 20));
  EXPECT_FALSE(verdictFresh(130, 120, 20));  // judged after the hardware's cycle: not a heartbeat of this run
  EXPECT_EQ(takeVerdict(0, 1, 0, 1, 0), VerdictTake::kNoSample);
}

TEST(VerdictHeartbeat, RunIdsAreNeverZeroAndDiffer) {
  std::set<std::uint32_t> ids;
  for (int i = 0; i < 100; ++i) {
    const std::uint32_t id = makeRunId();
    EXPECT_NE(id, 0u);
    ids.insert(id);
  }
  EXPECT_GT(ids.size(), 90u);
}

TEST(TripLatch, AReloadedMonitorsNotTrippedDoesNotClearTheLatch) {
  TripLatch l;
  EXPECT_FALSE(l.onVerdict(false, 11, 0));
  EXPECT_TRUE(l.onVerdict(true, 11, 0));   // the trip
  EXPECT_TRUE(l.onVerdict(false, 22, 0));  // the monitor reloaded: a new run, untripped, no reset yet
  EXPECT_TRUE(l.onVerdict(false, 22, 0));
  EXPECT_FALSE(l.onVerdict(false, 22, 1));  // someone called safety/reset on it
}

TEST(TripLatch, TheSameMonitorClearsItOnlyWithAReset) {
  TripLatch l;
  l.onVerdict(false, 5, 3);
  EXPECT_TRUE(l.onVerdict(true, 5, 3));
  EXPECT_TRUE(l.onVerdict(false, 5, 3));  // a "not tripped" without a reset (a stray, an old message)
  EXPECT_FALSE(l.onVerdict(false, 5, 4));
  EXPECT_TRUE(l.onVerdict(true, 5, 4));   // trips again
  EXPECT_TRUE(l.onVerdict(false, 5, 4));
}

TEST(SafetyMonitorRestart, AMonitorJudgesARestartedHardwareAndKeepsItsLatchAndHeat) {
  SafetyMonitorConfig c;
  c.plausibility.enabled = false;
  SafetyMonitor m(c);
  YokeSample s;
  s.motor_current = 6.0;  // above the continuous limit: the model heats
  for (std::uint64_t k = 0; k <= 500; ++k) {
    s.cycle = k;
    s.t = 0.001 * static_cast<double>(k);
    m.update(s);
  }
  const double heat = m.i2tFraction();
  ASSERT_GT(heat, 0.0);
  // The hardware restarts: cycles from 0. Without beginRun the monitor ignores them as already judged.
  s.cycle = 0;
  s.t = 0.501;
  s.motor_current = 0.0;
  s.theta_y = 2.0;  // beyond theta_max: would trip if judged
  m.update(s);
  EXPECT_FALSE(m.tripped()) << "an older cycle is not judged (until beginRun)";
  m.beginRun();
  m.update(s);
  EXPECT_TRUE(m.tripped());
  EXPECT_EQ(m.reason(), TripReason::kPositionLimit);
  EXPECT_NEAR(m.i2tFraction(), heat, heat * 0.01);  // one period of cooling, not cold
}

TEST(DeadlineJudgeRestart, TheOldRunsCommandsDoNotAnswerTheNewRunsStates) {
  for (bool restart : {false, true}) {
    DeadlineJudge j(2, 0.0);
    for (std::uint64_t k = 0; k < 100; ++k) {
      j.onCommand(k);
      j.onState(k, 0.001 * static_cast<double>(k));
    }
    if (restart) j.restart();
    // The new run: states 0..3, its controller silent. State 3 judges the command of cycle 0.
    DeadlineJudge::Verdict v = DeadlineJudge::Verdict::kOnTime;
    for (std::uint64_t k = 0; k <= 3; ++k) v = j.onState(k, 1.0 + 0.001 * static_cast<double>(k));
    if (restart)
      EXPECT_EQ(v, DeadlineJudge::Verdict::kMissed) << "the old run's command of cycle 0 answered the new one";
    else
      EXPECT_EQ(v, DeadlineJudge::Verdict::kOnTime);  // what a monitor without restart() concluded
  }
}

TEST(ThermalRestore, AReloadedMonitorResumesTheHeatCooledOverTheGapOrAssumesTheWorst) {
  SafetyMonitorConfig c;  // Ipeak 12 A, Ic 5 A, tau 2 s: E_trip = (144 - 25) 2 = 238 A^2.s
  c.plausibility.enabled = false;
  {
    SafetyMonitor m(c);
    m.restoreThermalState(200.0, 2.0);  // cooled at Ic^2 = 25 A^2 per s for 2 s
    EXPECT_DOUBLE_EQ(m.i2tEnergy(), 150.0);
    m.restoreThermalState(200.0, -5.0);  // a clock step backwards: no cooling, never heating
    EXPECT_DOUBLE_EQ(m.i2tEnergy(), 200.0);
    m.restoreThermalState(200.0, 100.0);
    EXPECT_DOUBLE_EQ(m.i2tEnergy(), 0.0);
  }
  // Unknown (a reload without a persisted state): just below the trip level; a current above Ic trips at once,
  // one at or below it cools.
  SafetyMonitor hot(c);
  hot.restoreThermalState(std::nan(""), 0.0);
  EXPECT_GT(hot.i2tFraction(), 0.999);
  YokeSample s;
  s.motor_current = 5.5;
  hot.update(s);
  EXPECT_TRUE(hot.tripped());
  EXPECT_EQ(hot.reason(), TripReason::kI2t);
  SafetyMonitor cooling(c);
  cooling.restoreThermalState(std::nan(""), 0.0);
  s.motor_current = 1.0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    s.cycle = k;
    s.t = 0.001 * static_cast<double>(k);
    cooling.update(s);
  }
  EXPECT_FALSE(cooling.tripped()) << cooling.detail();
  EXPECT_LT(cooling.i2tFraction(), 1.0);
}

}  // namespace
}  // namespace active_yoke
