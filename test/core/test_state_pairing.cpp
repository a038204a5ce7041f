// StatePairing: when the coupling law runs on which yokes' states, in lockstep and in real time.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "active_yoke/core/coupling/state_pairing.h"

namespace {

using active_yoke::CouplingYokeInput;
using active_yoke::StatePairing;
using Action = StatePairing::Decision::Action;
constexpr int P = StatePairing::kPilot, C = StatePairing::kCopilot;
constexpr double kStale = 1.0 / 64, kLockstepTimeout = 0.5;  // [s], exact in binary: boundaries are exact
constexpr double T = 0.001;                              // [s]

CouplingYokeInput yokeAt(double theta) {
  CouplingYokeInput in;
  in.theta_y = theta;
  in.omega_y = 0.1;
  in.torque_measured = 2.0;
  return in;
}

// Runs the law for a kCompute decision as the node does; returns the answers.
std::array<StatePairing::Answer, 2> run(StatePairing& p, const StatePairing::Decision& d, double wall) {
  std::array<StatePairing::Answer, 2> a;
  EXPECT_EQ(d.action, Action::kCompute);
  p.computed(d.fresh, wall, a);
  return a;
}

TEST(StatePairing, RefusesBadTimeouts) {
  EXPECT_THROW(StatePairing(true, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(StatePairing(true, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(StatePairing(false, std::numeric_limits<double>::quiet_NaN(), 1.0), std::invalid_argument);
}

TEST(StatePairing, LockstepComputesWhenBothHalvesOfACycleAreIn) {
  StatePairing p(true, kStale, kLockstepTimeout);
  EXPECT_EQ(p.onState(P, 0, 0.0, yokeAt(0.1), 0.0, 0.0).action, Action::kNone);
  const auto d = p.onState(C, 0, 0.0, yokeAt(0.2), 0.0, 0.0);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_TRUE(d.fresh[P]);
  EXPECT_TRUE(d.fresh[C]);
  EXPECT_EQ(p.slot(P).input.theta_y, 0.1);
  EXPECT_EQ(p.slot(C).input.theta_y, 0.2);
  const auto a = run(p, d, 0.0);
  EXPECT_TRUE(a[P].publish && a[C].publish);
  EXPECT_EQ(a[P].cycle, 0u);
  EXPECT_EQ(a[C].cycle, 0u);
}

TEST(StatePairing, LockstepPairsByCycleNotByArrival) {
  StatePairing p(true, kStale, kLockstepTimeout);
  run(p, (p.onState(P, 0, 0.0, yokeAt(0), 0, 0), p.onState(C, 0, 0.0, yokeAt(0), 0, 0)), 0);
  EXPECT_EQ(p.onState(P, 1, T, yokeAt(0), T, 0.001).action, Action::kNone);
  EXPECT_EQ(p.onState(P, 2, 2 * T, yokeAt(0), 2 * T, 0.002).action, Action::kNone);  // pilot ahead
  EXPECT_EQ(p.onState(C, 1, T, yokeAt(0), 2 * T, 0.003).action, Action::kNone);      // pilot's slot holds 2
  const auto d = p.onState(C, 2, 2 * T, yokeAt(0), 2 * T, 0.004);
  ASSERT_EQ(d.action, Action::kCompute);
  const auto a = run(p, d, 0.004);
  EXPECT_EQ(a[P].cycle, 2u);
  EXPECT_EQ(a[C].cycle, 2u);
}

TEST(StatePairing, LockstepRepeatedCycleIsAnsweredNotRecomputed) {
  StatePairing p(true, kStale, kLockstepTimeout);
  p.onState(P, 0, 0.0, yokeAt(0), 0, 0);
  run(p, p.onState(C, 0, 0.0, yokeAt(0), 0, 0), 0);
  EXPECT_EQ(p.onState(P, 0, 0.0, yokeAt(0), 0, 0.5).action, Action::kResend);  // t_0 re-sent
  EXPECT_EQ(p.onState(C, 0, 0.0, yokeAt(0), 0, 0.5).action, Action::kResend);
  EXPECT_EQ(p.answer(P).cycle, 0u);
}

TEST(StatePairing, LockstepMissingHalfTimesOutAndItsLateStateIsAnswered) {
  StatePairing p(true, kStale, kLockstepTimeout);
  p.onState(P, 0, 0.0, yokeAt(0), 0, 0);
  run(p, p.onState(C, 0, 0.0, yokeAt(0), 0, 0), 0);
  EXPECT_EQ(p.onState(P, 1, T, yokeAt(0.3), T, 10.0).action, Action::kNone);
  EXPECT_EQ(p.onWatchdog(T, 10.0 + kLockstepTimeout * 0.99).action, Action::kNone);
  const auto d = p.onWatchdog(T, 10.0 + kLockstepTimeout);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_TRUE(d.fresh[P]);
  EXPECT_FALSE(d.fresh[C]);  // its state of cycle 1 never came
  EXPECT_EQ(p.lockstepTimeouts(), 1u);
  const auto a = run(p, d, 10.5);
  EXPECT_TRUE(a[P].publish);
  EXPECT_FALSE(a[C].publish);
  EXPECT_EQ(a[C].cycle, 1u);  // held for cycle 1
  EXPECT_EQ(p.onWatchdog(T, 100.0).action, Action::kNone);  // once per timed-out pair
  // The late half: answered with the torque already computed, not a second law step.
  EXPECT_EQ(p.onState(C, 1, T, yokeAt(0), T, 10.6).action, Action::kResend);
  // An even older one is ignored: it starts no wait for a pair of its own.
  EXPECT_EQ(p.onState(C, 0, 0.0, yokeAt(0), T, 10.7).action, Action::kNone);
  EXPECT_EQ(p.onWatchdog(T, 10.7 + 2 * kLockstepTimeout).action, Action::kNone);
  EXPECT_EQ(p.lockstepTimeouts(), 1u);
  // The next pair is normal again.
  p.onState(P, 2, 2 * T, yokeAt(0), 2 * T, 10.8);
  EXPECT_EQ(p.onState(C, 2, 2 * T, yokeAt(0), 2 * T, 10.8).action, Action::kCompute);
}

TEST(StatePairing, LockstepCycleZeroWaitsForeverForItsPair) {
  StatePairing p(true, kStale, kLockstepTimeout);
  p.onState(P, 0, 0.0, yokeAt(0), 0, 0);
  EXPECT_EQ(p.onWatchdog(0.0, 1e6).action, Action::kNone);
  EXPECT_EQ(p.lockstepTimeouts(), 0u);
  EXPECT_EQ(p.onState(C, 0, 0.0, yokeAt(0), 0, 1e6).action, Action::kCompute);
}

TEST(StatePairing, LockstepNonFiniteHalfIsNotFresh) {
  StatePairing p(true, kStale, kLockstepTimeout);
  p.onState(P, 0, 0.0, yokeAt(std::nan("")), 0, 0);
  const auto d = p.onState(C, 0, 0.0, yokeAt(0), 0, 0);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_FALSE(d.fresh[P]);
  EXPECT_TRUE(d.fresh[C]);
  const auto a = run(p, d, 0);
  EXPECT_FALSE(a[P].publish);
  EXPECT_TRUE(a[C].publish);
}

TEST(StatePairing, LockstepWatchdogTimeoutJudgesTheNewestCycle) {
  StatePairing p(true, kStale, kLockstepTimeout);
  p.onState(P, 0, 0.0, yokeAt(0), 0, 0);
  run(p, p.onState(C, 0, 0.0, yokeAt(0), 0, 0), 0);
  p.onState(C, 3, 3 * T, yokeAt(0), 3 * T, 1.0);  // the copilot is ahead, the pilot's 3 is missing
  const auto d = p.onWatchdog(3 * T, 1.0 + kLockstepTimeout);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_FALSE(d.fresh[P]);  // its slot holds cycle 0
  EXPECT_TRUE(d.fresh[C]);
  const auto a = run(p, d, 2.0);
  EXPECT_EQ(a[P].cycle, 3u);
  EXPECT_FALSE(a[P].publish);
}

TEST(StatePairing, RealtimePilotClocksTheLaw) {
  StatePairing p(false, kStale, kLockstepTimeout);
  auto d = p.onState(P, 1, 1.000, yokeAt(0), 1.000, 0);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_TRUE(d.fresh[P]);
  EXPECT_FALSE(d.fresh[C]);  // never seen
  run(p, d, 0);
  EXPECT_EQ(p.onState(C, 1, 1.000, yokeAt(0), 1.001, 0).action, Action::kNone);  // pilot fresh: it clocks
  d = p.onState(P, 2, 1.001, yokeAt(0), 1.002, 0);
  EXPECT_TRUE(d.fresh[P] && d.fresh[C]);
  const auto a = run(p, d, 0);
  EXPECT_TRUE(a[P].publish && a[C].publish);  // real time publishes every yoke seen
}

TEST(StatePairing, RealtimeCopilotClocksWhileThePilotIsStale) {
  StatePairing p(false, kStale, kLockstepTimeout);
  run(p, p.onState(P, 1, 1.0, yokeAt(0), 1.0, 0), 0);
  EXPECT_EQ(p.onState(C, 1, 1.0 + kStale, yokeAt(0), 1.0 + kStale, 0).action, Action::kNone);  // exactly at limit
  const auto d = p.onState(C, 2, 1.0 + 2 * kStale, yokeAt(0), 1.0 + 2 * kStale, 0);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_FALSE(d.fresh[P]);
  EXPECT_TRUE(d.fresh[C]);
}

TEST(StatePairing, RealtimeNonFiniteIsNotFreshAndOldStampIsStale) {
  StatePairing p(false, kStale, kLockstepTimeout);
  auto d = p.onState(P, 1, 1.0, yokeAt(std::nan("")), 1.0, 0);
  EXPECT_FALSE(d.fresh[P]);
  d = p.onState(C, 1, 0.5, yokeAt(0), 1.0, 0);  // stamped half a second ago
  ASSERT_EQ(d.action, Action::kCompute);        // the pilot is not fresh: the copilot clocks
  EXPECT_FALSE(d.fresh[C]);
}

TEST(StatePairing, RealtimeWatchdogReportsTheLinkLossEveryStaleTimeout) {
  StatePairing p(false, kStale, kLockstepTimeout);
  EXPECT_EQ(p.onWatchdog(0.0, 100.0).action, Action::kNone);  // starts its clock
  const auto d = p.onWatchdog(0.0, 100.0 + kStale);
  ASSERT_EQ(d.action, Action::kCompute);
  EXPECT_FALSE(d.fresh[P] || d.fresh[C]);
  run(p, d, 100.0 + kStale);
  EXPECT_EQ(p.onWatchdog(0.0, 100.0 + 1.5 * kStale).action, Action::kNone);
  run(p, p.onState(P, 5, 200.0, yokeAt(0), 200.0, 100.5), 100.5);  // a state clocks it: the watchdog waits
  EXPECT_EQ(p.onWatchdog(200.0, 100.5 + 0.5 * kStale).action, Action::kNone);
  const auto late = p.onWatchdog(200.0 + kStale, 100.5 + kStale);
  ASSERT_EQ(late.action, Action::kCompute);
  EXPECT_TRUE(late.fresh[P]);  // exactly stale_timeout old is still fresh
}

}  // namespace
