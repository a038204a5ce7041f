#include "active_yoke/core/flightgear/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace active_yoke {
namespace flightgear {

namespace {

sockaddr_in resolve(const std::string& host, int port, const char* what) {
  if (port < 0 || port > 65535) {
    throw std::runtime_error(std::string("flightgear: ") + what + " port = " + std::to_string(port) +
                             ": must be an integer in [0, 65535]");
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (host.empty()) {
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    return a;
  }
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res) {
    throw std::runtime_error(std::string("flightgear: ") + what + " host '" + host + "': " + gai_strerror(rc));
  }
  a.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return a;
}

}  // namespace

UdpSocket::UdpSocket(const std::string& bind_host, int bind_port, const std::string& peer_host, int peer_port) {
  const sockaddr_in local = resolve(bind_host, bind_port, "bind");
  if (!peer_host.empty()) {
    const sockaddr_in peer = resolve(peer_host, peer_port, "peer");
    static_assert(sizeof(peer) <= sizeof(peer_), "sockaddr_in fits");
    std::memcpy(peer_, &peer, sizeof(peer));
    has_peer_ = true;
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("flightgear: socket: ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("flightgear: cannot bind UDP " + (bind_host.empty() ? std::string("*") : bind_host) +
                             ":" + std::to_string(bind_port) + ": " + std::strerror(e));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

int UdpSocket::receive(char* buf, std::size_t capacity) {
  const ssize_t n = ::recv(fd_, buf, capacity, MSG_DONTWAIT | MSG_TRUNC);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    ++errors_;  // ECONNREFUSED from an earlier send to a closed port, among others
    return -1;
  }
  if (static_cast<std::size_t>(n) > capacity) return static_cast<int>(capacity) + 1;
  return static_cast<int>(n);
}

bool UdpSocket::send(const char* data, std::size_t length) {
  if (!has_peer_) { ++errors_; return false; }
  const ssize_t n = ::sendto(fd_, data, length, MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(peer_), sizeof(sockaddr_in));
  if (n != static_cast<ssize_t>(length)) { ++errors_; return false; }
  return true;
}

int UdpSocket::localPort() const {
  sockaddr_in a{};
  socklen_t len = sizeof(a);
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return -1;
  return ntohs(a.sin_port);
}

}  // namespace flightgear
}  // namespace active_yoke
