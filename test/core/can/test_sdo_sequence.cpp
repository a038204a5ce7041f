// Start-up SDO configuration: the written frames against scripted traffic, the stop at the first abort or
// timeout with the message the node exits with, validation of the list, and the drive's safety writes
// against the virtual drive.
#include <gtest/gtest.h>

#include <string>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/scripted_bus.h"
#include "active_yoke/core/can/sdo_sequence.h"
#include "active_yoke/core/can/virtual_drive.h"

namespace active_yoke {
namespace can {
namespace {

void run(SdoSequence& seq, SdoClient& sdo, ScriptedBus& bus, double& now) {
  for (int i = 0; i < 1000; ++i) {
    CanFrame f;
    while (bus.receive(f)) sdo.onFrame(f, now, bus);
    if (!seq.poll(now, bus)) break;
    now += 0.001;
  }
}

TEST(SdoSequence, WritesTheDriveSafetyInOrder) {
  // 0x6060 = 10; 0x6007 = 3; 0x1016:1 = 0x007F012C (master 0x7F, 300 ms); 0x1017 = 100; 0x6072 = 781; 0x6073 = 666.
  ScriptedBus bus({"> 601#2F6060000A000000", "< 581#6060600000000000", "> 601#2B07600003000000",
                   "< 581#6007600000000000", "> 601#231610012C017F00", "< 581#6016100100000000",
                   "> 601#2B17100064000000", "< 581#6017100000000000", "> 601#2B7260000D030000",
                   "< 581#6072600000000000", "> 601#2B7360009A020000", "< 581#6073600000000000"});
  SdoClient sdo(1, 0.05);
  SdoSequence seq(sdo, driveSafetyWrites(0x7F, 300, 100, 781, 666));
  double now = 0;
  run(seq, sdo, bus, now);
  EXPECT_TRUE(seq.done());
  EXPECT_FALSE(seq.failed());
  EXPECT_EQ(seq.completed(), 6u);
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoSequence, StopsAtTheFirstAbortNamingNodeObjectAndText) {
  ScriptedBus bus({"> 601#2F6060000A000000", "< 581#6060600000000000", "> 601#2B07600003000000",
                   "< 581#8007600000000206"});
  SdoClient sdo(1, 0.05);
  SdoSequence seq(sdo, driveSafetyWrites(0x7F, 300, 100, 781, 666));
  double now = 0;
  run(seq, sdo, bus, now);
  ASSERT_TRUE(seq.failed());
  EXPECT_FALSE(seq.done());
  EXPECT_EQ(seq.completed(), 1u);
  EXPECT_EQ(seq.error(),
            "node 1 write 0x6007:00: aborted by the server: 0x06020000 object does not exist in the object "
            "dictionary (abort connection option = quick stop)");
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoSequence, StopsAtATimeout) {
  ScriptedBus bus({"> 601#2F6060000A000000", "> 601#8060600000000405"});
  SdoClient sdo(1, 0.02);
  SdoSequence seq(sdo, driveSafetyWrites(0x7F, 300, 100, 781, 666));
  double now = 0;
  run(seq, sdo, bus, now);
  ASSERT_TRUE(seq.failed());
  EXPECT_NE(seq.error().find("node 1 write 0x6060:00: no response (timeout)"), std::string::npos) << seq.error();
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SdoSequence, ValidatesTheList) {
  SdoClient sdo(1, 0.05);
  try {
    SdoSequence seq(sdo, {{0x6060, 0, 3, 10, ""}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("startup_sdo[0] (0x6060:00) size = 3: allowed 1, 2 or 4"), std::string::npos)
        << e.what();
  }
  try {
    SdoSequence seq(sdo, {{0x6060, 0, 1, 10, ""}, {0x6072, 0, 2, 70000, ""}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("startup_sdo[1] (0x6072:00) value = 70000: does not fit in 2 byte(s), at most 65535"),
              std::string::npos)
        << e.what();
  }
  SdoSequence empty(sdo, {});
  ScriptedBus bus({});
  EXPECT_FALSE(empty.poll(0.0, bus));
  EXPECT_TRUE(empty.done());
}

// Delivers frames both ways between the client and the virtual drive.
struct Link : FrameSink {
  std::vector<CanFrame> q;
  bool send(const CanFrame& f) override {
    q.push_back(f);
    return true;
  }
};

TEST(SdoSequence, ConfiguresTheVirtualDrive) {
  VirtualCanDrive drive;
  Link to_drive, to_master;
  drive.powerOn(0.0, to_master);
  SdoClient sdo(1, 0.05);
  SdoSequence seq(sdo, driveSafetyWrites(0x7F, 300, 50, 781, 666));
  double now = 0;
  for (int i = 0; i < 100 && seq.poll(now, to_drive); ++i) {
    for (std::size_t k = 0; k < to_drive.q.size(); ++k) drive.onFrame(to_drive.q[k], now, to_master);
    to_drive.q.clear();
    for (std::size_t k = 0; k < to_master.q.size(); ++k) sdo.onFrame(to_master.q[k], now, to_drive);
    to_master.q.clear();
    now += 0.001;
  }
  ASSERT_TRUE(seq.done()) << seq.error();
  EXPECT_EQ(drive.od().get(0x6060), 10u);
  EXPECT_EQ(drive.od().get(0x6007), 3u);
  EXPECT_EQ(drive.od().get(0x1016, 1), 0x007F012Cu);
  EXPECT_EQ(drive.od().get(0x1017), 50u);
  EXPECT_EQ(drive.od().get(0x6072), 781u);
  EXPECT_EQ(drive.od().get(0x6073), 666u);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
