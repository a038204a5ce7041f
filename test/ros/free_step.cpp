// Test 1: free-yoke torque step. The pilot pushes a 1 N.m step at t = 1.0 s (cycle 1000) with no impedance of
// his own; the admittance Yref = 1/(Ja s^2 + Da s + Ka) makes theta_y settle at C / Ka (closed form of the static
// gain), here 1 / 1 = 1 rad, which must hold within 2 % over the last 0.5 s of a 5 s run; the
// admittance output theta_ref itself must be at C / Ka within 0.5 %.
#include "suite_fixture.h"

#include "active_yoke/ControllerState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

TEST(FreeStep, SettlesAtTorqueOverKa) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<ControllerState> ctl(nh, "/pilot/controller/state");
  LockstepGate gate(nh, [&] { return hw.connected() && ctl.connected(); });

  const double Ka = 1.0, step = 1.0, expected = step / Ka;  // [N.m/rad], [N.m], [rad]
  const std::uint64_t k_step = 1000, k_end = 5000;
  ASSERT_TRUE(waitCycle(hw, k_end, simBudget(5.0))) << "no hw/state up to cycle " << k_end;
  ASSERT_TRUE(waitCycle(ctl, k_end, 30.0));

  const auto states = byCycle(hw.snapshot());
  const auto ctls = byCycle(ctl.snapshot());
  // The gate opened only once connected: every cycle from the start is here, without gaps.
  for (std::uint64_t k = 1; k <= k_end; ++k) ASSERT_TRUE(states.count(k)) << "hw/state cycle " << k << " missing";

  // Before the step the yoke rests at 0.
  for (std::uint64_t k = k_step - 100; k < k_step; ++k) EXPECT_NEAR(states.at(k)->theta_y, 0.0, 1e-3) << k;
  // The response moves toward the final value (it is not at rest right after the step).
  EXPECT_GT(std::fabs(states.at(k_step + 300)->theta_y), 0.08 * expected);

  double worst = 0.0, mean_torque = 0.0;
  int n = 0;
  for (std::uint64_t k = k_end - 500; k <= k_end; ++k) {
    const auto& s = states.at(k);
    ASSERT_TRUE(std::isfinite(s->theta_y));
    worst = std::max(worst, std::fabs(s->theta_y - expected));
    mean_torque += s->torque_measured;
    ++n;
    EXPECT_EQ(s->drive_state, YokeState::DRIVE_ENABLED);
  }
  mean_torque /= n;
  EXPECT_LE(worst, 0.02 * expected) << "theta_y not within 2 % of C/Ka = " << expected << " rad over [4.5, 5] s";
  // The pilot's push is what the torque sensor reads at rest (no pilot impedance, yoke at rest).
  EXPECT_NEAR(mean_torque, step, 0.02 * step);

  // The impedance in force is the launch value, not the config default (Ja = 1, Da = 0.44).
  for (std::uint64_t k = k_end - 500; k <= k_end; ++k) {
    ASSERT_TRUE(ctls.count(k)) << "controller/state " << k;
    ASSERT_NEAR(ctls.at(k)->theta_ref, expected, 0.005 * expected) << "theta_ref at cycle " << k;
  }
  const auto& c = ctls.rbegin()->second;
  EXPECT_NEAR(c->Ja, 0.2, 1e-12);
  EXPECT_NEAR(c->Da, 0.72, 1e-12);
  EXPECT_NEAR(c->Ka, 1.0, 1e-12);
  EXPECT_TRUE(c->enabled);
  EXPECT_NEAR(c->fade, 1.0, 1e-12);
}

ACTIVE_YOKE_ROSTEST_MAIN("free_step_test")
