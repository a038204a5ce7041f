// The bench's end of the FlightGear link, without ROS: the three protocol files, the UDP sockets, the decoder and
// the link supervisor, and the counters the node's diagnostics show. The node calls receive() and update() at its
// publish rate and send() at its send rate, from one thread of its own (never the yoke's real-time threads).
//   FlightGear --(active_yoke-out.xml, UDP listen_port)--> bridge: flight state
//   bridge --(active_yoke-in.xml, UDP elevator_port)--> FlightGear: the yoke as the elevator (not while the
//            autopilot owns the pitch axis)
//   bridge --(active_yoke-in-ap.xml, UDP autopilot_port)--> FlightGear: the autopilot's pitch lock off, for a
//            moment after a pilot override
// Malformed, implausible and oversized datagrams are counted and ignored; the bridge never enables a drive.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "active_yoke/core/flightgear/flight_link.h"
#include "active_yoke/core/flightgear/flight_state.h"
#include "active_yoke/core/flightgear/generic_protocol.h"
#include "active_yoke/core/flightgear/udp_socket.h"

namespace active_yoke {
namespace flightgear {

struct FlightGearBridgeConfig {
  std::string output_protocol;     // path of FlightGear's <output> file (active_yoke-out.xml)
  std::string input_protocol;      // path of the elevator <input> file (active_yoke-in.xml)
  std::string autopilot_protocol;  // path of the autopilot-release <input> file; "" = no release link
  std::string listen_host = "127.0.0.1";  // where FlightGear's output arrives
  int listen_port = 5701;                 // 0 = any free port (tests)
  std::string flightgear_host = "127.0.0.1";
  int elevator_port = 5702;
  int autopilot_port = 5703;
  FlightProperties properties;
  FlightLinkConfig link;
};

struct BridgeCounters {
  std::uint64_t received = 0;      // datagrams read
  std::uint64_t malformed = 0;     // refused by the protocol (field count, not a number, no line separator, ...)
  std::uint64_t out_of_range = 0;  // well-formed but implausible
  std::uint64_t oversize = 0;      // longer than any datagram of the protocol could be
  std::uint64_t elevator_sent = 0;
  std::uint64_t release_sent = 0;
  std::uint64_t socket_errors = 0;
  char last_refusal[96] = "";      // why the newest refused datagram was refused
};

class FlightGearBridge {
 public:
  explicit FlightGearBridge(const FlightGearBridgeConfig& config);  // throws std::runtime_error / invalid_argument

  void receive(double now);
  FeelInputs update(double now) { return link_.update(now); }
  void send(double now, double theta_y);
  void onPilotOverride(double now) { link_.onPilotOverride(now); }

  const BridgeCounters& counters() const;
  const FlightLink& link() const { return link_; }
  int listenPort() const { return rx_.localPort(); }

 private:
  FlightGearBridgeConfig c_;
  FlightStateDecoder decoder_;
  GenericProtocol in_, ap_;
  bool has_ap_ = false;
  FlightLink link_;
  UdpSocket rx_;
  std::unique_ptr<UdpSocket> elevator_tx_, ap_tx_;
  mutable BridgeCounters counters_;
};

}  // namespace flightgear
}  // namespace active_yoke
