#include "active_yoke/core/can/can_transport.h"

#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

#include "active_yoke/core/can/error_frame.h"

namespace active_yoke {
namespace can {
namespace {

std::runtime_error sysError(const std::string& what, const std::string& can_interface, int err) {
  return std::runtime_error("can_interface = '" + can_interface + "': " + what + " failed: " +
                            std::strerror(err));
}

void setNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

int openUnix(const std::string& can_interface, const std::string& path) {
  sockaddr_un addr;
  std::memset(&addr, 0, sizeof addr);
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    throw std::invalid_argument("can_interface = '" + can_interface + "': the hub socket path must have 1 to " +
                                std::to_string(sizeof addr.sun_path - 1) + " characters");
  }
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.data(), path.size());
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) throw sysError("socket(AF_UNIX, SOCK_SEQPACKET)", can_interface, errno);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    throw sysError("connect to the CAN hub at '" + path + "' (is can_hub running?)", can_interface, err);
  }
  setNonBlocking(fd);
  return fd;
}

int openSocketCan(const std::string& can_interface) {
  if (can_interface.size() >= IFNAMSIZ) {
    throw std::invalid_argument("can_interface = '" + can_interface + "': an interface name has at most " +
                                std::to_string(IFNAMSIZ - 1) + " characters; allowed: 'can0' or 'unix:<path>'");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      throw std::runtime_error("can_interface = '" + can_interface +
                               "': this kernel has no AF_CAN (SocketCAN) support; use 'unix:<path>' with can_hub");
    }
    throw sysError("socket(PF_CAN, SOCK_RAW, CAN_RAW)", can_interface, err);
  }
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    throw sysError(what, can_interface, err);
  };
  const unsigned index = ::if_nametoindex(can_interface.c_str());
  if (index == 0) fail("if_nametoindex (no such interface)");
  const can_err_mask_t mask = defaultErrorMask();
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) != 0) fail("CAN_RAW_ERR_FILTER");
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) fail("SO_TIMESTAMP");
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) fail("SO_RXQ_OVFL");
  sockaddr_can addr;
  std::memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) fail("bind");
  return fd;
}

}  // namespace

std::int64_t wallClockMicros() {
  timespec ts;
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

CanTransport CanTransport::open(const std::string& can_interface) {
  static const std::string kUnix = "unix:";
  if (can_interface.compare(0, kUnix.size(), kUnix) == 0) {
    return CanTransport(openUnix(can_interface, can_interface.substr(kUnix.size())), can_interface, false);
  }
  if (can_interface.empty() || can_interface.find_first_of(":/ ") != std::string::npos) {
    throw std::invalid_argument("can_interface = '" + can_interface +
                                "': allowed forms are a SocketCAN interface name ('can0') or 'unix:<path>'");
  }
  return CanTransport(openSocketCan(can_interface), can_interface, true);
}

CanTransport CanTransport::adopt(int fd, const std::string& name) {
  if (fd < 0) throw std::invalid_argument("CanTransport::adopt: fd = " + std::to_string(fd) + ", must be >= 0");
  setNonBlocking(fd);
  return CanTransport(fd, name, false);
}

CanTransport::CanTransport(int fd, std::string name, bool socketcan)
    : fd_(fd), name_(std::move(name)), socketcan_(socketcan) {
  if (!socketcan_) {
    // Kernel receive timestamps where the socket type gives them (AF_UNIX datagrams do); harmless otherwise.
    const int on = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
  }
}

CanTransport::CanTransport(CanTransport&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      name_(std::move(other.name_)),
      socketcan_(other.socketcan_),
      counters_(other.counters_) {}

CanTransport& CanTransport::operator=(CanTransport&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    name_ = std::move(other.name_);
    socketcan_ = other.socketcan_;
    counters_ = other.counters_;
  }
  return *this;
}

CanTransport::~CanTransport() { close(); }

void CanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

SendResult CanTransport::trySend(const CanFrame& frame) {
  if (fd_ < 0) {
    ++counters_.io_errors;
    counters_.last_errno = EBADF;
    return SendResult::kError;
  }
  const ssize_t n = ::send(fd_, &frame, sizeof frame, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof frame)) {
    ++counters_.sent;
    return SendResult::kSent;
  }
  const int err = n < 0 ? errno : EMSGSIZE;
  counters_.last_errno = err;
  // EAGAIN: a full socket queue; ENOBUFS: SocketCAN's full device TX queue (it never blocks).
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
    ++counters_.tx_full;
    return SendResult::kQueueFull;
  }
  ++counters_.io_errors;
  return SendResult::kError;
}

ReceiveResult CanTransport::receive(CanFrame& frame, std::int64_t* timestamp_us) {
  if (fd_ < 0) return ReceiveResult::kClosed;
  iovec iov;
  iov.iov_base = &frame;
  iov.iov_len = sizeof frame;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64];
  msghdr msg;
  std::memset(&msg, 0, sizeof msg);
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) return ReceiveResult::kNone;
    counters_.last_errno = err;
    ++counters_.io_errors;
    return ReceiveResult::kError;
  }
  if (n == 0 && !socketcan_) return ReceiveResult::kClosed;
  bool have_time = false;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMP && timestamp_us != nullptr) {
      timeval tv;
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      *timestamp_us = static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
      have_time = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t dropped = 0;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
      counters_.rx_dropped = dropped;  // the kernel's running total for this socket
    }
  }
  if (n != static_cast<ssize_t>(sizeof frame) || (msg.msg_flags & MSG_TRUNC) || frame.len > CAN_MAX_DLEN) {
    ++counters_.malformed;
    return ReceiveResult::kMalformed;
  }
  if (timestamp_us != nullptr && !have_time) *timestamp_us = wallClockMicros();
  if (isErrorFrame(frame)) {
    ++counters_.error_frames;
  } else {
    ++counters_.received;
  }
  return ReceiveResult::kFrame;
}

bool CanTransport::waitReadable(int timeout_ms) const {
  if (fd_ < 0) return false;
  pollfd p;
  p.fd = fd_;
  p.events = POLLIN;
  p.revents = 0;
  const int r = ::poll(&p, 1, timeout_ms);
  return r > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)) != 0;
}

}  // namespace can
}  // namespace active_yoke
