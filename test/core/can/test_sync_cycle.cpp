// The per-cycle master work: SYNC, TPDO collection with missing / late / duplicate / malformed accounting,
// RPDO out, over scripted traffic and over a socketpair transport, with no allocation in the cycle; the
// bus-load arithmetic against the frame lengths tabulated in ../shared/reference/canopen.md sec. 4.
#include <gtest/gtest.h>

#include <sys/socket.h>

#include <cmath>
#include <limits>

#include "../allocation_counter.h"
#include "active_yoke/core/can/bus_load.h"
#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/cia402.h"
#include "active_yoke/core/can/scripted_bus.h"
#include "active_yoke/core/can/sync_cycle.h"

namespace active_yoke {
namespace can {
namespace {

// One yoke: drive node 1 (TPDO1 statusword/torque/position, TPDO2 velocity/current/mode display, RPDO1
// controlword/target torque), sensor module node 0x11 (TPDO1: two analogue inputs).
SyncCycle yokeCycle() {
  std::vector<PdoConfig> t = {
      {"drive_tpdo1", 0x181, {{"statusword", "uint16", 0, 1}, {"torque_actual", "int16", 2, 1}, {"position_actual", "int32", 4, 1}}},
      {"drive_tpdo2", 0x281, {{"velocity_actual", "int32", 0, 1}, {"current_actual", "int16", 4, 1}, {"mode_display", "int8", 6, 1}}},
      {"sensor_tpdo1", 0x191, {{"torque_sensor", "int16", 0, 1}, {"potentiometer", "int16", 2, 1}}}};
  std::vector<PdoConfig> r = {{"drive_rpdo1", 0x201, {{"controlword", "uint16", 0, 1}, {"target_torque", "int16", 2, 1}}}};
  return SyncCycle(compilePdoSet(t), compilePdoSet(r));
}

void pump(ScriptedBus& bus, SyncCycle& c) {
  CanFrame f;
  while (bus.receive(f)) c.onFrame(f);
}

TEST(SyncCycle, OneCycleOverScriptedTraffic) {
  ScriptedBus bus({"> 080#", "< 181#37060CFE90D00300", "< 281#102700002C010A", "< 191#8813A03D", "> 201#0F007102"});
  SyncCycle c = yokeCycle();
  ASSERT_TRUE(c.beginCycle(bus));
  pump(bus, c);
  EXPECT_EQ(c.endReceive(), 0x7u);
  EXPECT_TRUE(c.allArrived());
  EXPECT_EQ(c.values(0)[0], 0x0637);
  EXPECT_EQ(c.values(0)[1], -500);
  EXPECT_EQ(c.values(0)[2], 250000);
  EXPECT_EQ(c.values(1)[0], 10000);
  EXPECT_EQ(c.values(1)[1], 300);
  EXPECT_EQ(c.values(1)[2], 10);
  EXPECT_EQ(c.values(2)[0], 5000);
  EXPECT_EQ(c.values(2)[1], 15776);
  const double cmd[2] = {0x000F, 625};
  ASSERT_TRUE(c.sendRpdo(0, cmd, 2, bus));
  EXPECT_TRUE(bus.done()) << bus.report();
  EXPECT_EQ(c.counters().tpdos, 3u);
  EXPECT_EQ(c.counters().missing, 0u);
}

TEST(SyncCycle, MissingLateDuplicateMalformedAndForeignFrames) {
  ScriptedBus bus({"> 080#", "< 181#37060CFE90D00300", "< 181#37060CFE90D00300", "< 191#8813", "< 081#1023030000000000",
                   "< 701#05", "> 080#", "< 281#102700002C010A"});
  SyncCycle c = yokeCycle();
  c.beginCycle(bus);
  CanFrame f;
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kTpdo);
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kDuplicate);
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kMalformed);  // sensor TPDO with 2 bytes instead of 4
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kNotPdo);  // EMCY: the caller's
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kNotPdo);  // heartbeat
  EXPECT_EQ(c.endReceive(), 0x1u);
  EXPECT_FALSE(c.allArrived());
  EXPECT_EQ(c.counters().missing, 2u);
  c.beginCycle(bus);
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kTpdo);
  c.endReceive();
  EXPECT_EQ(c.counters().missing, 4u);
  EXPECT_EQ(c.onFrame(candumpFrame("181#37060CFE90D00300")), FrameUse::kLate);  // after the deadline
  EXPECT_EQ(c.counters().late, 1u);
  EXPECT_EQ(c.counters().duplicates, 1u);
  EXPECT_EQ(c.counters().malformed, 1u);
  EXPECT_EQ(c.counters().cycles, 2u);
  EXPECT_TRUE(bus.done()) << bus.report();
}

// Issue 18 item 8: a spoofed TPDO (a different second copy in the cycle, before or after the device's) does not
// replace the real sample: the cycle keeps the values of the cycle before and counts the TPDO missing. A spoofed
// fault statusword therefore never reaches the supervisor (no fault-reset pulse at a healthy drive).
TEST(SyncCycle, AConflictingSecondCopyOfATpdoKeepsTheLastGoodSample) {
  ScriptedBus bus({"> 080#", "< 181#37060CFE90D00300", "< 281#102700002C010A", "< 191#88134006",
                   "> 080#", "< 181#1806000000000000", "< 181#37060CFE90D00300", "< 281#102700002C010A",
                   "< 191#88134006"});
  SyncCycle c = yokeCycle();
  CanFrame f;
  c.beginCycle(bus);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(bus.receive(f));
    EXPECT_EQ(c.onFrame(f), FrameUse::kTpdo);
  }
  EXPECT_EQ(c.endReceive(), 0x7u);
  EXPECT_EQ(c.values(0)[0], 0x0637);
  c.beginCycle(bus);
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kTpdo);  // the spoofer's, first: statusword 0x0618 (fault)
  ASSERT_TRUE(bus.receive(f));
  EXPECT_EQ(c.onFrame(f), FrameUse::kDuplicate);  // the drive's own
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(bus.receive(f));
    EXPECT_EQ(c.onFrame(f), FrameUse::kTpdo);
  }
  EXPECT_EQ(c.endReceive(), 0x6u) << "TPDO1 of this cycle is ambiguous";
  EXPECT_EQ(c.values(0)[0], 0x0637) << "the last good statusword, not the spoofed fault";
  EXPECT_EQ(c.counters().conflicting, 1u);
  EXPECT_EQ(c.counters().missing, 1u);
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SyncCycle, NonFiniteCommandIsNotSent) {
  ScriptedBus bus({"> 080#"});
  SyncCycle c = yokeCycle();
  c.beginCycle(bus);
  const double cmd[2] = {0x000F, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_FALSE(c.sendRpdo(0, cmd, 2, bus));
  EXPECT_FALSE(c.sendRpdo(5, cmd, 2, bus));  // no such RPDO
  EXPECT_EQ(c.counters().rpdo_not_sent, 2u);
  EXPECT_TRUE(bus.done()) << bus.report();
}

TEST(SyncCycle, RejectsACobIdUsedByATpdoAndAnRpdo) {
  std::vector<PdoConfig> t = {{"a", 0x181, {{"x", "int16", 0, 1}}}};
  std::vector<PdoConfig> r = {{"b", 0x181, {{"y", "int16", 0, 1}}}};
  EXPECT_THROW(SyncCycle(compilePdoSet(t), compilePdoSet(r)), std::invalid_argument);
}

TEST(SyncCycle, CycleOverASocketpairAllocatesNothing) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  CanTransport master = CanTransport::adopt(sv[0], "master");
  CanTransport drive = CanTransport::adopt(sv[1], "drive");
  SyncCycle c = yokeCycle();
  Cia402Supervisor sup;
  DriveScaling ds;
  ds.rated_torque = 0.32;
  ds.rated_current = 3.0;
  ds.counts_per_rev = 10000;
  ds.gear_ratio = 100;
  const DriveUnits units(ds);
  const CanFrame tpdos[3] = {candumpFrame("181#37060CFE90D00300"), candumpFrame("281#102700002C010A"),
                             candumpFrame("191#8813A03D")};
  sup.requestEnable();
  double theta = 0;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 200; ++k) {
    c.beginCycle(master);
    CanFrame f;
    ASSERT_EQ(drive.receive(f), ReceiveResult::kFrame);  // the drive sees SYNC and answers
    for (const CanFrame& t : tpdos) drive.send(t);
    std::int64_t ts;
    while (master.receive(f, &ts) == ReceiveResult::kFrame) c.onFrame(f);
    c.endReceive();
    const std::uint16_t cw = sup.update(static_cast<std::uint16_t>(c.values(0)[0]), static_cast<std::int8_t>(c.values(1)[2]));
    theta = units.positionFromDrive(static_cast<std::int32_t>(c.values(0)[2]));
    const double cmd[2] = {static_cast<double>(cw), static_cast<double>(units.targetTorque(20.0))};
    c.sendRpdo(0, cmd, 2, master);
    ASSERT_EQ(drive.receive(f), ReceiveResult::kFrame);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(c.counters().tpdos, 600u);
  EXPECT_EQ(c.counters().missing, 0u);
  EXPECT_DOUBLE_EQ(theta, M_PI / 2);
  EXPECT_TRUE(sup.torqueActive());
  EXPECT_EQ(master.counters().sent, 400u);
}

TEST(BusLoad, FrameLengthsMatchTheReferenceTable) {
  // canopen.md sec. 4: nominal 47 + 8n, worst case with stuffing 55 / 65 / 95 / 115 / 135 bits.
  EXPECT_EQ(canFrameBitsNominal(0), 47u);
  EXPECT_EQ(canFrameBitsWorstCase(0), 55u);
  EXPECT_EQ(canFrameBitsWorstCase(1), 65u);
  EXPECT_EQ(canFrameBitsWorstCase(4), 95u);
  EXPECT_EQ(canFrameBitsWorstCase(6), 115u);
  EXPECT_EQ(canFrameBitsNominal(8), 111u);
  EXPECT_EQ(canFrameBitsWorstCase(8), 135u);
  // Per 1 ms cycle, full mapping: SYNC + per yoke RPDO 4 B + TPDO1 8 B + TPDO2 6 B + sensor TPDO 4 B.
  const unsigned per_yoke = canFrameBitsWorstCase(4) + canFrameBitsWorstCase(8) + canFrameBitsWorstCase(6) +
                            canFrameBitsWorstCase(4);
  EXPECT_EQ(canFrameBitsWorstCase(0) + 2 * per_yoke, 935u);  // one bus: 93.5 % of 1 Mbit/s
  EXPECT_EQ(canFrameBitsWorstCase(0) + per_yoke, 495u);      // two buses: 49.5 % each
  // docs/can.md's mapping carries 0x6061 in TPDO2 (7 bytes): 450 bits per yoke.
  EXPECT_EQ(canFrameBitsWorstCase(7), 125u);
  const unsigned ours = canFrameBitsWorstCase(4) + canFrameBitsWorstCase(8) + canFrameBitsWorstCase(7) +
                        canFrameBitsWorstCase(4);
  EXPECT_EQ(ours, 450u);
  EXPECT_EQ(canFrameBitsWorstCase(0) + 2 * ours, 955u);
  EXPECT_EQ(canFrameBitsWorstCase(0) + ours, 505u);
  EXPECT_EQ(canFrameBitsNominal(0) + 2 * (canFrameBitsNominal(4) * 2 + canFrameBitsNominal(8) + canFrameBitsNominal(7)),
            791u);
}

TEST(BusLoad, EstimateOfOneYokePerBus) {
  const SyncCycle c = yokeCycle();  // SYNC 0 B, TPDOs 8 + 7 + 4 B, RPDO 4 B
  BusLoad b = estimateBusLoad(c, 1000.0, 1e6);
  EXPECT_EQ(b.bits_per_cycle_worst, 55u + 135u + 125u + 95u + 95u);
  EXPECT_EQ(b.bits_per_cycle_nominal, 47u + 111u + 103u + 79u + 79u);
  EXPECT_DOUBLE_EQ(b.load_worst, 0.505);
  EXPECT_DOUBLE_EQ(b.load_nominal, 0.419);
  // Heartbeats of master, drive and sensor module every 100 ms: 3 x 650 bit/s.
  EXPECT_DOUBLE_EQ(heartbeatBitsPerSecond(0.1), 650.0);
  b = estimateBusLoad(c, 1000.0, 1e6, 3 * heartbeatBitsPerSecond(0.1));
  EXPECT_DOUBLE_EQ(b.load_worst, 0.505 + 0.00195);
  // At 500 kbit/s the same cycle would need 101 %: not possible at 1 kHz.
  EXPECT_GT(estimateBusLoad(c, 1000.0, 5e5).load_worst, 1.0);
  EXPECT_THROW(estimateBusLoad(c, 0.0, 1e6), std::invalid_argument);
  EXPECT_THROW(estimateBusLoad(c, 1000.0, -1.0), std::invalid_argument);
  EXPECT_THROW(heartbeatBitsPerSecond(0.0), std::invalid_argument);
  // A SYNC with a counter is one byte longer.
  std::vector<PdoConfig> t = {{"a", 0x181, {{"x", "int16", 0, 1}}}};
  const SyncCycle counted(compilePdoSet(t), {}, SyncProducer(10));
  EXPECT_EQ(estimateBusLoad(counted, 1000.0, 1e6).bits_per_cycle_worst, 65u + 75u);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
