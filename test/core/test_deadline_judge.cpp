// DeadlineJudge: which state carries a deadline miss, and every case that is not one.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "active_yoke/core/safety/deadline_judge.h"

namespace {

using active_yoke::DeadlineJudge;
using Verdict = DeadlineJudge::Verdict;
constexpr double T = 0.001;  // [s]

TEST(DeadlineJudge, RefusesBadParameters) {
  EXPECT_THROW(DeadlineJudge(DeadlineJudge::kRing - 1, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(DeadlineJudge(DeadlineJudge::kRing - 2, 0.0));
  EXPECT_THROW(DeadlineJudge(2, -1.0), std::invalid_argument);
  try {
    DeadlineJudge(5000, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("command_slack_cycles = 5000"), std::string::npos) << e.what();
  }
}

TEST(DeadlineJudge, EveryCommandInTimeIsNoMiss) {
  DeadlineJudge judge(0, 0.0);
  for (std::uint64_t k = 0; k < 3000; ++k) {  // past the ring size
    EXPECT_EQ(judge.onState(k, k * T), Verdict::kOnTime) << k;
    judge.onCommand(k);
  }
  EXPECT_EQ(judge.missedTotal(), 0u);
}

TEST(DeadlineJudge, AMissingCommandIsJudgedSlackCyclesLate) {
  const std::uint64_t slack = 3;
  DeadlineJudge judge(slack, 0.0);
  for (std::uint64_t k = 0; k <= 20; ++k) {
    const Verdict v = judge.onState(k, k * T);
    // Command 10 never comes: state 10 + 1 + slack carries the miss, and only it.
    EXPECT_EQ(v, k == 10 + 1 + slack ? Verdict::kMissed : Verdict::kOnTime) << k;
    if (k != 10) judge.onCommand(k);
  }
  EXPECT_EQ(judge.missedTotal(), 1u);
}

TEST(DeadlineJudge, ACommandReadAfterLaterStatesIsInTime) {
  DeadlineJudge judge(2, 0.0);
  judge.onState(0, 0.0);
  judge.onCommand(0);
  EXPECT_EQ(judge.onState(1, T), Verdict::kOnTime);
  EXPECT_EQ(judge.onState(2, 2 * T), Verdict::kOnTime);
  judge.onCommand(1);  // read after state 2 although sent before it
  EXPECT_EQ(judge.onState(3, 3 * T), Verdict::kOnTime);  // judges command 0
  judge.onCommand(2);
  EXPECT_EQ(judge.onState(4, 4 * T), Verdict::kOnTime);  // judges command 1
  EXPECT_EQ(judge.missedTotal(), 0u);
}

TEST(DeadlineJudge, ARepeatedStateIsNotJudged) {
  DeadlineJudge judge(0, 0.0);
  EXPECT_EQ(judge.onState(0, 0.0), Verdict::kOnTime);
  judge.onCommand(0);
  EXPECT_EQ(judge.onState(1, T), Verdict::kOnTime);
  // No command 1; state 1 re-sent must neither judge nor count twice.
  EXPECT_EQ(judge.onState(1, T), Verdict::kRepeated);
  EXPECT_EQ(judge.onState(1, T), Verdict::kRepeated);
  EXPECT_EQ(judge.missedTotal(), 0u);
  EXPECT_EQ(judge.onState(2, 2 * T), Verdict::kMissed);
  EXPECT_EQ(judge.missedTotal(), 1u);
}

TEST(DeadlineJudge, ACycleWhoseStateWasNeverSeenIsNoMiss) {
  DeadlineJudge judge(0, 0.0);
  judge.onState(0, 0.0);
  judge.onCommand(0);
  // States 1..4 lost (the stale check covers that): state 5 judges cycle 4, which had no state.
  EXPECT_EQ(judge.onState(5, 5 * T), Verdict::kOnTime);
  // State 6 judges cycle 5, whose state was seen and whose command did not come.
  EXPECT_EQ(judge.onState(6, 6 * T), Verdict::kMissed);
}

TEST(DeadlineJudge, OutOfOrderStatesAreJudgedByTheirOwnCycle) {
  DeadlineJudge judge(0, 0.0);
  judge.onState(0, 0.0);
  judge.onCommand(0);
  judge.onState(2, 2 * T);  // state 2 before state 1: judges cycle 1, never seen
  judge.onCommand(2);
  EXPECT_EQ(judge.onState(1, T), Verdict::kOnTime);  // judges cycle 0: answered
  EXPECT_EQ(judge.onState(3, 3 * T), Verdict::kOnTime);  // judges cycle 2: answered
  EXPECT_EQ(judge.onState(4, 4 * T), Verdict::kMissed);  // judges cycle 3: seen, unanswered
}

TEST(DeadlineJudge, CyclesBeforeTheFirstCommandAreNoMiss) {
  DeadlineJudge judge(0, 0.0);  // no grace
  judge.onState(0, 0.0);
  EXPECT_EQ(judge.onState(1, T), Verdict::kMissed);  // no command at all and no grace: a miss
  for (std::uint64_t k = 2; k < 10; ++k) judge.onState(k, k * T);
  const std::uint64_t missed_before = judge.missedTotal();
  EXPECT_EQ(missed_before, 9u);
  judge.onCommand(10);  // the controller comes up at cycle 10
  EXPECT_EQ(judge.onState(10, 10 * T), Verdict::kOnTime);  // judges cycle 9 < first command
  EXPECT_EQ(judge.onState(11, 11 * T), Verdict::kOnTime);  // judges cycle 10: answered
  EXPECT_EQ(judge.onState(12, 12 * T), Verdict::kMissed);  // judges cycle 11: unanswered
}

TEST(DeadlineJudge, StartupGraceWhileNoCommandWasSeen) {
  const double grace = 0.5;  // [s]
  DeadlineJudge judge(0, grace);
  EXPECT_EQ(judge.onState(100, 10.0), Verdict::kOnTime);  // the first state starts the grace
  EXPECT_EQ(judge.onState(101, 10.0 + grace * 0.99), Verdict::kOnTime);
  EXPECT_EQ(judge.onState(102, 10.0 + grace), Verdict::kMissed);  // grace over, still no command
  judge.onCommand(102);
  EXPECT_EQ(judge.onState(103, 10.0 + grace + T), Verdict::kOnTime);
}

TEST(DeadlineJudge, GraceEndsWithTheFirstCommand) {
  DeadlineJudge judge(0, 100.0);
  judge.onState(0, 0.0);
  judge.onCommand(0);
  EXPECT_EQ(judge.onState(1, T), Verdict::kOnTime);
  EXPECT_EQ(judge.onState(2, 2 * T), Verdict::kMissed);  // within 100 s, but a command was seen
}

TEST(DeadlineJudge, NothingIsJudgedBeforeSlackPlusOneCycles) {
  DeadlineJudge judge(5, 0.0);
  for (std::uint64_t k = 0; k <= 5; ++k) EXPECT_EQ(judge.onState(k, k * T), Verdict::kOnTime) << k;
  EXPECT_EQ(judge.onState(6, 6 * T), Verdict::kMissed);  // judges cycle 0
}

TEST(DeadlineJudge, AnOldCommandInTheSameRingSlotDoesNotCount) {
  DeadlineJudge judge(0, 0.0);
  const std::uint64_t k = DeadlineJudge::kRing + 7;
  judge.onCommand(7);  // same slot as k, an earlier cycle
  judge.onState(k, 0.0);
  EXPECT_EQ(judge.onState(k + 1, T), Verdict::kMissed);
}

}  // namespace
