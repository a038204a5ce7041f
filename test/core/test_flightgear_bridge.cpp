// The bridge over real UDP sockets on loopback, against a fake FlightGear that formats and parses with the shipped
// protocol files as FlightGear does: the flight state in, the yoke's elevator out with FlightGear's sign, nothing
// sent while the autopilot owns the pitch axis, the autopilot's pitch lock sent off after an override, and
// malformed, implausible and oversized datagrams counted and ignored.
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/flightgear/flightgear_bridge.h"
#include "active_yoke/core/flightgear/generic_codec.h"

namespace fg = active_yoke::flightgear;

namespace {

const std::string kDir = std::string(ACTIVE_YOKE_SOURCE_DIR) + "/flightgear/Protocol/";

struct FakeFlightGear {
  fg::UdpSocket elevator_rx{"127.0.0.1", 0};
  fg::UdpSocket ap_rx{"127.0.0.1", 0};
  fg::GenericProtocol out = fg::loadGenericProtocol(kDir + "active_yoke-out.xml", fg::Direction::kOutput);
  fg::GenericProtocol in = fg::loadGenericProtocol(kDir + "active_yoke-in.xml", fg::Direction::kInput);
  fg::GenericProtocol ap = fg::loadGenericProtocol(kDir + "active_yoke-in-ap.xml", fg::Direction::kInput);
  std::unique_ptr<fg::UdpSocket> tx;

  void connect(int bridge_port) { tx = std::make_unique<fg::UdpSocket>("", 0, "127.0.0.1", bridge_port); }

  // airspeed kt, qbar psf, stall, ap pitch, ap roll, elevator, aileron, trim, wow, paused: as FlightGear writes them.
  void sendState(double kt, double qbar, bool ap_pitch, double elevator, double trim = 0.0, bool paused = false) {
    const double v[12] = {kt, qbar, 0.0, ap_pitch ? 1.0 : 0.0, 0.0, elevator, 0.0, trim, 0.0, paused ? 1.0 : 0.0, 3.0, 0.0};
    char buf[256];
    const int n = fg::writeDatagram(out, v, 12, buf, sizeof buf);
    ASSERT_GT(n, 0);
    ASSERT_TRUE(tx->send(buf, static_cast<std::size_t>(n)));
  }
  void sendRaw(const std::string& d) { ASSERT_TRUE(tx->send(d.data(), d.size())); }

  // The values FlightGear would set from what arrived on a link; empty when nothing came.
  static std::vector<double> readAll(fg::UdpSocket& s, const fg::GenericProtocol& p) {
    std::vector<double> got;
    char buf[256];
    for (int tries = 0; tries < 50; ++tries) {
      const int n = s.receive(buf, sizeof buf);
      if (n <= 0) {
        if (!got.empty()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      double v = 0.0;
      EXPECT_TRUE(fg::readDatagram(p, buf, static_cast<std::size_t>(n), &v, 1).ok());
      got.push_back(v);
    }
    return got;
  }
};

fg::FlightGearBridgeConfig bridgeConfig(const FakeFlightGear& peer) {
  fg::FlightGearBridgeConfig c;
  c.output_protocol = kDir + "active_yoke-out.xml";
  c.input_protocol = kDir + "active_yoke-in.xml";
  c.autopilot_protocol = kDir + "active_yoke-in-ap.xml";
  c.listen_port = 0;
  c.elevator_port = peer.elevator_rx.localPort();
  c.autopilot_port = peer.ap_rx.localPort();
  c.link.axis.travel = 0.5;
  return c;
}

// Loopback delivers within sendto, but the test does not lean on it: it polls for a while.
void receiveFor(fg::FlightGearBridge& b, double now, std::uint64_t expected_received) {
  for (int i = 0; i < 100 && b.counters().received < expected_received; ++i) {
    b.receive(now);
    if (b.counters().received < expected_received) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace

TEST(FlightGearBridge, FlightStateInElevatorOutWithFlightGearsSign) {
  FakeFlightGear peer;
  fg::FlightGearBridge bridge(bridgeConfig(peer));
  peer.connect(bridge.listenPort());
  EXPECT_EQ(bridge.update(0.0).status, fg::LinkStatus::kNeverSeen);
  bridge.send(0.0, 0.1);
  EXPECT_TRUE(FakeFlightGear::readAll(peer.elevator_rx, peer.in).empty());  // nothing known yet: nothing sent

  peer.sendState(100.0, 33.84, false, 0.0, -0.1);
  receiveFor(bridge, 1.0, 1);
  const fg::FeelInputs in = bridge.update(1.0);
  ASSERT_EQ(in.status, fg::LinkStatus::kLive);
  EXPECT_NEAR(in.q, 33.84 * 47.88025898, 1e-2);
  EXPECT_NEAR(in.airspeed, 100.0 * 1852.0 / 3600.0, 1e-3);

  bridge.send(1.0, 0.1);  // 0.1 rad of pull on a 0.5 rad travel: -0.2, less FlightGear's -0.1 trim
  const std::vector<double> got = FakeFlightGear::readAll(peer.elevator_rx, peer.in);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0], -0.1, 1e-4);
  EXPECT_EQ(bridge.counters().elevator_sent, 1u);
}

TEST(FlightGearBridge, NothingSentWhileTheAutopilotFliesAndTheLockReleasedAfterAnOverride) {
  FakeFlightGear peer;
  fg::FlightGearBridge bridge(bridgeConfig(peer));
  peer.connect(bridge.listenPort());
  peer.sendState(100.0, 33.84, true, -0.3);
  receiveFor(bridge, 1.0, 1);
  const fg::FeelInputs in = bridge.update(1.0);
  EXPECT_TRUE(in.ap_pitch);
  EXPECT_NEAR(in.ap_theta, 0.15, 1e-6);  // the autopilot's -0.3 = 0.15 rad of pull
  for (int i = 0; i < 5; ++i) bridge.send(1.0 + 0.03 * i, 0.05);
  EXPECT_TRUE(FakeFlightGear::readAll(peer.elevator_rx, peer.in).empty());
  EXPECT_TRUE(FakeFlightGear::readAll(peer.ap_rx, peer.ap).empty());

  bridge.onPilotOverride(1.2);
  bridge.send(1.2, 0.05);
  const std::vector<double> lock = FakeFlightGear::readAll(peer.ap_rx, peer.ap);
  ASSERT_EQ(lock.size(), 1u);
  EXPECT_EQ(lock[0], 0.0);  // FlightGear sets /autopilot/KAP140/locks/pitch-axis false
  const std::vector<double> elevator = FakeFlightGear::readAll(peer.elevator_rx, peer.in);
  ASSERT_EQ(elevator.size(), 1u);  // and the pilot's elevator goes out again
  EXPECT_NEAR(elevator[0], -0.1, 1e-4);
  bridge.send(1.8, 0.05);  // past override_release_time, FlightGear still says engaged: released again
  const std::vector<double> again = FakeFlightGear::readAll(peer.ap_rx, peer.ap);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0], 0.0);
  peer.sendState(100.0, 33.84, false, -0.3);  // FlightGear took it at 1.9
  receiveFor(bridge, 1.9, 2);
  bridge.send(3.0, 0.05);  // off for 1.1 s: still held (override_hold_time 2 s)
  EXPECT_EQ(FakeFlightGear::readAll(peer.ap_rx, peer.ap).size(), 1u);
  bridge.update(4.0);
  bridge.send(4.0, 0.05);  // off for 2.1 s: the override is over, nothing more released
  EXPECT_TRUE(FakeFlightGear::readAll(peer.ap_rx, peer.ap).empty());
}

TEST(FlightGearBridge, MalformedImplausibleAndOversizedDatagramsAreCountedAndIgnored) {
  FakeFlightGear peer;
  fg::FlightGearBridge bridge(bridgeConfig(peer));
  peer.connect(bridge.listenPort());
  peer.sendState(100.0, 33.84, false, 0.0);
  peer.sendRaw("garbage\n");
  peer.sendRaw("100.0,33.8,0.0,1,0,-0.1,0.0,0.0,0,0,1.0\n");         // a field missing
  peer.sendRaw("100.0,33.8,0.0,1,0,-7.5,0.0,0.0,0,0,1.0,0.0\n");       // elevator -7.5
  peer.sendRaw("nan,33.8,0.0,1,0,-0.1,0.0,0.0,0,0,1.0,0.0\n");
  peer.sendRaw(std::string(4000, '7'));
  receiveFor(bridge, 2.0, 6);
  const fg::BridgeCounters& c = bridge.counters();
  EXPECT_EQ(c.received, 6u);
  EXPECT_EQ(c.malformed, 3u);
  EXPECT_EQ(c.out_of_range, 1u);
  EXPECT_EQ(c.oversize, 1u);
  EXPECT_EQ(bridge.link().counters().states, 1u);  // only the good one reached the link
  const fg::FeelInputs in = bridge.update(2.0);
  EXPECT_EQ(in.status, fg::LinkStatus::kLive);
  EXPECT_FALSE(in.ap_pitch);  // the refused datagrams said "engaged": not taken
}

TEST(FlightGearBridge, AnInputFileWithAChunkTheBridgeCannotFillIsRefused) {
  FakeFlightGear peer;
  fg::FlightGearBridgeConfig c = bridgeConfig(peer);
  c.input_protocol = kDir + "active_yoke-in-ap.xml";  // the lock file where the elevator's belongs
  try {
    fg::FlightGearBridge b(c);
    FAIL() << "taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exactly one chunk, <node>/controls/flight/elevator</node>"),
              std::string::npos) << e.what();
  }
  c = bridgeConfig(peer);
  c.listen_port = peer.elevator_rx.localPort();  // taken by the fake's socket
  try {
    fg::FlightGearBridge b(c);
    FAIL() << "bound twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind UDP 127.0.0.1:"), std::string::npos) << e.what();
  }
}
