// CiA 301 pieces other than SDO: COB-IDs, NMT commands, heartbeat producer/consumer with boot-up detection
// and the 3-period default deadline, SYNC with and without counter, EMCY decoding to text.
#include <gtest/gtest.h>

#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/emcy.h"
#include "active_yoke/core/can/heartbeat.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/scripted_bus.h"

namespace active_yoke {
namespace can {
namespace {

TEST(CobId, PredefinedConnectionSet) {
  EXPECT_EQ(tpdoCobId(1, 1), 0x181u);
  EXPECT_EQ(tpdoCobId(2, 1), 0x281u);
  EXPECT_EQ(tpdoCobId(4, 0x7F), 0x4FFu);
  EXPECT_EQ(rpdoCobId(1, 1), 0x201u);
  EXPECT_EQ(rpdoCobId(4, 2), 0x502u);
  EXPECT_EQ(sdoRequestCobId(10), 0x60Au);
  EXPECT_EQ(sdoResponseCobId(10), 0x58Au);
  EXPECT_EQ(heartbeatCobId(5), 0x705u);
  EXPECT_EQ(emcyCobId(1), 0x081u);
  EXPECT_EQ(functionCode(0x58A), 0x580u);
  EXPECT_EQ(nodeIdOf(0x58A), 10u);
  EXPECT_FALSE(validNodeId(0));
  EXPECT_TRUE(validNodeId(127));
  EXPECT_FALSE(validNodeId(128));
}

TEST(CobId, ServiceOfEachRange) {
  EXPECT_EQ(cobService(0x000), CobService::kNmt);
  EXPECT_EQ(cobService(0x080), CobService::kSync);
  EXPECT_EQ(cobService(0x081), CobService::kEmcy);
  EXPECT_EQ(cobService(0x0FF), CobService::kEmcy);
  EXPECT_EQ(cobService(0x100), CobService::kTime);
  EXPECT_EQ(cobService(0x181), CobService::kTpdo);
  EXPECT_EQ(cobService(0x4FF), CobService::kTpdo);
  EXPECT_EQ(cobService(0x201), CobService::kRpdo);
  EXPECT_EQ(cobService(0x57F), CobService::kRpdo);
  EXPECT_EQ(cobService(0x58A), CobService::kSdoResponse);
  EXPECT_EQ(cobService(0x60A), CobService::kSdoRequest);
  EXPECT_EQ(cobService(0x701), CobService::kHeartbeat);
  EXPECT_EQ(cobService(0x7E5), CobService::kLss);
  EXPECT_EQ(cobService(0x180), CobService::kOther);  // node 0
  EXPECT_EQ(cobService(0x680), CobService::kOther);
  EXPECT_EQ(cobService(0x7F0), CobService::kOther);
  EXPECT_EQ(cobService(0x800), CobService::kOther);
}

TEST(Nmt, CommandFrames) {
  EXPECT_EQ(toCandump(nmtFrame(NmtCommand::kStart, 1)), "000#0101");
  EXPECT_EQ(toCandump(nmtFrame(NmtCommand::kStop, 2)), "000#0202");
  EXPECT_EQ(toCandump(nmtFrame(NmtCommand::kEnterPreOperational, 0)), "000#8000");
  EXPECT_EQ(toCandump(nmtFrame(NmtCommand::kResetNode, 1)), "000#8101");
  EXPECT_EQ(toCandump(nmtFrame(NmtCommand::kResetCommunication, 1)), "000#8201");
}

TEST(Nmt, HeartbeatDecoding) {
  std::uint8_t node = 0;
  NmtState state = NmtState::kUnknown;
  ASSERT_TRUE(decodeHeartbeat(candumpFrame("701#00"), node, state));
  EXPECT_EQ(node, 1);
  EXPECT_EQ(state, NmtState::kBootUp);
  ASSERT_TRUE(decodeHeartbeat(candumpFrame("70A#85"), node, state));  // toggle bit masked
  EXPECT_EQ(node, 10);
  EXPECT_EQ(state, NmtState::kOperational);
  ASSERT_TRUE(decodeHeartbeat(candumpFrame("77F#7F"), node, state));
  EXPECT_EQ(state, NmtState::kPreOperational);
  EXPECT_STREQ(nmtStateName(state), "pre-operational");
  ASSERT_TRUE(decodeHeartbeat(candumpFrame("701#33"), node, state));
  EXPECT_EQ(state, NmtState::kUnknown);
  EXPECT_FALSE(decodeHeartbeat(candumpFrame("701#0500"), node, state));  // DLC 2
  EXPECT_FALSE(decodeHeartbeat(candumpFrame("700#05"), node, state));    // node 0
  EXPECT_FALSE(decodeHeartbeat(candumpFrame("701#R1"), node, state));    // guarding RTR
  EXPECT_FALSE(decodeHeartbeat(candumpFrame("181#05"), node, state));
  EXPECT_EQ(toCandump(heartbeatFrame(0x7F, NmtState::kOperational)), "77F#05");
}

TEST(Sync, WithoutAndWithCounter) {
  SyncProducer plain;
  EXPECT_EQ(toCandump(plain.next()), "080#");
  SyncProducer counted(3);
  EXPECT_EQ(toCandump(counted.next()), "080#01");
  EXPECT_EQ(toCandump(counted.next()), "080#02");
  EXPECT_EQ(toCandump(counted.next()), "080#03");
  EXPECT_EQ(toCandump(counted.next()), "080#01");
  EXPECT_EQ(counted.produced(), 4u);
  EXPECT_THROW(SyncProducer(1), std::invalid_argument);
  EXPECT_THROW(SyncProducer(241), std::invalid_argument);
}

TEST(HeartbeatProducer, SendsOnScheduleWithoutBursts) {
  ScriptedBus bus({"> 77F#05", "> 77F#05", "> 77F#7F", "> 77F#05"});
  HeartbeatProducer hb(0x7F, 0.1);
  EXPECT_TRUE(hb.poll(0.0, NmtState::kOperational, bus));
  EXPECT_FALSE(hb.poll(0.05, NmtState::kOperational, bus));
  EXPECT_FALSE(hb.poll(0.0999, NmtState::kOperational, bus));
  EXPECT_TRUE(hb.poll(0.1, NmtState::kOperational, bus));
  EXPECT_TRUE(hb.poll(0.21, NmtState::kPreOperational, bus));  // due at 0.2, schedule kept: next 0.3
  EXPECT_FALSE(hb.poll(0.29, NmtState::kOperational, bus));
  EXPECT_TRUE(hb.poll(0.95, NmtState::kOperational, bus));  // very late: one frame, not six
  EXPECT_FALSE(hb.poll(1.0, NmtState::kOperational, bus));
  EXPECT_TRUE(bus.done()) << bus.report();
  EXPECT_THROW(HeartbeatProducer(0, 0.1), std::invalid_argument);
  EXPECT_THROW(HeartbeatProducer(1, 0.0), std::invalid_argument);
}

TEST(HeartbeatConsumer, DeadlineIsThreeProducerPeriodsByDefault) {
  HeartbeatConsumer c(1, 0.1);
  EXPECT_DOUBLE_EQ(c.deadlineS(), 0.3);
  EXPECT_EQ(c.poll(0.0), HeartbeatStatus::kNotSeen);
  EXPECT_EQ(c.poll(5.0), HeartbeatStatus::kNotSeen);  // never seen is not "lost": start-up waits for boot-up
  EXPECT_TRUE(c.onFrame(candumpFrame("701#05"), 1.0));
  EXPECT_EQ(c.lastState(), NmtState::kOperational);
  EXPECT_EQ(c.poll(1.3), HeartbeatStatus::kAlive);
  EXPECT_EQ(c.poll(1.3001), HeartbeatStatus::kLost);
  EXPECT_EQ(c.lostEvents(), 1u);
  EXPECT_EQ(c.poll(2.0), HeartbeatStatus::kLost);
  EXPECT_EQ(c.lostEvents(), 1u);
  EXPECT_TRUE(c.onFrame(candumpFrame("701#05"), 2.1));  // back: alive, the event stays counted
  EXPECT_EQ(c.poll(2.2), HeartbeatStatus::kAlive);
  EXPECT_EQ(c.lostEvents(), 1u);
  EXPECT_STREQ(heartbeatStatusName(HeartbeatStatus::kLost), "lost");
}

TEST(HeartbeatConsumer, ConfiguredDeadlineBootUpAndMalformed) {
  HeartbeatConsumer c(2, 0.1, 0.15);
  EXPECT_DOUBLE_EQ(c.deadlineS(), 0.15);
  EXPECT_FALSE(c.onFrame(candumpFrame("701#05"), 0.0));  // another node
  EXPECT_TRUE(c.onFrame(candumpFrame("702#00"), 0.0));   // boot-up
  EXPECT_EQ(c.lastState(), NmtState::kBootUp);
  EXPECT_EQ(c.bootUps(), 1u);
  EXPECT_TRUE(c.takeBootUp());
  EXPECT_FALSE(c.takeBootUp());
  EXPECT_TRUE(c.onFrame(candumpFrame("702#7F"), 0.1));
  EXPECT_FALSE(c.onFrame(candumpFrame("702#"), 0.2));  // malformed: no refresh
  EXPECT_EQ(c.malformed(), 1u);
  EXPECT_EQ(c.poll(0.26), HeartbeatStatus::kLost);
  EXPECT_TRUE(c.onFrame(candumpFrame("702#00"), 0.3));  // the node rebooted
  EXPECT_TRUE(c.takeBootUp());
  EXPECT_EQ(c.bootUps(), 2u);
  EXPECT_THROW(HeartbeatConsumer(2, 0.0), std::invalid_argument);
  EXPECT_THROW(HeartbeatConsumer(2, 0.1, -1.0), std::invalid_argument);
}

TEST(Emcy, DecodesCodeRegisterAndVendorBytes) {
  EmcyMessage m;
  ASSERT_TRUE(decodeEmcy(candumpFrame("081#1023030102030405"), m));
  EXPECT_EQ(m.node_id, 1);
  EXPECT_EQ(m.error_code, 0x2310);
  EXPECT_EQ(m.error_register, 0x03);
  EXPECT_EQ(m.vendor[0], 0x01);
  EXPECT_EQ(m.vendor[4], 0x05);
  EXPECT_FALSE(m.isErrorReset());
  char buf[200];
  EXPECT_STREQ(describeEmcy(m, buf, sizeof buf),
               "node 1 EMCY 0x2310 (continuous over-current) register 0x03 [generic, current] vendor 01 02 03 04 05");
  EXPECT_EQ(toCandump(emcyFrame(m)), "081#1023030102030405");
  ASSERT_TRUE(decodeEmcy(candumpFrame("08A#0000000000000000"), m));
  EXPECT_TRUE(m.isErrorReset());
  EXPECT_EQ(m.node_id, 10);
  EXPECT_FALSE(decodeEmcy(candumpFrame("081#102303"), m));  // DLC 3
  EXPECT_FALSE(decodeEmcy(candumpFrame("080#"), m));        // SYNC
  EXPECT_FALSE(decodeEmcy(candumpFrame("181#1023030102030405"), m));
}

TEST(Emcy, CodeTextsFromExactToClass) {
  EXPECT_STREQ(emcyCodeText(0x0000), "error reset or no error");
  EXPECT_STREQ(emcyCodeText(0x8130), "life guard or heartbeat error");
  EXPECT_STREQ(emcyCodeText(0x8140), "recovered from bus-off");
  EXPECT_STREQ(emcyCodeText(0x8250), "RPDO timeout");
  EXPECT_STREQ(emcyCodeText(0x3210), "DC link over-voltage");
  EXPECT_STREQ(emcyCodeText(0x2345), "current, device output side");
  EXPECT_STREQ(emcyCodeText(0x4201), "device temperature");
  EXPECT_STREQ(emcyCodeText(0x5123), "device hardware");
  EXPECT_STREQ(emcyCodeText(0xFF42), "device-specific");
  EXPECT_STREQ(emcyCodeText(0x9001), "external error");
  EXPECT_STREQ(emcyCodeText(0x0042), "unknown");
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
