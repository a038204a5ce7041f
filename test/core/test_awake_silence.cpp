// AwakeSilence: the silence a listener heard while awake, against sums written out by hand.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "active_yoke/core/safety/awake_silence.h"

namespace {

using active_yoke::AwakeSilence;

TEST(AwakeSilence, RefusesABadMaxTick) {
  EXPECT_THROW(AwakeSilence(0.0), std::invalid_argument);
  EXPECT_THROW(AwakeSilence(-0.1), std::invalid_argument);
  EXPECT_THROW(AwakeSilence(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  try {
    AwakeSilence bad(-2.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_tick = -2"), std::string::npos) << e.what();
  }
}

TEST(AwakeSilence, RegularTicksAddUpTheWallTime) {
  AwakeSilence s(0.1);
  s.heard(10.0);
  for (int k = 1; k <= 30; ++k) s.tick(10.0 + 0.02 * k);  // 30 ticks of 20 ms: 0.6 s
  EXPECT_NEAR(s.silence(), 0.6, 1e-12);
  s.heard(10.61);
  EXPECT_EQ(s.silence(), 0.0);
  s.tick(10.65);
  EXPECT_NEAR(s.silence(), 0.04, 1e-12);
}

TEST(AwakeSilence, TheListenersOwnStopCountsOneMaxTick) {
  // Awake 0.2 s without a message, then stopped 3 s (SIGSTOP): 0.2 + 0.1, not 3.2. A check with a 0.5 s rule
  // right after the listener runs again must not see the speaker as silent.
  AwakeSilence s(0.1);
  s.heard(0.0);
  for (int k = 1; k <= 10; ++k) s.tick(0.02 * k);
  s.tick(3.2);
  EXPECT_NEAR(s.silence(), 0.3, 1e-12);
  EXPECT_LT(s.silence(), 0.5);
  // The speaker really is silent after that: the rule holds again 0.2 s of awake ticks later.
  for (int k = 1; k <= 10; ++k) s.tick(3.2 + 0.02 * k);
  EXPECT_NEAR(s.silence(), 0.5, 1e-12);
}

TEST(AwakeSilence, AMessageAfterTheStopStartsTheSilenceAgain) {
  AwakeSilence s(0.05);
  s.heard(1.0);
  s.tick(5.0);  // the stop
  s.heard(5.001);  // the messages of the stop, read
  EXPECT_EQ(s.silence(), 0.0);
  s.tick(5.04);
  EXPECT_NEAR(s.silence(), 0.039, 1e-12);
}

TEST(AwakeSilence, TheFirstTickOnlyStartsTheClock) {
  AwakeSilence s(0.1);
  EXPECT_FALSE(s.heardAny());
  s.tick(100.0);
  EXPECT_EQ(s.silence(), 0.0);
  s.tick(100.05);
  EXPECT_NEAR(s.silence(), 0.05, 1e-12);
  EXPECT_FALSE(s.heardAny());
}

TEST(AwakeSilence, TimeGoingBackOrNotFiniteAddsNothing) {
  AwakeSilence s(0.1);
  s.heard(2.0);
  s.tick(1.5);
  EXPECT_EQ(s.silence(), 0.0);
  s.tick(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(s.silence(), 0.0);
  s.tick(2.03);  // from the newest time seen, 2.0
  EXPECT_NEAR(s.silence(), 0.03, 1e-12);
}

}  // namespace
