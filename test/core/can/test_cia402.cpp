// CiA 402 drive profile: states from statusword masks (with an exhaustive check that no statusword matches
// two states), controlword set/clear commands, the supervisor through every transition of the enabling
// sequence, disable, quick stop, fault reaction, fault and the single rising edge of fault reset; unit
// conversions against hand-computed values; the CiA 401 analogue input scaling and range check.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "active_yoke/core/can/cia401.h"
#include "active_yoke/core/can/cia402.h"

namespace active_yoke {
namespace can {
namespace {

// Statuswords as a drive reports them (voltage enabled bit 4 and remote bit 9 set where a real drive would).
constexpr std::uint16_t kNotReady = 0x0000;
constexpr std::uint16_t kSwitchOnDisabled = 0x0250;
constexpr std::uint16_t kReady = 0x0231;
constexpr std::uint16_t kSwitchedOn = 0x0233;
constexpr std::uint16_t kOpEnabled = 0x0237;
constexpr std::uint16_t kQuickStopActive = 0x0217;
constexpr std::uint16_t kFaultReaction = 0x021F;
constexpr std::uint16_t kFault = 0x0218;
constexpr std::int8_t kCst = 10;

TEST(Cia402, StateFromStatuswordMasks) {
  EXPECT_EQ(driveStateFromStatusword(kNotReady), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(driveStateFromStatusword(kSwitchOnDisabled), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(driveStateFromStatusword(kReady), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(driveStateFromStatusword(kSwitchedOn), DriveState::kSwitchedOn);
  EXPECT_EQ(driveStateFromStatusword(kOpEnabled), DriveState::kOperationEnabled);
  EXPECT_EQ(driveStateFromStatusword(kQuickStopActive), DriveState::kQuickStopActive);
  EXPECT_EQ(driveStateFromStatusword(kFaultReaction), DriveState::kFaultReactionActive);
  EXPECT_EQ(driveStateFromStatusword(kFault), DriveState::kFault);
  EXPECT_EQ(driveStateFromStatusword(0x0008), DriveState::kFault);
  // Bits outside the masks (warning, remote, target reached, internal limit, mode bits) do not matter.
  EXPECT_EQ(driveStateFromStatusword(kOpEnabled | 0xFC90), DriveState::kOperationEnabled);
  EXPECT_EQ(driveStateFromStatusword(0x0041), DriveState::kUnknown);
  EXPECT_STREQ(driveStateName(DriveState::kQuickStopActive), "quick stop active");
}

TEST(Cia402, NoStatuswordMatchesTwoStates) {
  struct Pattern {
    std::uint16_t mask, value;
    DriveState state;
  };
  const Pattern table[] = {{0x4F, 0x00, DriveState::kNotReadyToSwitchOn}, {0x4F, 0x40, DriveState::kSwitchOnDisabled},
                           {0x6F, 0x21, DriveState::kReadyToSwitchOn},    {0x6F, 0x23, DriveState::kSwitchedOn},
                           {0x6F, 0x27, DriveState::kOperationEnabled},   {0x6F, 0x07, DriveState::kQuickStopActive},
                           {0x4F, 0x0F, DriveState::kFaultReactionActive}, {0x4F, 0x08, DriveState::kFault}};
  int known = 0;
  for (unsigned sw = 0; sw <= 0xFFFF; ++sw) {
    int matches = 0;
    DriveState expected = DriveState::kUnknown;
    for (const Pattern& p : table) {
      if ((sw & p.mask) == p.value) {
        ++matches;
        expected = p.state;
      }
    }
    ASSERT_LE(matches, 1) << std::hex << sw;
    ASSERT_EQ(driveStateFromStatusword(static_cast<std::uint16_t>(sw)), expected) << std::hex << sw;
    known += matches;
  }
  // A 0x4F state fixes 5 bits (2^11 statuswords each), a 0x6F state 6 bits (2^10 each).
  EXPECT_EQ(known, 4 * 2048 + 4 * 1024);
}

TEST(Cia402, ControlwordCommandsAreSetClearMasks) {
  using namespace controlword;
  EXPECT_EQ(kShutdown.apply(0x0000), 0x0006);
  EXPECT_EQ(kSwitchOn.apply(0x0006), 0x0007);
  EXPECT_EQ(kEnableOperation.apply(0x0007), 0x000F);
  EXPECT_EQ(kDisableOperation.apply(0x000F), 0x0007);
  EXPECT_EQ(kDisableVoltage.apply(0x000F), 0x0000);     // pattern 0xxx xx0x, the x bits cleared too
  EXPECT_EQ(kShutdown.apply(0x000F), 0x0006);           // 0xxx x110, bit 3 cleared
  EXPECT_EQ(kQuickStop.apply(0x000F) & 0x0006, 0x0002);   // pattern xxxx x01x
  EXPECT_EQ(kFaultReset.apply(0x0000), 0x0080);
  EXPECT_EQ(kShutdown.apply(0x0080), 0x0006);  // every command clears fault reset
  // The halt bit and the mode-specific bits survive every command.
  for (const ControlwordOp& op : {kShutdown, kSwitchOn, kEnableOperation, kDisableVoltage, kQuickStop}) {
    EXPECT_EQ(op.apply(0x0170) & 0x0170, 0x0170);
  }
}

TEST(Cia402Supervisor, StaysOffUntilAskedThenWalksTheEnablingSequence) {
  Cia402Supervisor s;
  EXPECT_EQ(s.update(kNotReady, 0), 0x0000);
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);  // no request: disable voltage
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);
  s.requestEnable();
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0006);  // transition 2: shutdown
  EXPECT_EQ(s.update(kReady, kCst), 0x0007);             // 3: switch on
  EXPECT_FALSE(s.torqueActive());
  EXPECT_EQ(s.update(kSwitchedOn, kCst), 0x000F);  // 4: enable operation
  EXPECT_EQ(s.update(kOpEnabled, kCst), 0x000F);
  EXPECT_TRUE(s.torqueActive());
  EXPECT_EQ(s.state(), DriveState::kOperationEnabled);
}

TEST(Cia402Supervisor, OperationEnabledOnlyInTheConfirmedMode) {
  Cia402Supervisor s;
  s.requestEnable();
  EXPECT_EQ(s.update(kSwitchedOn, 0), 0x0007);  // 0x6061 not yet 10: hold switched on
  EXPECT_EQ(s.update(kSwitchedOn, 4), 0x0007);
  EXPECT_FALSE(s.modeConfirmed());
  EXPECT_EQ(s.update(kSwitchedOn, kCst), 0x000F);
  EXPECT_EQ(s.update(kOpEnabled, kCst), 0x000F);
  // The mode changes under us: disable and drop the request.
  EXPECT_EQ(s.update(kOpEnabled, 9) & 0x0002, 0);
  EXPECT_EQ(s.modeLosses(), 1u);
  EXPECT_FALSE(s.enableRequested());
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);  // stays disabled
  EXPECT_FALSE(s.torqueActive());
}

TEST(Cia402Supervisor, DisableFromEveryEnabledState) {
  for (std::uint16_t sw : {kReady, kSwitchedOn, kOpEnabled}) {
    Cia402Supervisor s;
    s.requestEnable();
    s.update(sw, kCst);
    s.requestDisable();
    const std::uint16_t cw = s.update(sw, kCst);
    EXPECT_EQ(cw & 0x0002, 0) << std::hex << sw;  // transitions 7, 9, 10: disable voltage
    EXPECT_EQ(cw & 0x0080, 0);
    EXPECT_FALSE(s.enableRequested());
    EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);  // and it stays there
  }
}

TEST(Cia402Supervisor, QuickStopIsHeldThenDisabledAndNeverReEnabled) {
  Cia402Supervisor s;
  s.requestEnable();
  s.update(kSwitchedOn, kCst);
  s.update(kOpEnabled, kCst);
  s.requestQuickStop();
  EXPECT_EQ(s.update(kOpEnabled, kCst), 0x000B);  // transition 11
  EXPECT_EQ(s.update(kQuickStopActive, kCst), 0x000B);
  EXPECT_EQ(s.update(kQuickStopActive, kCst), 0x000B);
  EXPECT_FALSE(s.torqueActive());
  // The drive finished its quick stop (0x605A) and went to switch on disabled (transition 12).
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);
  EXPECT_FALSE(s.enableRequested());
}

TEST(Cia402Supervisor, DriveQuickStopByItselfDropsTheEnable) {
  // E.g. the drive's 0x6007 reaction to a lost master heartbeat.
  Cia402Supervisor s;
  s.requestEnable();
  s.update(kSwitchedOn, kCst);
  s.update(kOpEnabled, kCst);
  EXPECT_EQ(s.update(kQuickStopActive, kCst), 0x000B);
  EXPECT_FALSE(s.enableRequested());
  EXPECT_EQ(s.unexpectedExitState(), DriveState::kQuickStopActive);
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst) & 0x0002, 0);
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst) & 0x0002, 0);  // not back to shutdown/enable by itself
}

// Issue 18 item 2: a drive that left operation enabled by itself (STO or an E-stop cutting only the power
// stage -> switch on disabled; another master's controlword -> ready to switch on / switched on; under-voltage
// -> not ready) is not walked back: the request is dropped, the reason kept, and only a new requestEnable()
// walks the enabling sequence again.
TEST(Cia402Supervisor, AnExitFromOperationEnabledTheMasterDidNotAskForIsNotWalkedBack) {
  for (std::uint16_t exit_sw : {kSwitchOnDisabled, kReady, kSwitchedOn, kNotReady}) {
    SCOPED_TRACE(exit_sw);
    Cia402Supervisor s;
    s.requestEnable();
    s.update(kSwitchedOn, kCst);
    s.update(kOpEnabled, kCst);
    ASSERT_TRUE(s.torqueActive());
    EXPECT_FALSE(s.unexpectedExit());
    const std::uint16_t cw = s.update(exit_sw, kCst);
    EXPECT_EQ(cw & 0x0002, 0) << "disable voltage, not shutdown / switch on";
    EXPECT_FALSE(s.enableRequested());
    EXPECT_TRUE(s.unexpectedExit());
    EXPECT_EQ(s.unexpectedExits(), 1u);
    EXPECT_NE(std::string(s.unexpectedExitReason()).find("by itself"), std::string::npos) << s.unexpectedExitReason();
    // The drive is ready again (STO released, power back): it stays off for as many cycles as it likes.
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0000);
      EXPECT_EQ(s.update(kReady, kCst) & 0x0001, 0);
    }
    EXPECT_FALSE(s.torqueActive());
    EXPECT_TRUE(s.unexpectedExit()) << "the reason stays until a new enable";
    // A new enable walks the normal path and clears the reason.
    s.requestEnable();
    EXPECT_FALSE(s.unexpectedExit());
    EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0006);
    EXPECT_EQ(s.update(kReady, kCst), 0x0007);
    EXPECT_EQ(s.update(kSwitchedOn, kCst), 0x000F);
    EXPECT_EQ(s.update(kOpEnabled, kCst), 0x000F);
    EXPECT_TRUE(s.torqueActive());
  }
  // An exit the master asked for is not one, even when it re-enables before the drive reported the disable.
  {
    Cia402Supervisor r;
    r.requestEnable();
    r.update(kSwitchedOn, kCst);
    r.update(kOpEnabled, kCst);
    r.update(kOpEnabled, kCst);
    r.requestDisable();
    EXPECT_EQ(r.update(kOpEnabled, kCst) & 0x0002, 0);
    r.requestEnable();
    EXPECT_EQ(r.update(kOpEnabled, kCst), 0x000F);         // the statusword is a cycle behind
    EXPECT_EQ(r.update(kSwitchOnDisabled, kCst), 0x0006);  // the answer to the disable: walk up again
    EXPECT_FALSE(r.unexpectedExit());
  }
  Cia402Supervisor s;
  s.requestEnable();
  s.update(kSwitchedOn, kCst);
  s.update(kOpEnabled, kCst);
  s.requestDisable();
  s.update(kOpEnabled, kCst);
  s.update(kSwitchOnDisabled, kCst);
  EXPECT_FALSE(s.unexpectedExit());
  s.requestEnable();
  s.update(kSwitchedOn, kCst);
  s.update(kOpEnabled, kCst);
  s.requestQuickStop();
  s.update(kOpEnabled, kCst);
  s.update(kQuickStopActive, kCst);
  EXPECT_FALSE(s.unexpectedExit());
}

TEST(Cia402Supervisor, FaultResetIsOneRisingEdgeNeverRepeated) {
  Cia402Supervisor s;
  s.requestEnable();
  s.update(kSwitchedOn, kCst);
  s.update(kOpEnabled, kCst);
  // Transition 13: fault reaction, then 14: fault.
  std::uint16_t cw = s.update(kFaultReaction, kCst);
  EXPECT_EQ(cw & 0x000F & 0x0002, 0);
  EXPECT_EQ(s.faultsSeen(), 1u);
  EXPECT_FALSE(s.enableRequested());
  cw = s.update(kFault, kCst);
  EXPECT_EQ(cw & 0x0080, 0);
  EXPECT_EQ(s.faultsSeen(), 1u);
  // No reset without a request, however long the fault lasts.
  for (int i = 0; i < 20; ++i) EXPECT_EQ(s.update(kFault, kCst) & 0x0080, 0);
  s.requestFaultReset();
  EXPECT_EQ(s.update(kFault, kCst) & 0x0080, 0x0080);  // the edge (bit 7 was clear in the cycle before)
  EXPECT_EQ(s.update(kFault, kCst) & 0x0080, 0);       // falls again
  for (int i = 0; i < 20; ++i) EXPECT_EQ(s.update(kFault, kCst) & 0x0080, 0) << i;  // fault persists: no retry
  s.requestFaultReset();  // the operator asks again
  EXPECT_EQ(s.update(kFault, kCst) & 0x0080, 0x0080);
  // Transition 15: the drive leaves fault; it stays disabled until asked.
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst) & 0x0082, 0);
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), s.controlword());
  EXPECT_EQ(s.controlword() & 0x0002, 0);
  s.requestEnable();
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst), 0x0006);
}

TEST(Cia402Supervisor, FaultResetOutsideFaultIsDroppedAndArmedThroughFaultReaction) {
  Cia402Supervisor s;
  s.requestFaultReset();
  EXPECT_EQ(s.update(kSwitchOnDisabled, kCst) & 0x0080, 0);  // nothing to reset: dropped
  EXPECT_EQ(s.update(kFault, kCst) & 0x0080, 0);             // a later fault does not inherit it
  Cia402Supervisor t;
  t.update(kFaultReaction, kCst);
  t.requestFaultReset();
  EXPECT_EQ(t.update(kFaultReaction, kCst) & 0x0080, 0);     // reaction still running: wait
  EXPECT_EQ(t.update(kFault, kCst) & 0x0080, 0x0080);        // then one edge
  EXPECT_EQ(t.update(kFault, kCst) & 0x0080, 0);
}

TEST(Cia402Supervisor, FaultWhileEnablingAndUnknownStatusKeepPowerOff) {
  Cia402Supervisor s;
  s.requestEnable();
  s.update(kSwitchOnDisabled, kCst);
  EXPECT_EQ(s.update(kFault, kCst) & 0x0002, 0);
  EXPECT_FALSE(s.enableRequested());
  Cia402Supervisor u;
  u.requestEnable();
  EXPECT_EQ(u.update(0x0041, kCst) & 0x0002, 0);  // unknown
  EXPECT_EQ(u.state(), DriveState::kUnknown);
}

DriveScaling scaling() {
  DriveScaling d;
  d.rated_torque = 0.32;  // 0x6076 = 320 mN.m
  d.rated_current = 3.0;  // 0x6075 = 3000 mA
  d.counts_per_rev = 10000;
  d.gear_ratio = 100;
  return d;
}

TEST(DriveUnits, HandComputedConversions) {
  const DriveUnits u(scaling());
  // 20 N.m at the yoke = 0.2 N.m at the motor = 625 per mille of 0.32 N.m.
  EXPECT_EQ(u.targetTorque(20.0), 625);
  EXPECT_EQ(u.targetTorque(-20.0), -625);
  EXPECT_EQ(u.targetTorque(0.02), 1);   // 0.625 per mille rounds to 1
  EXPECT_EQ(u.targetTorque(0.01), 0);   // 0.3125 per mille rounds to 0
  bool sat = false;
  EXPECT_EQ(u.targetTorque(1e6, &sat), 32767);
  EXPECT_TRUE(sat);
  EXPECT_EQ(u.targetTorque(std::numeric_limits<double>::quiet_NaN(), &sat), 0);
  EXPECT_TRUE(sat);
  EXPECT_DOUBLE_EQ(u.torqueFromDrive(625), 20.0);
  EXPECT_DOUBLE_EQ(u.currentFromDrive(500), 1.5);
  EXPECT_DOUBLE_EQ(u.positionFromDrive(250000), M_PI / 2);  // 25 motor turns = a quarter yoke turn
  EXPECT_DOUBLE_EQ(u.positionFromDrive(-250000), -M_PI / 2);
  EXPECT_DOUBLE_EQ(u.velocityFromDrive(10000), 2 * M_PI / 100);  // 1 motor turn/s
  EXPECT_EQ(u.maxTorque(25.0), 781);  // 781.25 rounded down
  EXPECT_EQ(u.maxCurrent(2.0), 666);  // 666.7 rounded down
  EXPECT_EQ(u.maxTorque(32.0), 1000);
  DriveScaling v = scaling();
  v.velocity_per_count = 0.1;  // 0x606C in units of 0.1 counts/s
  EXPECT_DOUBLE_EQ(DriveUnits(v).velocityFromDrive(100000), 2 * M_PI / 100);
}

TEST(DriveUnits, RejectsBadScalingNamingTheField) {
  DriveScaling d = scaling();
  d.rated_torque = 0.0;
  try {
    DriveUnits u(d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rated_torque = 0"), std::string::npos) << e.what();
  }
  d = scaling();
  d.gear_ratio = std::nan("");
  EXPECT_THROW(DriveUnits{d}, std::invalid_argument);
  d = scaling();
  d.counts_per_rev = -1;
  EXPECT_THROW(DriveUnits{d}, std::invalid_argument);
  const DriveUnits u(scaling());
  EXPECT_THROW(u.maxTorque(0.0), std::invalid_argument);
  EXPECT_THROW(u.maxTorque(5000.0), std::invalid_argument);  // > 65535 per mille
  // Issue 18: a limit that rounds down to 0 per mille is refused (1 per mille at the yoke = n * rated / 1000).
  const double one_pm = u.scaling().gear_ratio * u.scaling().rated_torque / 1000.0;
  EXPECT_EQ(u.maxTorque(one_pm * 1.01), 1);
  try {
    u.maxTorque(one_pm * 0.99);
    ADD_FAILURE() << "a 0x6072 of 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rounds down to 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(u.maxCurrent(u.scaling().rated_current / 1000.0 * 0.5), std::invalid_argument);
}

AnalogInputConfig torqueSensor() {
  AnalogInputConfig c;
  c.name = "torque_sensor";
  c.sub_index = 1;
  c.gain = 0.002;  // N.m per count
  c.offset = -0.1;
  c.min = -40.0;
  c.max = 40.0;
  return c;
}

TEST(Cia401, ScalesChecksRangeAndTares) {
  AnalogInput in(torqueSensor());
  AnalogReading r = in.convert(5000);
  EXPECT_DOUBLE_EQ(r.value, 9.9);
  EXPECT_TRUE(r.in_range);
  r = in.convert(-19950);  // -39.9 - 0.1 = -40.0: on the edge, valid
  EXPECT_NEAR(r.value, -40.0, 1e-12);
  EXPECT_TRUE(r.in_range);
  EXPECT_FALSE(in.convert(25000).in_range);   // 49.9 N.m
  EXPECT_FALSE(in.convert(INT16_MAX).in_range);  // converter end stops = over/under-range
  EXPECT_FALSE(in.convert(INT16_MIN).in_range);
  ASSERT_TRUE(in.tare(50));  // reads 0.0 now
  EXPECT_NEAR(in.convert(50).value, 0.0, 1e-12);
  EXPECT_NEAR(in.convert(5050).value, 10.0, 1e-12);
  EXPECT_FALSE(in.tare(30000));  // refused: out of range, tare kept
  EXPECT_NEAR(in.tareValue(), 0.0, 1e-12);
  in.clearTare();
  EXPECT_DOUBLE_EQ(in.convert(5000).value, 9.9);
  AnalogInputConfig pot;
  pot.name = "potentiometer";
  pot.sub_index = 2;
  pot.gain = 1e-4;  // rad per count
  pot.min = -1.7;
  pot.max = 1.7;
  AnalogInput p(pot);
  EXPECT_DOUBLE_EQ(p.convert(15708).value, 1.5708);
  EXPECT_FALSE(p.convert(18000).in_range);
}

TEST(Cia401, RejectsBadCalibration) {
  AnalogInputConfig c = torqueSensor();
  c.gain = 0.0;
  try {
    AnalogInput in(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("analog input 'torque_sensor' gain = 0"), std::string::npos) << e.what();
  }
  c = torqueSensor();
  c.min = 40.0;
  EXPECT_THROW(AnalogInput{c}, std::invalid_argument);
  c = torqueSensor();
  c.sub_index = 0;
  EXPECT_THROW(AnalogInput{c}, std::invalid_argument);
  c = torqueSensor();
  c.offset = std::numeric_limits<double>::infinity();
  EXPECT_THROW(AnalogInput{c}, std::invalid_argument);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
