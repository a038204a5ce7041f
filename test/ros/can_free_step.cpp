// Issue 10: the same free-yoke step over the simulated backend (pilot) and over CAN (copilot, virtual drive and
// sensor module behind a hub), in one lockstep run. The CAN path quantizes: the command to 1 per mille of the
// rated torque (32 mN.m at the yoke), the potentiometer to 62.5 urad, the torque sensor to 1.25 mN.m, the motor
// position to 2 pi / (16384 * 100) rad. The two theta_y trajectories must agree within 1 % of the step's 1 rad
// at every cycle, and the CAN one must settle at C / Ka within 2 % as test 1 asks of the mock.
#include "suite_fixture.h"

#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

TEST(CanFreeStep, SameThetaYTrajectoryAsTheSimulatedBackend) {
  ros::NodeHandle nh;
  Recorder<YokeState> sim(nh, "/pilot/hw/state");
  Recorder<YokeState> can(nh, "/copilot/hw/state");
  LockstepGate gate(nh, [&] { return sim.connected() && can.connected(); });
  const std::uint64_t k_end = 5000;
  ASSERT_TRUE(waitCycle(sim, k_end, simBudget(5.0)));
  ASSERT_TRUE(waitCycle(can, k_end, 60.0));
  const auto a = byCycle(sim.snapshot());
  const auto b = byCycle(can.snapshot());
  double worst = 0.0;
  std::uint64_t worst_k = 0;
  for (std::uint64_t k = 1; k <= k_end; ++k) {
    ASSERT_TRUE(a.count(k) && b.count(k)) << "cycle " << k;
    const double d = std::fabs(a.at(k)->theta_y - b.at(k)->theta_y);
    if (d > worst) {
      worst = d;
      worst_k = k;
    }
    ASSERT_EQ(b.at(k)->fault_bits & (YokeState::FAULT_DRIVE | YokeState::FAULT_SENSOR), 0u) << "cycle " << k;
  }
  std::printf("can_free_step: max |theta_y(sim) - theta_y(can)| = %.6f rad at cycle %llu\n", worst,
              static_cast<unsigned long long>(worst_k));
  EXPECT_LE(worst, 0.01) << "at cycle " << worst_k;
  EXPECT_GT(std::fabs(b.at(1300)->theta_y), 0.08);  // it moved
  for (std::uint64_t k = k_end - 500; k <= k_end; ++k) {
    EXPECT_NEAR(b.at(k)->theta_y, 1.0, 0.02) << k;
    EXPECT_EQ(b.at(k)->drive_state, YokeState::DRIVE_ENABLED);
  }
  // torque_applied is what the drive reports: whole per mille of 0.32 N.m x 100.
  const double q = b.at(k_end)->torque_applied / 0.032;
  EXPECT_NEAR(q, std::round(q), 1e-6);
}

ACTIVE_YOKE_ROSTEST_MAIN("can_free_step_test")
