// Test 5: kill the controller process (XML-RPC shutdown at the URI the master's lookupNode gives) while the
// pilot pushes 2 N.m (so the motor holds a non-zero torque). With the last command answering cycle c, the
// guard zeroes the torque once the command is watchdog_cycles = 5 cycles old (cycle c + 5), which the state of
// the next cycle reports (torque_applied is the torque of the coming period) plus one drive-pipeline sample
// (command_delay 1): torque_applied must be 0 with FAULT_COMMAND_TIMEOUT from state c + 7 at the latest -
// before the monitor's own deadline-miss trip (10 cycles after its 200-cycle lockstep slack), so this is the
// hardware's defence alone.
#include "suite_fixture.h"


#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;


TEST(ControllerKill, HardwareWatchdogZeroesTheTorque) {
  ros::NodeHandle nh;
  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<MotorCommand> cmd(nh, "/pilot/hw/command");
  Recorder<SafetyState> safety(nh, "/pilot/safety/state");
  LockstepGate gate(nh, [&] { return hw.connected() && cmd.connected() && safety.connected(); });
  auto trips = [&] {
    std::string text;
    for (const auto& s : safety.snapshot())
      if (s->tripped) text += " [cycle " + std::to_string(s->cycle) + ": " + s->detail + "]";
    return text.empty() ? std::string(" none") : text;
  };

  ASSERT_TRUE(waitCycle(hw, 1200, simBudget(1.2)));
  std::string why;
  ASSERT_TRUE(killNode("/pilot/controller", "rostest: controller killed on purpose", why)) << why;

  // Wait until the commands stopped for good and the hardware ran 30 cycles past the last one.
  std::uint64_t c = 0;
  ASSERT_TRUE(waitUntil([&] {
    auto last_cmd = cmd.last();
    auto last_state = hw.last();
    c = last_cmd->cycle;
    return last_state->cycle >= c + 30;
  }, 120.0)) << "the hardware stopped advancing after the controller died";
  const auto states = byCycle(hw.snapshot());

  ASSERT_GT(c, 1200u - 1) << "the controller answered no state after the kill request";
  EXPECT_GT(std::fabs(states.at(c)->torque_applied), 0.5) << "no torque to cut: the test would prove nothing; "
                                                            << "monitor trips:" << trips();
  for (std::uint64_t k = c + 7; k <= c + 30; ++k) {
    ASSERT_TRUE(states.count(k)) << "hw/state " << k << " missing";
    EXPECT_EQ(states.at(k)->torque_applied, 0.0) << "torque still applied " << k - c << " cycles after the last command";
  }
  EXPECT_TRUE(states.at(c + 7)->fault_bits & YokeState::FAULT_COMMAND_TIMEOUT)
      << "fault_bits " << states.at(c + 7)->fault_bits;
  // The cut came from the watchdog, not from the monitor (its deadline-miss trip needs 10 + 200 cycles).
  EXPECT_FALSE(states.at(c + 7)->fault_bits & YokeState::FAULT_SAFETY_TRIP) << "monitor trips:" << trips();
}

ACTIVE_YOKE_ROSTEST_MAIN("controller_kill_test")
