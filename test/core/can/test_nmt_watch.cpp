// NmtWatch (issue 18 items 3 and 4) on the scripted fake bus: a foreign NMT stop or a heartbeat that says
// stopped / pre-operational makes the node lost; a drive is taken down by NMT pre-operational + SDO disable
// voltage (what a non-operational node obeys), restarted only once the wish is dropped, and cleared by a
// heartbeat after the restart that says operational.
#include <gtest/gtest.h>

#include "active_yoke/core/can/candump.h"
#include "active_yoke/core/can/heartbeat.h"
#include "active_yoke/core/can/nmt.h"
#include "active_yoke/core/can/nmt_watch.h"
#include "active_yoke/core/can/scripted_bus.h"

namespace active_yoke {
namespace can {
namespace {

CanFrame frame(const char* text) {
  CanFrame f;
  EXPECT_TRUE(parseCandumpFrame(text, f)) << text;
  return f;
}

TEST(NmtWatch, AForeignStopTakesTheDriveDownAndARestartNeedsTheWishDropped) {
  ScriptedBus bus({"> 000#8001", "> 601#2B40600000000000", "> 000#0101"});
  HeartbeatConsumer hb(1, 0.1);
  NmtWatch w(1, true, 0.2);
  hb.onFrame(frame("701#05"), 0.0);
  w.arm(hb);
  EXPECT_FALSE(w.update(hb, false, 0.001, bus));
  EXPECT_TRUE(w.onFrame(frame("000#0201")));  // cansend can0 000#0201
  EXPECT_TRUE(w.update(hb, false, 0.002, bus));
  EXPECT_NE(std::string(w.text()).find("NMT stop (0x02)"), std::string::npos) << w.text();
  // Not restarted while the wish lasts.
  EXPECT_TRUE(w.update(hb, false, 0.003, bus));
  EXPECT_EQ(bus.position(), 2u) << bus.report();
  // Wish dropped: one NMT start; the old heartbeat (operational, from before) does not clear it.
  EXPECT_TRUE(w.update(hb, true, 0.004, bus));
  EXPECT_TRUE(w.update(hb, true, 0.005, bus));
  EXPECT_TRUE(bus.done()) << bus.report();
  hb.onFrame(frame("701#05"), 0.1);
  EXPECT_FALSE(w.update(hb, true, 0.1, bus));
  EXPECT_TRUE(bus.failures().empty()) << bus.report();
  EXPECT_EQ(w.events(), 1u);
}

TEST(NmtWatch, TheHeartbeatStateIsReadEachCycleAndTheSensorIsNotTakenDown) {
  ScriptedBus bus({"> 000#0111"});
  HeartbeatConsumer hb(17, 0.1);
  NmtWatch w(17, false, 0.2);
  hb.onFrame(frame("711#7F"), 0.0);  // pre-operational from before the master's NMT start
  w.arm(hb);
  EXPECT_FALSE(w.update(hb, false, 0.01, bus)) << "a heartbeat from before arm() does not count";
  hb.onFrame(frame("711#05"), 0.1);
  EXPECT_FALSE(w.update(hb, false, 0.1, bus));
  hb.onFrame(frame("711#04"), 0.2);  // stopped, without any NMT frame seen
  EXPECT_TRUE(w.update(hb, false, 0.2, bus));
  EXPECT_NE(std::string(w.text()).find("heartbeat says stopped"), std::string::npos) << w.text();
  EXPECT_TRUE(w.update(hb, true, 0.21, bus));  // NMT start
  EXPECT_TRUE(w.update(hb, true, 0.3, bus));   // not yet 0.2 s: no second start
  EXPECT_TRUE(bus.done()) << bus.report();
  hb.onFrame(frame("711#05"), 0.31);
  EXPECT_FALSE(w.update(hb, true, 0.31, bus));
  EXPECT_TRUE(bus.failures().empty()) << bus.report();
}

// The backend's start-up test lost 6 runs of 8 to this: the module's last pre-operational heartbeat, sent while
// the master's NMT start was on the bus, arrived after arm() and was taken for a node that left operational.
TEST(NmtWatch, APreOperationalHeartbeatThatCrossedTheStartIsNotAFault) {
  ScriptedBus bus({});
  HeartbeatConsumer hb(17, 0.1);
  NmtWatch w(17, false, 0.2);
  w.arm(hb, 0.0, 0.35);
  hb.onFrame(frame("711#7F"), 0.01);  // sent before the node took the start
  EXPECT_FALSE(w.update(hb, false, 0.01, bus));
  hb.onFrame(frame("711#05"), 0.1);
  EXPECT_FALSE(w.update(hb, false, 0.1, bus));
  hb.onFrame(frame("711#7F"), 0.2);  // operational once: pre-operational now is a node that left
  EXPECT_TRUE(w.update(hb, false, 0.2, bus));
  EXPECT_NE(std::string(w.text()).find("left NMT operational"), std::string::npos) << w.text();
}

TEST(NmtWatch, ANodeThatStaysPreOperationalAfterTheStartIsLostAtTheDeadline) {
  ScriptedBus bus({});
  HeartbeatConsumer hb(17, 0.1);
  NmtWatch w(17, false, 0.2);
  w.arm(hb, 0.0, 0.35);
  hb.onFrame(frame("711#7F"), 0.1);
  EXPECT_FALSE(w.update(hb, false, 0.1, bus));
  hb.onFrame(frame("711#7F"), 0.2);
  EXPECT_FALSE(w.update(hb, false, 0.34, bus));
  EXPECT_TRUE(w.update(hb, false, 0.35, bus));
  EXPECT_NE(std::string(w.text()).find("did not report NMT operational after the master's start"),
            std::string::npos) << w.text();
}

TEST(NmtWatch, CommandsForOtherNodesAndStartsAreNotFaults) {
  ScriptedBus bus({"> 000#8001", "> 601#2B40600000000000"});
  HeartbeatConsumer hb(1, 0.1);
  NmtWatch w(1, true);
  hb.onFrame(frame("701#05"), 0.0);
  w.arm(hb);
  EXPECT_TRUE(w.onFrame(frame("000#0202")));
  EXPECT_TRUE(w.onFrame(frame("000#0101")));
  EXPECT_FALSE(w.onFrame(frame("000#02")));  // DLC 1: not an NMT command
  EXPECT_FALSE(w.onFrame(frame("701#05")));
  EXPECT_FALSE(w.update(hb, true, 0.01, bus));
  EXPECT_TRUE(w.onFrame(frame("000#0200")));  // stop all
  EXPECT_TRUE(w.update(hb, false, 0.02, bus));
  EXPECT_TRUE(bus.done() && bus.failures().empty()) << bus.report();
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
