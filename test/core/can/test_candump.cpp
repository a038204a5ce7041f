// candump notation: formatting and parsing against lines written as can-utils prints them, round trips,
// rejection of malformed text, and the scripted fake bus's ordering rules.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/error_frame.h"
#include "active_yoke/core/can/scripted_bus.h"

namespace active_yoke {
namespace can {
namespace {

TEST(Candump, FormatsAsCandumpDoes) {
  EXPECT_EQ(toCandump(makeFrame(0x181, {0x0A, 0x00, 0xF4, 0x01, 0x00, 0x00})), "181#0A00F4010000");
  EXPECT_EQ(toCandump(makeFrame(0x080, {})), "080#");
  EXPECT_EQ(toCandump(makeFrame(0x7FF, {0xFF})), "7FF#FF");
  CanFrame ext = makeFrame(0, {0x11, 0x22});
  ext.can_id = 0x1ABCDEF0 | CAN_EFF_FLAG;
  EXPECT_EQ(toCandump(ext), "1ABCDEF0#1122");
  CanFrame rtr = makeFrame(0x701, {});
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_EQ(toCandump(rtr), "701#R");
  rtr.len = 1;
  EXPECT_EQ(toCandump(rtr), "701#R1");
  EXPECT_EQ(toCandump(makeErrorFrame(CAN_ERR_BUSOFF)), "20000040#0000000000000000");
  EXPECT_EQ(toCandump(makeErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)), "20000004#0020000000000000");
}

TEST(Candump, FormatsLogLines) {
  char buf[kCandumpLogChars + 16];
  const CanFrame f = makeFrame(0x181, {0x0A, 0x00, 0xF4, 0x01, 0x00, 0x00});
  const std::size_t n = formatCandumpLog(f, 1765000000000123LL, "can0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(1765000000.000123) can0 181#0A00F4010000");
  EXPECT_EQ(n, std::string(buf).size());
  EXPECT_EQ(formatCandumpLog(f, 1765000000000123LL, "can0", buf, 10), 0u);  // too small: refused, empty
  EXPECT_STREQ(buf, "");
  char small[4];
  EXPECT_EQ(formatCandumpFrame(f, small, sizeof small), 0u);
}

TEST(Candump, ParsesCompactFrames) {
  // SDO expedited download of 0x6060:00 = 10 (cyclic synchronous torque): cs, index LE, sub-index, value.
  CanFrame f = candumpFrame("601#2F6060000A000000");
  EXPECT_EQ(f.can_id, 0x601u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x2F);
  EXPECT_EQ(f.data[1], 0x60);
  EXPECT_EQ(f.data[2], 0x60);
  EXPECT_EQ(f.data[3], 0x00);
  EXPECT_EQ(f.data[4], 0x0A);
  EXPECT_EQ(f.data[7], 0x00);
  f = candumpFrame("080#");
  EXPECT_EQ(f.can_id, 0x080u);
  EXPECT_EQ(f.len, 0);
}

TEST(Candump, ParsesExtendedRemoteErrorAndDottedFrames) {
  CanFrame f = candumpFrame("1ABCDEF0#1122");
  EXPECT_EQ(f.can_id, 0x1ABCDEF0u | CAN_EFF_FLAG);
  EXPECT_EQ(f.len, 2);
  f = candumpFrame("701#R");
  EXPECT_TRUE(isRemote(f));
  EXPECT_EQ(f.len, 0);
  f = candumpFrame("701#r1");
  EXPECT_EQ(f.len, 1);
  f = candumpFrame("20000040#0000000000000000");
  EXPECT_TRUE(isErrorFrame(f));
  EXPECT_FALSE(isExtended(f));
  CanErrorInfo e;
  ASSERT_TRUE(decodeErrorFrame(f, e));
  EXPECT_TRUE(e.bus_off);
  f = candumpFrame("181#0a.00.f4.01");
  EXPECT_EQ(f.len, 4);
  EXPECT_EQ(f.data[2], 0xF4);
}

TEST(Candump, RejectsMalformedTextSayingWhy) {
  CanFrame f;
  std::string error;
  EXPECT_FALSE(parseCandumpFrame("601", f, &error));
  EXPECT_NE(error.find("no '#'"), std::string::npos) << error;
  EXPECT_FALSE(parseCandumpFrame("0#8201", f, &error));
  EXPECT_NE(error.find("3 or 8 hex digits"), std::string::npos) << error;
  EXPECT_FALSE(parseCandumpFrame("60G#00", f, &error));
  EXPECT_FALSE(parseCandumpFrame("800#00", f, &error));
  EXPECT_NE(error.find("7FF"), std::string::npos) << error;
  EXPECT_FALSE(parseCandumpFrame("601#0", f, &error));
  EXPECT_FALSE(parseCandumpFrame("601#001122334455667788", f, &error));
  EXPECT_NE(error.find("more than 8"), std::string::npos) << error;
  EXPECT_FALSE(parseCandumpFrame("601#R9", f, &error));
  EXPECT_FALSE(parseCandumpFrame("601#zz", f, &error));
  EXPECT_THROW(candumpFrame("nonsense"), std::invalid_argument);
}

TEST(Candump, RoundTripsEveryKindOfFrame) {
  const char* lines[] = {"000#8201", "080#", "181#0A00F4010000", "601#2F60600A00000000", "7FF#FFFFFFFFFFFFFFFF",
                         "12345678#DEADBEEF", "701#R", "701#R8", "200000A4#0010000000000000"};
  for (const char* l : lines) EXPECT_EQ(toCandump(candumpFrame(l)), l);
}

TEST(Candump, ParsesLogLines) {
  CandumpRecord r;
  std::string error;
  ASSERT_TRUE(parseCandumpLog("(1765000000.000123) can0 181#0A00F4010000", r, &error)) << error;
  EXPECT_EQ(r.timestamp_us, 1765000000000123LL);
  EXPECT_EQ(r.iface, "can0");
  EXPECT_EQ(r.frame.can_id, 0x181u);
  EXPECT_EQ(r.frame.len, 6);
  ASSERT_TRUE(parseCandumpLog("(0000000001.500000) vcan1 080# R\n", r, &error)) << error;
  EXPECT_EQ(r.timestamp_us, 1500000);
  EXPECT_EQ(r.iface, "vcan1");
  EXPECT_FALSE(parseCandumpLog("1765000000.000123 can0 181#00", r, &error));
  EXPECT_FALSE(parseCandumpLog("(1765000000.00012) can0 181#00", r, &error));
  EXPECT_NE(error.find("6 digits"), std::string::npos) << error;
  EXPECT_FALSE(parseCandumpLog("(1765000000.000123) can0", r, &error));
  EXPECT_FALSE(parseCandumpLog("(1765000000.000123) can0 181#00 junk", r, &error));
  // Format then parse gives the same record.
  char buf[kCandumpLogChars + 8];
  const CanFrame f = candumpFrame("58A#4B17100064000000");
  formatCandumpLog(f, 42000007, "unix0", buf, sizeof buf);
  ASSERT_TRUE(parseCandumpLog(buf, r, &error)) << error;
  EXPECT_EQ(r.timestamp_us, 42000007);
  EXPECT_TRUE(sameFrame(r.frame, f));
}

TEST(ScriptedBus, RunsExpectationsAndInjectionsInOrder) {
  ScriptedBus bus({"> 601#4000100000000000", "< 581#4300100092010600", "< 701#05", "> 080#"});
  CanFrame f;
  EXPECT_FALSE(bus.receive(f));  // the script waits for a TX first
  EXPECT_TRUE(bus.send(candumpFrame("601#4000100000000000")));
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(toCandump(f), "581#4300100092010600");
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(toCandump(f), "701#05");
  EXPECT_FALSE(bus.receive(f));
  EXPECT_FALSE(bus.done());
  EXPECT_TRUE(bus.send(candumpFrame("080#")));
  EXPECT_TRUE(bus.done());
  EXPECT_TRUE(bus.report().empty()) << bus.report();
}

TEST(ScriptedBus, RecordsEveryDeviation) {
  ScriptedBus bus({"> 601#4000100000000000", "< 581#4300100092010600"});
  EXPECT_FALSE(bus.send(candumpFrame("601#4001100000000000")));  // wrong frame
  EXPECT_TRUE(bus.send(candumpFrame("601#4000100000000000")));
  EXPECT_FALSE(bus.send(candumpFrame("080#")));  // sent while an injection is due
  CanFrame f;
  EXPECT_TRUE(bus.receive(f));
  EXPECT_FALSE(bus.send(candumpFrame("080#")));  // after the end
  ASSERT_EQ(bus.failures().size(), 3u);
  EXPECT_NE(bus.failures()[0].find("expected TX 601#4000100000000000, got 601#4001100000000000"), std::string::npos)
      << bus.failures()[0];
  EXPECT_NE(bus.failures()[1].find("waits to inject"), std::string::npos) << bus.failures()[1];
  EXPECT_NE(bus.failures()[2].find("after the end"), std::string::npos) << bus.failures()[2];
  EXPECT_EQ(bus.sent().size(), 4u);
  EXPECT_THROW(ScriptedBus({"601#00"}), std::invalid_argument);
  EXPECT_THROW(ScriptedBus({"> 601#0"}), std::invalid_argument);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
