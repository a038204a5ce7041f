// CouplingTorqueInput: which coupling torque a state of cycle k uses, and when a held (lockstep) state is answered.
#include <gtest/gtest.h>

#include <stdexcept>

#include "active_yoke/core/control/coupling_torque_input.h"

namespace {

using active_yoke::CouplingTorqueInput;
using Action = CouplingTorqueInput::StateDecision::Action;
constexpr double kTimeout = 1.0;  // [s]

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
  EXPECT_FALSE(in.onTorque(0, 1.5));
  EXPECT_FALSE(in.onTorque(1, 2.5));  // a torque of a later cycle is not the one state 1 needs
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
  in.onTorque(0, 3.0);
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
  EXPECT_FALSE(in.onTimer(10.5));       // not yet timed out
  EXPECT_FALSE(in.onTorque(5, 9.0));    // another cycle's torque does not release it
  EXPECT_TRUE(in.pending());
  EXPECT_TRUE(in.onTorque(0, -0.75));   // cycle 0's torque releases state 1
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
  EXPECT_FALSE(in.onTimer(2.9));
  EXPECT_TRUE(in.onTimer(3.0));
}

TEST(CouplingTorqueInput, LockstepTimeoutAnswersTheHeldStateUncoupled) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  in.onState(1, 5.0);
  EXPECT_FALSE(in.onTimer(5.0 + kTimeout * 0.999));
  EXPECT_TRUE(in.onTimer(5.0 + kTimeout));
  EXPECT_FALSE(in.pending());
  EXPECT_EQ(in.timeouts(), 1u);
  EXPECT_FALSE(in.onTimer(100.0));  // nothing held any more
  EXPECT_FALSE(in.onTorque(0, 1.0)); // the torque coming late releases nothing
  EXPECT_EQ(in.onState(1, 7.0).action, Action::kResend);
}

TEST(CouplingTorqueInput, LockstepNextStateAnswersTheHeldOneUncoupledFirst) {
  CouplingTorqueInput in(true, kTimeout);
  in.onState(0, 0.0);
  in.onState(1, 0.1);  // held: torque of cycle 0 missing
  in.onTorque(1, 4.0);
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
  EXPECT_TRUE(in.onTorque(1, 2.0));
  // Out of order: an older state is not the last answered one, so it is judged by its own cycle's torque.
  EXPECT_FALSE(in.onTorque(0, 1.0));
  const auto old = in.onState(1, 0.4);
  EXPECT_EQ(old.action, Action::kAnswer);
  EXPECT_EQ(old.torque, 1.0);
}

TEST(CouplingTorqueInput, LockstepRingForgetsOldCycles) {
  CouplingTorqueInput in(true, kTimeout);
  in.onTorque(3, 1.0);
  double t = 0.0;
  EXPECT_TRUE(in.torqueFor(4, t));
  EXPECT_EQ(t, 1.0);
  in.onTorque(3 + CouplingTorqueInput::kRing, 2.0);  // same slot, later cycle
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
  in.onTorque(10, 2.0);
  in.onTorque(8, 1.0);  // an older one arriving late is still the latest received
  EXPECT_EQ(in.onState(11, 0.0).torque, 1.0);
  in.onTorque(10, 2.0);
  EXPECT_EQ(in.onState(10 + CouplingTorqueInput::kRealtimeMaxAge, 0.0).torque, 2.0);
  EXPECT_EQ(in.onState(11 + CouplingTorqueInput::kRealtimeMaxAge, 0.0).torque, 0.0);  // too old
  in.onTorque(20, 3.0);
  EXPECT_EQ(in.onState(19, 0.0).torque, 0.0);  // a torque from the future is not used
  EXPECT_FALSE(in.pending());
}

TEST(CouplingTorqueInput, RealtimeNeverHolds) {
  CouplingTorqueInput in(false, kTimeout);
  for (std::uint64_t k = 1; k < 20; ++k) EXPECT_EQ(in.onState(k, 0.0).action, Action::kAnswer);
  EXPECT_FALSE(in.pending());
  EXPECT_FALSE(in.onTimer(1e6));
  EXPECT_EQ(in.onState(19, 0.0).action, Action::kResend);
}

}  // namespace
