// SDO client against scripted traffic in candump notation: expedited and segmented upload and download,
// every abort path (server abort at each stage, client aborts on protocol errors), timeouts, a full TX queue,
// and late answers to an aborted request. Frames are written out by hand from CiA 301 sec. 7.2.4.3.
#include <gtest/gtest.h>

#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/scripted_bus.h"
#include "active_yoke/core/can/sdo_client.h"

namespace active_yoke {
namespace can {
namespace {

// Delivers every injection the script has ready to the client.
void pump(ScriptedBus& bus, SdoClient& sdo, double now_s) {
  CanFrame f;
  while (bus.receive(f)) sdo.onFrame(f, now_s, bus);
}

std::string text(const SdoClient& sdo) {
  char buf[256];
  return sdo.describe(buf, sizeof buf);
}

TEST(SdoAbort, TextsAreCiA301) {
  EXPECT_STREQ(sdoAbortText(0x06020000), "object does not exist in the object dictionary");
  EXPECT_STREQ(sdoAbortText(0x05040000), "SDO protocol timed out");
  EXPECT_STREQ(sdoAbortText(0x06090011), "sub-index does not exist");
  EXPECT_STREQ(sdoAbortText(0x08000022),
               "data cannot be transferred or stored to the application because of the present device state");
  EXPECT_STREQ(sdoAbortText(0x12345678), "unknown abort code");
}

TEST(SdoClient, RejectsBadConfiguration) {
  EXPECT_THROW(SdoClient(0, 0.05), std::invalid_argument);
  EXPECT_THROW(SdoClient(128, 0.05), std::invalid_argument);
  EXPECT_THROW(SdoClient(1, 0.0), std::invalid_argument);
  try {
    SdoClient(1, -1.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SDO timeout = -1"), std::string::npos) << e.what();
  }
}

TEST(SdoClient, ExpeditedDownloadOfModesOfOperation) {
  // 0x6060:00 = 10 (cyclic synchronous torque), 1 byte: cs 0x2F.
  ScriptedBus bus({"> 601#2F6060000A000000", "< 581#6060600000000000"});
  SdoClient sdo(1, 0.05);
  ASSERT_TRUE(sdo.startDownloadValue(0x6060, 0, 10, 1, 0.0, bus));
  EXPECT_TRUE(sdo.busy());
  EXPECT_FALSE(sdo.startUpload(0x6061, 0, 0.0, bus));  // one request at a time
  pump(bus, sdo, 0.001);
  EXPECT_EQ(sdo.state(), SdoState::kDone);
  EXPECT_TRUE(bus.done()) << bus.report();
  EXPECT_EQ(text(sdo), "node 1 write 0x6060:00: done (1 byte)");
}

TEST(SdoClient, ExpeditedDownloadsOfEverySize) {
  // 0x1017 = 100 ms (U16, cs 0x2B, the ros_canopen trace); 0x1016:01 = node 0x7F, 300 ms (U32, cs 0x23).
  ScriptedBus bus({"> 601#2B17100064000000", "< 581#6017100000000000", "> 601#231610012C017F00",
                   "< 581#6016100100000000", "> 601#27001801AABBCC00", "< 581#6000180100000000"});
  SdoClient sdo(1, 0.05);
  ASSERT_TRUE(sdo.startDownloadValue(0x1017, 0, 100, 2, 0.0, bus));
  pump(bus, sdo, 0.0);
  ASSERT_EQ(sdo.state(), SdoState::kDone);
  ASSERT_TRUE(sdo.startDownloadValue(0x1016, 1, (0x7Fu << 16) | 300u, 4, 0.0, bus));
  pump(bus, sdo, 0.0);
  ASSERT_EQ(sdo.state(), SdoState::kDone);
  const std::uint8_t three[3] = {0xAA, 0xBB, 0xCC};
  ASSERT_TRUE(sdo.startDownload(0x1800, 1, three, 3, 0.0, bus));
  pump(bus, sdo, 0.0);
  EXPECT_EQ(sdo.state(), SdoState::kDone);
  EXPECT_TRUE(bus.done()) << bus.report();
  EXPECT_FALSE(sdo.startDownloadValue(0x1017, 0, 1, 3, 0.0, bus));  // only 1, 2, 4
}

TEST(SdoClient, ExpeditedUploadsWithAndWithoutSize) {
  // 0x1000 device type = 0x00060192 (CiA 402 drive), the ros2_canopen #356 trace; 0x1017 = 100 (2 bytes);
  // 0x6061 = 10 (1 byte); 0x2000 with size not indicated (cs 0x42): 4 bytes.
  ScriptedBus bus({"> 60A#4000100000000000", "< 58A#4300100092010600", "> 60A#4017100000000000",
                   "< 58A#4B17100064000000", "> 60A#4061600000000000", "< 58A#4F6160000A000000",
                   "> 60A#4000200000000000", "< 58A#4200200001020304"});
  SdoClient sdo(10, 0.05);
  ASSERT_TRUE(sdo.startUpload(0x1000, 0, 0.0, bus));
  pump(bus, sdo, 0.0);
  ASSERT_EQ(sdo.state(), SdoState::kDone);
  EXPECT_EQ(sdo.size(), 4u);
  EXPECT_EQ(sdo.valueU32(), 0x00060192u);
  EXPECT_EQ(sdo.valueU32() & 0xFFFF, 402u);
  ASSERT_TRUE(sdo.startUpload(0x1017, 0, 0.0, bus));
  pump(bus, sdo, 0.0);
  EXPECT_EQ(sdo.size(), 2u);
  EXPECT_EQ(sdo.valueU32(), 100u);
  ASSERT_TRUE(sdo.startUpload(0x6061, 0, 0.0, bus));
  pump(bus, sdo, 0.0);
  EXPECT_EQ(sdo.size(), 1u);
  EXPECT_EQ(sdo.valueU32(), 10u);
  EXPECT_EQ(text(sdo), "node 10 read 0x6061:00: done (1 byte)");
  ASSERT_TRUE(sdo.startUpload(0x2000, 0, 0.0, bus));
  pump(bus, sdo, 0.0);
  EXPECT_EQ(sdo.size(), 4u);
  EXPECT_EQ(sdo.valueU32(), 0x04030201u);
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoClient, SegmentedUploadOfDeviceName) {
  // 0x1008 = "ACTIVE-YOKE-DRV" (15 bytes): initiate response 0x41 (segmented, size 15 in bytes 4-7), then
  // segments with alternating toggle: 0x00 (t0, 7 bytes), 0x10 (t1, 7 bytes), 0x0D (t0, 6 unused, last).
  ScriptedBus bus({"> 601#4008100000000000", "< 581#410810000F000000", "> 601#6000000000000000",
                   "< 581#004143544956452D", "> 601#7000000000000000", "< 581#10594F4B452D4452",
                   "> 601#6000000000000000", "< 581#0D56000000000000"});
  SdoClient sdo(1, 0.05);
  ASSERT_TRUE(sdo.startUpload(0x1008, 0, 0.0, bus));
  pump(bus, sdo, 0.0);
  EXPECT_TRUE(bus.done()) << bus.report();
  ASSERT_EQ(sdo.state(), SdoState::kDone) << text(sdo);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(sdo.data()), sdo.size()), "ACTIVE-YOKE-DRV");
}

TEST(SdoClient, SegmentedUploadWithoutIndicatedSize) {
  // Initiate response 0x40 (segmented, size not indicated); one last segment with 3 bytes (cs 0x09).
  ScriptedBus bus({"> 601#4008100000000000", "< 581#4008100000000000", "> 601#6000000000000000",
                   "< 581#0944525600000000"});
  SdoClient sdo(1, 0.05);
  ASSERT_TRUE(sdo.startUpload(0x1008, 0, 0.0, bus));
  pump(bus, sdo, 0.0);
  ASSERT_EQ(sdo.state(), SdoState::kDone) << text(sdo);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(sdo.data()), sdo.size()), "DRV");
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoClient, SegmentedDownload) {
  // 0x2001:00 = "0123456789" (10 bytes): initiate 0x21 with size 10; segment t0 with 7 bytes (cs 0x00),
  // segment t1 with 3 bytes, last (cs 0x10 | 4 << 1 | 1 = 0x19); responses 0x20 / 0x30 echo the toggle.
  ScriptedBus bus({"> 601#210120000A000000", "< 581#6001200000000000", "> 601#0030313233343536",
                   "< 581#2000000000000000", "> 601#1937383900000000", "< 581#3000000000000000"});
  SdoClient sdo(1, 0.05);
  const std::string value = "0123456789";
  ASSERT_TRUE(sdo.startDownload(0x2001, 0, reinterpret_cast<const std::uint8_t*>(value.data()), value.size(), 0.0,
                                bus));
  pump(bus, sdo, 0.0);
  EXPECT_EQ(sdo.state(), SdoState::kDone) << text(sdo);
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoClient, ServerAbortsAtEachStage) {
  {  // upload initiate: object does not exist
    ScriptedBus bus({"> 601#4000300000000000", "< 581#8000300000000206"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x3000, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.state(), SdoState::kAborted);
    EXPECT_TRUE(sdo.abortedByServer());
    EXPECT_EQ(sdo.abortCode(), 0x06020000u);
    EXPECT_EQ(text(sdo),
              "node 1 read 0x3000:00: aborted by the server: 0x06020000 object does not exist in the object dictionary");
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // download initiate: write to a read-only object
    ScriptedBus bus({"> 601#2300100001000000", "< 581#8000100002000106"});
    SdoClient sdo(1, 0.05);
    sdo.startDownloadValue(0x1000, 0, 1, 4, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x06010002u);
    EXPECT_NE(text(sdo).find("attempt to write a read only object"), std::string::npos) << text(sdo);
  }
  {  // during a segmented upload: general error
    ScriptedBus bus({"> 601#4008100000000000", "< 581#410810000F000000", "> 601#6000000000000000",
                     "< 581#8008100000000008"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1008, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.state(), SdoState::kAborted);
    EXPECT_EQ(sdo.abortCode(), 0x08000000u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // during a segmented download: value too high
    ScriptedBus bus({"> 601#210120000A000000", "< 581#6001200000000000", "> 601#0030313233343536",
                     "< 581#8001200031000906"});
    SdoClient sdo(1, 0.05);
    const std::uint8_t v[10] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9'};
    sdo.startDownload(0x2001, 0, v, 10, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x06090031u);
    EXPECT_NE(text(sdo).find("value of parameter written too high"), std::string::npos) << text(sdo);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // device state: the drive refuses 0x6060 while enabled
    ScriptedBus bus({"> 601#2F6060000A000000", "< 581#8060600022000008"});
    SdoClient sdo(1, 0.05);
    sdo.startDownloadValue(0x6060, 0, 10, 1, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x08000022u);
  }
}

TEST(SdoClient, ClientAbortsOnProtocolErrors) {
  {  // toggle bit not alternated: the second segment repeats toggle 0
    ScriptedBus bus({"> 601#4008100000000000", "< 581#410810000F000000", "> 601#6000000000000000",
                     "< 581#004143544956452D", "> 601#7000000000000000", "< 581#00594F4B452D4452",
                     "> 601#8008100000000305"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1008, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.state(), SdoState::kAborted);
    EXPECT_FALSE(sdo.abortedByServer());
    EXPECT_EQ(sdo.abortCode(), 0x05030000u);
    EXPECT_NE(text(sdo).find("aborted by the client: 0x05030000 toggle bit not alternated"), std::string::npos)
        << text(sdo);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // invalid command specifier: a download response (0x60) to an upload request
    ScriptedBus bus({"> 601#4000100000000000", "< 581#6000100000000000", "> 601#8000100001000405"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1000, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x05040001u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // invalid command specifier in a segmented download: an upload segment answer
    ScriptedBus bus({"> 601#210120000A000000", "< 581#6001200000000000", "> 601#0030313233343536",
                     "< 581#0000000000000000", "> 601#8001200001000405"});
    SdoClient sdo(1, 0.05);
    const std::uint8_t v[10] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9'};
    sdo.startDownload(0x2001, 0, v, 10, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x05040001u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // toggle error in a segmented download response
    ScriptedBus bus({"> 601#210120000A000000", "< 581#6001200000000000", "> 601#0030313233343536",
                     "< 581#3000000000000000", "> 601#8001200000000305"});
    SdoClient sdo(1, 0.05);
    const std::uint8_t v[10] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9'};
    sdo.startDownload(0x2001, 0, v, 10, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x05030000u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // out of memory: 4096 bytes announced, more than kMaxBytes
    ScriptedBus bus({"> 601#4008100000000000", "< 581#4108100000100000", "> 601#8008100005000405"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1008, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x05040005u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // more data than announced (8): length too high
    ScriptedBus bus({"> 601#4008100000000000", "< 581#4108100008000000", "> 601#6000000000000000",
                     "< 581#004143544956452D", "> 601#7000000000000000", "< 581#10594F4B452D4452",
                     "> 601#8008100012000706"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1008, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x06070012u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // last segment before the announced 15 bytes: length too low
    ScriptedBus bus({"> 601#4008100000000000", "< 581#410810000F000000", "> 601#6000000000000000",
                     "< 581#014143544956452D", "> 601#8008100013000706"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1008, 0, 0.0, bus);
    pump(bus, sdo, 0.0);
    EXPECT_EQ(sdo.abortCode(), 0x06070013u);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
  {  // the caller aborts a busy request
    ScriptedBus bus({"> 601#4000100000000000", "> 601#8000100000000008"});
    SdoClient sdo(1, 0.05);
    sdo.startUpload(0x1000, 0, 0.0, bus);
    sdo.abort(0x08000000, bus);
    EXPECT_EQ(sdo.state(), SdoState::kAborted);
    EXPECT_TRUE(bus.done()) << bus.report();
  }
}

TEST(SdoClient, TimesOutWithAbortAndIgnoresTheLateAnswer) {
  ScriptedBus bus({"> 601#4000100000000000", "> 601#8000100000000405", "> 601#4017100000000000",
                   "< 581#4300100092010600", "< 581#4B17100064000000"});
  SdoClient sdo(1, 0.05);
  ASSERT_TRUE(sdo.startUpload(0x1000, 0, 10.0, bus));
  sdo.poll(10.049, bus);
  EXPECT_TRUE(sdo.busy());
  sdo.poll(10.050, bus);
  EXPECT_EQ(sdo.state(), SdoState::kTimedOut);
  EXPECT_EQ(sdo.abortCode(), 0x05040000u);
  EXPECT_EQ(text(sdo), "node 1 read 0x1000:00: no response (timeout): 0x05040000 SDO protocol timed out");
  ASSERT_TRUE(sdo.startUpload(0x1017, 0, 10.1, bus));
  pump(bus, sdo, 10.101);  // the late 0x1000 answer first, then the 0x1017 one
  EXPECT_EQ(sdo.strayResponses(), 1u);
  ASSERT_EQ(sdo.state(), SdoState::kDone);
  EXPECT_EQ(sdo.valueU32(), 100u);
  EXPECT_TRUE(bus.done()) << bus.report();
  // Not busy: an unexpected response is stray too, and frames of other nodes are not ours.
  EXPECT_FALSE(sdo.onFrame(candumpFrame("581#6000100000000000"), 10.2, bus));
  EXPECT_FALSE(sdo.onFrame(candumpFrame("582#6000100000000000"), 10.2, bus));
  EXPECT_EQ(sdo.strayResponses(), 2u);
}

TEST(SdoClient, EachSegmentHasItsOwnTimeout) {
  ScriptedBus bus({"> 601#4008100000000000", "< 581#410810000F000000", "> 601#6000000000000000",
                   "> 601#8008100000000405"});
  SdoClient sdo(1, 0.05);
  sdo.startUpload(0x1008, 0, 0.0, bus);
  pump(bus, sdo, 0.04);  // segment request sent at t = 0.04: its deadline is 0.09
  sdo.poll(0.08, bus);
  EXPECT_TRUE(sdo.busy());
  sdo.poll(0.09, bus);
  EXPECT_EQ(sdo.state(), SdoState::kTimedOut);
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoClient, NoResponseToTheAbortedTimeoutStillEndsTheRequest) {
  ScriptedBus bus({"> 601#2B17100064000000", "> 601#8017100000000405"});
  SdoClient sdo(1, 0.02);
  sdo.startDownloadValue(0x1017, 0, 100, 2, 0.0, bus);
  for (double t = 0.0; t < 0.1; t += 0.001) sdo.poll(t, bus);
  EXPECT_EQ(sdo.state(), SdoState::kTimedOut);
  EXPECT_TRUE(bus.done()) << bus.report();
}

// A sink that refuses the first `refuse` frames (a full TX queue), then passes them on.
class RefusingSink : public FrameSink {
 public:
  RefusingSink(FrameSink& next, int refuse) : next_(next), refuse_(refuse) {}
  bool send(const CanFrame& f) override {
    if (refuse_ > 0) {
      --refuse_;
      return false;
    }
    return next_.send(f);
  }

 private:
  FrameSink& next_;
  int refuse_;
};

TEST(SdoClient, RetransmitsARequestAFullQueueRefused) {
  ScriptedBus bus({"> 601#4061600000000000", "< 581#4F6160000A000000"});
  RefusingSink sink(bus, 2);
  SdoClient sdo(1, 0.05);
  ASSERT_TRUE(sdo.startUpload(0x6061, 0, 0.0, sink));
  EXPECT_EQ(bus.position(), 0u);
  sdo.poll(0.001, sink);  // refused again
  EXPECT_EQ(bus.position(), 0u);
  sdo.poll(0.002, sink);  // goes out
  EXPECT_EQ(bus.position(), 1u);
  CanFrame f;
  ASSERT_TRUE(bus.receive(f));
  sdo.onFrame(f, 0.003, sink);
  EXPECT_EQ(sdo.state(), SdoState::kDone);
  EXPECT_EQ(sdo.valueU32(), 10u);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
