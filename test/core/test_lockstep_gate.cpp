// LockstepGate: when the lockstep clock ticks, re-sends t_0, times out, waits for the recorder, finishes.
#include <gtest/gtest.h>

#include <stdexcept>

#include "active_yoke/core/sim/lockstep_gate.h"

namespace {

using active_yoke::LockstepGate;

LockstepGate::Config twoYokes() {
  LockstepGate::Config c;
  c.participants = 2;
  c.timeout = 2.0;
  c.period_ns = 1000000;  // 1 kHz
  return c;
}

// Both yokes answer the current cycle; returns the last step.
LockstepGate::Step answerAll(LockstepGate& g, double now) {
  g.onCommand(0, g.cycle(), now);
  return g.onCommand(1, g.cycle(), now);
}

TEST(LockstepGate, RefusesBadConfig) {
  auto c = twoYokes();
  c.timeout = 0.0;
  EXPECT_THROW(LockstepGate(c, false), std::invalid_argument);
  c = twoYokes();
  c.participants = 0;
  EXPECT_THROW(LockstepGate(c, false), std::invalid_argument);
  c = twoYokes();
  c.period_ns = 0;
  EXPECT_THROW(LockstepGate(c, false), std::invalid_argument);
  c = twoYokes();
  c.recorder_window = 0;
  EXPECT_THROW(LockstepGate(c, false), std::invalid_argument);
  c = twoYokes();
  c.duration = -1.0;
  EXPECT_THROW(LockstepGate(c, false), std::invalid_argument);
}

TEST(LockstepGate, TicksOnceEveryParticipantAnswered) {
  LockstepGate g(twoYokes(), false);
  EXPECT_TRUE(g.start(0.0).tick);
  EXPECT_EQ(g.clockNs(), 1u);  // t_0 is 1 ns, not 0
  EXPECT_FALSE(g.onCommand(0, 0, 0.0).tick);
  EXPECT_FALSE(g.onCommand(0, 0, 0.0).tick);  // the same yoke twice is not both
  EXPECT_TRUE(g.onCommand(1, 0, 0.0).tick);
  EXPECT_EQ(g.cycle(), 1u);
  EXPECT_EQ(g.clockNs(), 1000000u);
  EXPECT_TRUE(answerAll(g, 0.0).tick);
  EXPECT_EQ(g.cycle(), 2u);
  EXPECT_EQ(g.clockNs(), 2000000u);
}

TEST(LockstepGate, AnswersToEarlierCyclesDoNotCount) {
  LockstepGate g(twoYokes(), false);
  g.start(0.0);
  answerAll(g, 0.0);  // cycle 1 now
  g.onCommand(0, 0, 0.0);  // a late answer to a re-sent t_0
  EXPECT_FALSE(g.onCommand(1, 1, 0.0).tick);
  EXPECT_TRUE(g.onCommand(0, 1, 0.0).tick);
  // An answer of a later cycle counts (cycle >= k).
  g.onCommand(0, 5, 0.0);
  EXPECT_TRUE(g.onCommand(1, 2, 0.0).tick);
  EXPECT_FALSE(g.onCommand(7, 3, 0.0).tick);  // no such participant: ignored
}

TEST(LockstepGate, CouplingIsGatedOnlyWhenAsked) {
  auto c = twoYokes();
  c.gate_coupling = true;
  LockstepGate g(c, false);
  g.start(0.0);
  EXPECT_FALSE(answerAll(g, 0.0).tick);
  EXPECT_FALSE(g.onCoupling(0, 0, 0.0).tick);
  EXPECT_TRUE(g.onCoupling(1, 0, 0.0).tick);

  LockstepGate ungated(twoYokes(), false);
  ungated.start(0.0);
  EXPECT_FALSE(ungated.onCoupling(0, 0, 0.0).tick);
  EXPECT_TRUE(answerAll(ungated, 0.0).tick);
}

TEST(LockstepGate, CycleZeroIsResentNotTimedOut) {
  LockstepGate g(twoYokes(), false);  // timeout 2 s, t_0 re-sent every 0.5 s
  g.start(10.0);
  g.onCommand(0, 0, 10.1);
  EXPECT_FALSE(g.onTimer(10.49).tick);
  const auto s = g.onTimer(10.5);
  EXPECT_TRUE(s.tick && s.resent_first);
  EXPECT_FALSE(s.timed_out);
  EXPECT_FALSE(g.missingCommand(0));
  EXPECT_TRUE(g.missingCommand(1));
  EXPECT_EQ(g.cycle(), 0u);
  EXPECT_EQ(g.timeouts(), 0u);
  EXPECT_TRUE(g.onTimer(11.0).resent_first);  // and again
  EXPECT_TRUE(g.onCommand(1, 0, 11.1).tick);  // yoke 0's answer was kept
  EXPECT_EQ(g.cycle(), 1u);
}

TEST(LockstepGate, ALaterCycleTimesOutAfterTheTimeout) {
  auto c = twoYokes();
  c.gate_coupling = true;
  LockstepGate g(c, false);
  g.start(0.0);
  answerAll(g, 0.0);
  g.onCoupling(0, 0, 0.0);
  g.onCoupling(1, 0, 0.0);
  ASSERT_EQ(g.cycle(), 1u);
  answerAll(g, 1.0);
  g.onCoupling(0, 1, 1.0);
  EXPECT_FALSE(g.onTimer(1.9).tick);
  const auto s = g.onTimer(2.0);
  EXPECT_TRUE(s.timed_out && s.tick);
  EXPECT_FALSE(s.resent_first);
  EXPECT_EQ(g.cycle(), 2u);
  EXPECT_EQ(g.timeouts(), 1u);
  EXPECT_FALSE(g.missingCommand(0) || g.missingCommand(1) || g.missingCoupling(0));
  EXPECT_TRUE(g.missingCoupling(1));
  EXPECT_FALSE(g.onTimer(3.9).tick);  // the new cycle has its own deadline
  EXPECT_TRUE(g.onTimer(4.0).timed_out);
}

TEST(LockstepGate, HeldCycleZeroWaitsForRelease) {
  LockstepGate g(twoYokes(), true);
  EXPECT_TRUE(g.start(0.0).tick);  // t_0 is published so the recorder can subscribe
  EXPECT_FALSE(answerAll(g, 0.0).tick);
  EXPECT_FALSE(g.onTimer(100.0).tick);  // neither re-sent nor timed out while held
  EXPECT_TRUE(g.held());
  const auto s = g.release(100.0);
  EXPECT_TRUE(s.tick);
  EXPECT_EQ(g.cycle(), 0u);  // t_0 again, now recorded
  EXPECT_FALSE(g.release(100.0).tick);
  EXPECT_FALSE(g.onCommand(0, 0, 100.0).tick);  // the answers before the release do not count
  EXPECT_TRUE(g.onCommand(1, 0, 100.0).tick);
}

TEST(LockstepGate, FinishesAtTheDuration) {
  auto c = twoYokes();
  c.duration = 0.003;  // 3 cycles of 1 ms
  LockstepGate g(c, false);
  g.start(0.0);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(answerAll(g, 0.0).tick);
  EXPECT_EQ(g.cycle(), 3u);
  const auto s = answerAll(g, 0.0);
  EXPECT_TRUE(s.finished);
  EXPECT_FALSE(s.tick);
  EXPECT_TRUE(g.finished());
  EXPECT_FALSE(answerAll(g, 0.0).finished);  // once
  EXPECT_FALSE(g.onTimer(1e6).tick);           // no timeouts after the end
  EXPECT_EQ(g.cycle(), 3u);
}

TEST(LockstepGate, RecorderWindowBlocksAndAcknowledgementsRelease) {
  auto c = twoYokes();
  c.gate_recorder = true;
  c.recorder_window = 3;
  LockstepGate g(c, false);
  g.start(0.0);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(answerAll(g, 0.0).tick);  // cycles 1..3 need no acknowledgement
  EXPECT_EQ(g.cycle(), 3u);
  EXPECT_FALSE(answerAll(g, 1.0).tick);  // cycle 4 needs cycle 1 acknowledged
  EXPECT_FALSE(g.onRecorderAck(0, 1.5).tick);
  const auto s = g.onTimer(5.0);  // past the participants' deadline: blocked on the recorder is no timeout
  EXPECT_FALSE(s.tick || s.timed_out);
  EXPECT_EQ(g.timeouts(), 0u);
}

TEST(LockstepGate, RecorderAcknowledgementTicksTheBlockedCycle) {
  auto c = twoYokes();
  c.gate_recorder = true;
  c.recorder_window = 3;
  LockstepGate g(c, false);
  g.start(0.0);
  for (int k = 0; k < 3; ++k) answerAll(g, 0.0);
  EXPECT_FALSE(answerAll(g, 1.0).tick);
  EXPECT_FALSE(g.onRecorderAck(0, 1.5).tick);
  EXPECT_TRUE(g.onRecorderAck(1, 2.0).tick);
  EXPECT_EQ(g.cycle(), 4u);
  EXPECT_FALSE(g.onRecorderAck(9, 2.0).tick);  // not blocked: nothing to release
  EXPECT_EQ(g.recorderAcked(), 9u);
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(answerAll(g, 2.0).tick);  // up to 9 + 3 = 12
  EXPECT_EQ(g.cycle(), 12u);
  EXPECT_FALSE(answerAll(g, 2.0).tick);
}

TEST(LockstepGate, SilentRecorderIsGivenUp) {
  auto c = twoYokes();
  c.gate_recorder = true;
  c.recorder_window = 2;
  c.recorder_timeout = 10.0;
  LockstepGate g(c, false);
  g.start(0.0);
  answerAll(g, 0.0);
  answerAll(g, 0.0);
  EXPECT_FALSE(answerAll(g, 5.0).tick);  // blocked from 5 s
  EXPECT_FALSE(g.onRecorderAck(0, 8.0).tick);  // an acknowledgement that frees nothing restarts the wait
  EXPECT_FALSE(g.onTimer(17.9).tick);
  const auto s = g.onTimer(18.0);
  EXPECT_TRUE(s.recorder_given_up && s.tick);
  EXPECT_FALSE(s.timed_out);
  EXPECT_EQ(g.cycle(), 3u);
  EXPECT_FALSE(g.gatingRecorder());
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(answerAll(g, 18.0).tick);  // no window any more
}

TEST(LockstepGate, NeverAcknowledgingRecorderIsGivenUpFromTheBlock) {
  auto c = twoYokes();
  c.gate_recorder = true;
  c.recorder_window = 1;
  c.recorder_timeout = 10.0;
  LockstepGate g(c, false);
  g.start(0.0);
  answerAll(g, 0.0);
  EXPECT_FALSE(answerAll(g, 3.0).tick);
  EXPECT_FALSE(answerAll(g, 8.0).tick);  // answers repeated while blocked do not restart the wait
  EXPECT_FALSE(g.onTimer(12.9).recorder_given_up);
  EXPECT_TRUE(g.onTimer(13.0).recorder_given_up);
}

}  // namespace
