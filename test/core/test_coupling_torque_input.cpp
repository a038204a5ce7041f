// CouplingTorqueInput: which coupling torque a state of cycle k uses, and when a held (lockstep) state is answered.
#include <gtest/gtest.h>

#include <stdexcept>

#include "active_yoke/core/control/coupling_torque_input.h"

namespace {

using active_yoke::CouplingTorqueInput;
using Action = CouplingTorqueInput::StateDecision::Action;
constexpr double kTimeout = 1.0;  // [s]

bool onTorque(CouplingTorqueInput& in, std::uint64_t cycle, double torque) {
  double answer = 0.0;
  return in.onTorque(cycle, torque, answer);
}
bool onTimer(CouplingTorqueInput& in, double now) {
  double answer = 0.0;
  return in.onTimer(now, answer);
}

TEST(CouplingTorqueInput, RefusesANonPositiveTimeout) {
  EXPECT_THROW(CouplingTorqueInput(true, 0.0), std::invalid_argument);
  EXPECT_THROW(CouplingTorqueInput(true, -1.0), std::invalid_argument);
  try {
    CouplingTorqueInput(false, 0.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coupling_timeout = 0"), std::string::npos) << e.what();
  }
}

TEST(CouplingTorqueInput, LockstepCycleZeroIsAnsweredUncoupled) {
  CouplingTorqueInput in(true, kTimeout);
  const auto d = in.onState(0, 0.0);
  EXPECT_EQ(d.action, Action::kAnswer);
  EXPECT_EQ(d.torque, 0.0);
  EXPECT_FALSE(d.answer_pending_uncoupled);
  EXPECT_FALSE(in.pending());
}

TEST(CouplingTorqueInput, LockstepUsesExactlyTheTorqueOfThePreviousCycle) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  EXPECT_FALSE(onTorque(in, 0, 1.5));
  EXPECT_FALSE(onTorque(in, 1, 2.5));  // a torque of a later cycle is not the one state 1 needs
  const auto d = in.onState(1, 0.001);
  EXPECT_EQ(d.action, Action::kAnswer);
  EXPECT_EQ(d.torque, 1.5);
  const auto d2 = in.onState(2, 0.002);
  EXPECT_EQ(d2.action, Action::kAnswer);
  EXPECT_EQ(d2.torque, 2.5);
}

TEST(CouplingTorqueInput, LockstepRepeatedStateIsResent) {
  CouplingTorqueInput in(true, kTimeout);
  EXPECT_EQ(in.onState(0, 0.0).action, Action::kAnswer);
  EXPECT_EQ(in.onState(0, 0.5).action, Action::kResend);  // t_0 re-sent by the clock
  EXPECT_EQ(in.onState(0, 1.0).action, Action::kResend);
  onTorque(in, 0, 3.0);
  EXPECT_EQ(in.onState(1, 1.1).action, Action::kAnswer);
  EXPECT_EQ(in.onState(1, 1.2).action, Action::kResend);
  EXPECT_EQ(in.timeouts(), 0u);
}

TEST(CouplingTorqueInput, LockstepMissingTorqueHoldsTheStateUntilItArrives) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  const auto d = in.onState(1, 10.0);
  EXPECT_EQ(d.action, Action::kDefer);
  EXPECT_TRUE(in.pending());
  EXPECT_EQ(in.pendingCycle(), 1u);
  EXPECT_EQ(in.pendingSince(), 10.0);
  EXPECT_FALSE(onTimer(in, 10.5));       // not yet timed out
  EXPECT_FALSE(onTorque(in, 5, 9.0));    // another cycle's torque does not release it
  EXPECT_TRUE(in.pending());
  EXPECT_TRUE(onTorque(in, 0, -0.75));   // cycle 0's torque releases state 1
  EXPECT_FALSE(in.pending());
  EXPECT_EQ(in.onState(1, 10.6).action, Action::kResend);  // answered: a re-sent state 1 is not stepped again
  EXPECT_EQ(in.timeouts(), 0u);
}

TEST(CouplingTorqueInput, LockstepHeldStateReSentKeepsWaiting) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  EXPECT_EQ(in.onState(1, 2.0).action, Action::kDefer);
  const auto again = in.onState(1, 2.5);
  EXPECT_EQ(again.action, Action::kDefer);
  EXPECT_FALSE(again.answer_pending_uncoupled);
  EXPECT_EQ(in.pendingSince(), 2.0);  // the wait is counted from the first arrival
  EXPECT_FALSE(onTimer(in, 2.9));
  EXPECT_TRUE(onTimer(in, 3.0));
}

TEST(CouplingTorqueInput, LockstepTimeoutAnswersTheHeldStateUncoupled) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  in.onState(1, 5.0);
  EXPECT_FALSE(onTimer(in, 5.0 + kTimeout * 0.999));
  EXPECT_TRUE(onTimer(in, 5.0 + kTimeout));
  EXPECT_FALSE(in.pending());
  EXPECT_EQ(in.timeouts(), 1u);
  EXPECT_FALSE(onTimer(in, 100.0));  // nothing held any more
  EXPECT_FALSE(onTorque(in, 0, 1.0)); // the torque coming late releases nothing
  EXPECT_EQ(in.onState(1, 7.0).action, Action::kResend);
}

TEST(CouplingTorqueInput, LockstepNextStateAnswersTheHeldOneUncoupledFirst) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  in.onState(1, 0.1);  // held: torque of cycle 0 missing
  onTorque(in, 1, 4.0);
  const auto d = in.onState(2, 0.2);  // the hardware moved on
  EXPECT_TRUE(d.answer_pending_uncoupled);
  EXPECT_EQ(d.action, Action::kAnswer);
  EXPECT_EQ(d.torque, 4.0);
  EXPECT_EQ(in.timeouts(), 1u);
  EXPECT_FALSE(in.pending());
}

TEST(CouplingTorqueInput, LockstepNextStateMayBeHeldInTurn) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  in.onState(1, 0.1);
  const auto d = in.onState(2, 0.3);
  EXPECT_TRUE(d.answer_pending_uncoupled);
  EXPECT_EQ(d.action, Action::kDefer);
  EXPECT_EQ(in.pendingCycle(), 2u);
  EXPECT_EQ(in.pendingSince(), 0.3);
  EXPECT_TRUE(onTorque(in, 1, 2.0));
  // Out of order: an older state is not the last answered one, so it is judged by its own cycle's torque.
  EXPECT_FALSE(onTorque(in, 0, 1.0));
  const auto old = in.onState(1, 0.4);
  EXPECT_EQ(old.action, Action::kAnswer);
  EXPECT_EQ(old.torque, 1.0);
}

TEST(CouplingTorqueInput, LockstepRingForgetsOldCycles) {
  CouplingTorqueInput in(true, kTimeout);
  onTorque(in, 3, 1.0);
  double t = 0.0;
  EXPECT_TRUE(in.torqueFor(4, t));
  EXPECT_EQ(t, 1.0);
  onTorque(in, 3 + CouplingTorqueInput::kRing, 2.0);  // same slot, later cycle
  EXPECT_FALSE(in.torqueFor(4, t));
  EXPECT_TRUE(in.torqueFor(4 + CouplingTorqueInput::kRing, t));
  EXPECT_EQ(t, 2.0);
  EXPECT_FALSE(in.torqueFor(5, t));  // never received
}

TEST(CouplingTorqueInput, RealtimeUsesTheLatestTorqueWhileFresh) {
  CouplingTorqueInput in(false, kTimeout);
  auto d = in.onState(10, 0.0);
  EXPECT_EQ(d.action, Action::kAnswer);
  EXPECT_EQ(d.torque, 0.0);  // none received yet
  EXPECT_EQ(in.lateAnswers(), 0u) << "no torque ever received is an uncoupled yoke, not a late torque";
  onTorque(in, 10, 2.0);
  onTorque(in, 8, 1.0);  // an older one arriving late is still the latest received
  EXPECT_EQ(in.onState(11, 0.0).torque, 1.0);
  onTorque(in, 10, 2.0);
  EXPECT_EQ(in.onState(10 + CouplingTorqueInput::kRealtimeMaxAge, 0.0).torque, 2.0);
  EXPECT_EQ(in.lateAnswers(), 0u);
  // Too old: held and faded by one step, not dropped to 0.
  const double w = 1.0 - 1.0 / static_cast<double>(CouplingTorqueInput::kDefaultFadeCycles);
  EXPECT_DOUBLE_EQ(in.onState(11 + CouplingTorqueInput::kRealtimeMaxAge, 0.0).torque, 2.0 * w);
  EXPECT_EQ(in.lateAnswers(), 1u);
  onTorque(in, 20, 3.0);
  // A torque from the future is not used: the held 2 N.m fades on.
  EXPECT_DOUBLE_EQ(in.onState(19, 0.0).torque, 2.0 * (w - (1.0 - w)));
  EXPECT_EQ(in.lateAnswers(), 2u);
  EXPECT_FALSE(in.pending());
}

TEST(CouplingTorqueInput, RealtimeLateTorqueIsHeldThenFadesLinearlyToZero) {
  constexpr std::uint64_t kFade = 10;
  constexpr double kTorque = 40.0;  // [N.m] rigid coupling of a hard push
  CouplingTorqueInput in(false, kTimeout, kFade);
  onTorque(in, 0, kTorque);
  double previous = in.onState(1, 0.0).torque;
  EXPECT_EQ(previous, kTorque);
  // Held as received while at most kRealtimeMaxAge old.
  for (std::uint64_t k = 2; k <= CouplingTorqueInput::kRealtimeMaxAge; ++k) EXPECT_EQ(in.onState(k, 0.0).torque, kTorque);
  EXPECT_EQ(in.lateAnswers(), 0u);
  // Then it fades: kTorque / kFade per cycle, never more, and reaches 0 after kFade late cycles.
  for (std::uint64_t i = 1; i <= kFade + 5; ++i) {
    const double t = in.onState(CouplingTorqueInput::kRealtimeMaxAge + i, 0.0).torque;
    const double expected = i >= kFade ? 0.0 : kTorque * (1.0 - static_cast<double>(i) / kFade);
    EXPECT_NEAR(t, expected, 1e-12) << "late cycle " << i;
    EXPECT_LE(previous - t, kTorque / kFade + 1e-12) << "a step at late cycle " << i;
    EXPECT_GE(previous - t, -1e-12) << "the held torque grew at late cycle " << i;
    previous = t;
  }
  EXPECT_EQ(in.lateAnswers(), kFade + 5);
  EXPECT_EQ(in.weight(), 0.0);
}

TEST(CouplingTorqueInput, RealtimeTorquesThatComeBackFadeIn) {
  constexpr std::uint64_t kFade = 4;
  CouplingTorqueInput in(false, kTimeout, kFade);
  onTorque(in, 0, 8.0);
  EXPECT_EQ(in.onState(1, 0.0).torque, 8.0);
  // Two late cycles: weight 0.75, 0.5.
  EXPECT_DOUBLE_EQ(in.onState(1 + CouplingTorqueInput::kRealtimeMaxAge + 1, 0.0).torque, 6.0);
  EXPECT_DOUBLE_EQ(in.onState(1 + CouplingTorqueInput::kRealtimeMaxAge + 2, 0.0).torque, 4.0);
  EXPECT_DOUBLE_EQ(in.weight(), 0.5);
  // Fresh again (a new value, 10 N.m): weighted, the weight rising by 1/kFade per cycle up to 1.
  std::uint64_t k = 10;
  const double expected[] = {7.5, 10.0, 10.0};
  for (double e : expected) {
    onTorque(in, k, 10.0);
    EXPECT_DOUBLE_EQ(in.onState(k + 1, 0.0).torque, e) << "cycle " << k + 1;
    ++k;
  }
  EXPECT_EQ(in.lateAnswers(), 2u);
}

TEST(CouplingTorqueInput, RefusesAFadeOutsideItsRange) {
  EXPECT_THROW(CouplingTorqueInput(false, kTimeout, 0), std::invalid_argument);
  EXPECT_THROW(CouplingTorqueInput(true, kTimeout, 100001), std::invalid_argument);
  try {
    CouplingTorqueInput(false, kTimeout, 0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coupling fade = 0 cycles"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1, 100000]"), std::string::npos) << e.what();
  }
}

TEST(CouplingTorqueInput, LockstepTimeoutAnswersWithTheHeldFadingTorque) {
  constexpr std::uint64_t kFade = 5;
  CouplingTorqueInput in(true, kTimeout, kFade);
  in.onState(0, 0.0);
  double answer = -1.0;
  ASSERT_FALSE(in.onTorque(0, 20.0, answer));
  EXPECT_EQ(in.onState(1, 0.0).torque, 20.0);
  EXPECT_EQ(in.onState(2, 0.1).action, Action::kDefer);  // the torque of cycle 1 never comes
  ASSERT_TRUE(in.onTimer(0.1 + kTimeout, answer));
  EXPECT_DOUBLE_EQ(answer, 16.0) << "a timed-out state is answered with the held torque, one fade step down";
  EXPECT_EQ(in.timeouts(), 1u);
  EXPECT_EQ(in.lateAnswers(), 1u);
  // The hardware moves on twice more without torques: each held state fades one step further.
  EXPECT_EQ(in.onState(3, 2.0).action, Action::kDefer);
  const auto d = in.onState(4, 2.1);
  EXPECT_TRUE(d.answer_pending_uncoupled);
  EXPECT_DOUBLE_EQ(d.pending_torque, 12.0);
  // Then torques flow again: the one for state 4 releases it, weighted 0.8 (fade-in from 0.6).
  ASSERT_TRUE(in.onTorque(3, 10.0, answer));
  EXPECT_DOUBLE_EQ(answer, 8.0);
  EXPECT_EQ(in.lateAnswers(), 2u);
  EXPECT_EQ(in.timeouts(), 2u);
}

TEST(CouplingTorqueInput, RealtimeNeverHolds) {
  CouplingTorqueInput in(false, kTimeout);
  for (std::uint64_t k = 1; k < 20; ++k) EXPECT_EQ(in.onState(k, 0.0).action, Action::kAnswer);
  EXPECT_FALSE(in.pending());
  EXPECT_FALSE(onTimer(in, 1e6));
  EXPECT_EQ(in.onState(19, 0.0).action, Action::kResend);
}

}  // namespace
