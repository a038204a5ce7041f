// The hardware node's test-only loop stall (core/hardware/loop_stall_injection.h, issue 18 item 1): where it may be
// switched on, one stall per request, refusals while one is armed or running, the duration checked.
#include "active_yoke/core/hardware/loop_stall_injection.h"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

using namespace active_yoke;

TEST(FaultInjectionRefusal, AllowedOnTheSimBackendAndTheVirtualHubOnly) {
  EXPECT_EQ(faultInjectionRefusal("sim", ""), "");
  EXPECT_EQ(faultInjectionRefusal("sim", "can0"), "");  // the sim backend has no drive to push
  EXPECT_EQ(faultInjectionRefusal("can", "unix:/tmp/active_yoke_pilot.can"), "");
  for (const std::string real : {"can0", "vcan0", "slcan0", "", "unix", "/tmp/x.can"}) {
    const std::string why = faultInjectionRefusal("can", real);
    EXPECT_NE(why.find("refused on the real CAN interface '" + real + "'"), std::string::npos) << real << ": " << why;
  }
}

TEST(LoopStallInjector, TheDurationIsCheckedAndNamed) {
  for (const double bad : {0.0, -0.5, 10.5, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    try {
      LoopStallInjector x(bad);
      ADD_FAILURE() << bad << " s accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("loop stall duration"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("allowed (0, 10"), std::string::npos) << e.what();
    }
  }
  EXPECT_DOUBLE_EQ(LoopStallInjector(0.5).durationS(), 0.5);
  EXPECT_DOUBLE_EQ(LoopStallInjector(10.0).durationS(), 10.0);
}

TEST(LoopStallInjector, NothingArmedNoStall) {
  LoopStallInjector x(0.02);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(x.stallIfRequested(), 0.0);
  EXPECT_EQ(x.stalls(), 0u);
  EXPECT_FALSE(x.stalling());
}

TEST(LoopStallInjector, OneRequestOneStallOfAtLeastItsDuration) {
  LoopStallInjector x(0.02);
  EXPECT_EQ(x.request(), "");
  const auto t0 = std::chrono::steady_clock::now();
  const double slept = x.stallIfRequested();
  const double measured = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // clock_nanosleep to an absolute time never returns early; how late depends on the machine (not asserted).
  EXPECT_GE(slept, 0.02);
  EXPECT_GE(measured, 0.02);
  EXPECT_LE(slept, measured + 1e-6);
  EXPECT_EQ(x.stalls(), 1u);
  // Taken once: the next cycles run on.
  EXPECT_EQ(x.stallIfRequested(), 0.0);
  EXPECT_EQ(x.stalls(), 1u);
  // And it can be asked again.
  EXPECT_EQ(x.request(), "");
  EXPECT_GE(x.stallIfRequested(), 0.02);
  EXPECT_EQ(x.stalls(), 2u);
}

TEST(LoopStallInjector, ASecondRequestWhileArmedOrStallingIsRefusedAndChangesNothing) {
  LoopStallInjector x(0.2);
  ASSERT_EQ(x.request(), "");
  const std::string armed = x.request();
  EXPECT_NE(armed.find("already requested"), std::string::npos) << armed;
  std::thread loop([&] { x.stallIfRequested(); });
  while (!x.stalling() && x.stalls() == 0) std::this_thread::yield();
  if (x.stalling()) {  // (a very slow machine may have finished the 0.2 s already: nothing to check then)
    const std::string running = x.request();
    EXPECT_NE(running.find("the loop is stalled now"), std::string::npos) << running;
  }
  loop.join();
  EXPECT_EQ(x.stalls(), 1u);  // the refused requests armed no second stall
  EXPECT_EQ(x.stallIfRequested(), 0.0);
  EXPECT_EQ(x.stalls(), 1u);
}
