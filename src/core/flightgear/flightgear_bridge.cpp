#include "active_yoke/core/flightgear/flightgear_bridge.h"

#include <cstdio>
#include <stdexcept>

#include "active_yoke/core/flightgear/generic_codec.h"

namespace active_yoke {
namespace flightgear {

namespace {

GenericProtocol loadInput(const std::string& path, const std::string& node, const char* what) {
  GenericProtocol p = loadGenericProtocol(path, Direction::kInput);
  if (p.chunks.size() != 1 || p.chunks[0].node != node) {
    throw std::runtime_error("FlightGear protocol " + path + ": the " + what + " link carries exactly one chunk, <node>" +
                             node + "</node> (the bridge has nothing else to send; FlightGear would write every "
                             "chunk of an input on each datagram)");
  }
  return p;
}

}  // namespace

FlightGearBridge::FlightGearBridge(const FlightGearBridgeConfig& config)
    : c_(config),
      decoder_(loadGenericProtocol(config.output_protocol, Direction::kOutput), config.properties),
      in_(loadInput(config.input_protocol, config.properties.elevator, "elevator")),
      link_(config.link),
      rx_(config.listen_host, config.listen_port) {
  if (!c_.autopilot_protocol.empty()) {
    if (c_.properties.ap_pitch_engaged.empty()) {
      throw std::runtime_error("flightgear: an autopilot protocol is given but properties.ap_pitch_engaged is ''");
    }
    ap_ = loadInput(c_.autopilot_protocol, c_.properties.ap_pitch_engaged, "autopilot release");
    has_ap_ = true;
    ap_tx_ = std::make_unique<UdpSocket>("", 0, c_.flightgear_host, c_.autopilot_port);
  }
  elevator_tx_ = std::make_unique<UdpSocket>("", 0, c_.flightgear_host, c_.elevator_port);
}

void FlightGearBridge::receive(double now) {
  char buf[2048];
  for (int guard = 0; guard < 1000; ++guard) {  // bounded: a flood cannot hold the bridge's thread
    const int n = rx_.receive(buf, sizeof buf - 1);
    if (n == 0) return;
    if (n < 0) continue;  // counted by the socket
    ++counters_.received;
    if (n > static_cast<int>(sizeof buf - 1)) {
      ++counters_.oversize;
      std::snprintf(counters_.last_refusal, sizeof counters_.last_refusal, "datagram longer than %zu bytes",
                    sizeof buf - 1);
      continue;
    }
    FlightState s;
    const DecodeResult r = decoder_.decode(buf, static_cast<std::size_t>(n), &s);
    if (r.error == StateError::kMalformed) {
      ++counters_.malformed;
      std::snprintf(counters_.last_refusal, sizeof counters_.last_refusal, "malformed: %s",
                    datagramErrorText(r.datagram));
      continue;
    }
    if (r.error == StateError::kOutOfRange) {
      ++counters_.out_of_range;
      std::snprintf(counters_.last_refusal, sizeof counters_.last_refusal, "%s = %g is implausible", r.field, r.value);
      continue;
    }
    link_.onState(now, s);
  }
}

void FlightGearBridge::send(double now, double theta_y) {
  char buf[256];
  double elevator = 0.0;
  if (link_.elevatorToSend(now, theta_y, &elevator)) {
    const int n = writeDatagram(in_, &elevator, 1, buf, sizeof buf);
    if (n > 0 && elevator_tx_->send(buf, static_cast<std::size_t>(n))) ++counters_.elevator_sent;
  }
  if (has_ap_ && link_.sendAutopilotRelease(now)) {
    const double off = 0.0;
    const int n = writeDatagram(ap_, &off, 1, buf, sizeof buf);
    if (n > 0 && ap_tx_->send(buf, static_cast<std::size_t>(n))) ++counters_.release_sent;
  }
}

const BridgeCounters& FlightGearBridge::counters() const {
  counters_.socket_errors = rx_.errors() + elevator_tx_->errors() + (ap_tx_ ? ap_tx_->errors() : 0);
  return counters_;
}

}  // namespace flightgear
}  // namespace active_yoke
