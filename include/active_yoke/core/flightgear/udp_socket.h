// A non-blocking UDP socket on IPv4, as FlightGear's generic links use (`--generic=socket,out,HZ,HOST,PORT,udp,...`
// and `socket,in,HZ,,PORT,udp,...`). receive() never waits; send() goes to the peer given at construction.
// Errors at construction throw std::runtime_error naming the address and the system's reason (a port in use
// names the port); errors at run time are counted, never thrown.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace active_yoke {
namespace flightgear {

class UdpSocket {
 public:
  // bind_host "" = any; bind_port 0 = an ephemeral port (a sender). peer_host "" = no peer (a receiver only).
  UdpSocket(const std::string& bind_host, int bind_port, const std::string& peer_host = "", int peer_port = 0);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // One datagram into buf; returns its length, 0 when none is waiting, -1 on an error (counted). A datagram
  // longer than capacity is truncated by the system: its length is returned as capacity + 1 so the caller refuses it.
  int receive(char* buf, std::size_t capacity);
  // Sends one datagram to the peer; false on an error (counted: a closed peer port answers ICMP unreachable).
  bool send(const char* data, std::size_t length);

  int fd() const { return fd_; }
  int localPort() const;
  std::uint64_t errors() const { return errors_; }

 private:
  int fd_ = -1;
  bool has_peer_ = false;
  unsigned char peer_[16] = {};  // sockaddr_in
  std::uint64_t errors_ = 0;
};

}  // namespace flightgear
}  // namespace active_yoke
