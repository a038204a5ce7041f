#include "active_yoke/core/can/can_hub.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace active_yoke {
namespace can {

struct CanHub::Peer {
  int fd = -1;
  std::size_t number = 0;
  std::vector<CanFrame> ring;  // bounded backlog
  std::size_t head = 0;        // oldest
  std::size_t size = 0;
  // Its socket takes no more frames (the peer is gone or shut its end): nothing is delivered to it any more,
  // but what it sent before it went is still read out.
  bool write_dead = false;
  bool closed = false;  // read out to end of file (or a hard read error): forgotten at the end of the round
};

namespace {

// ECONNRESET on an AF_UNIX socket means the other end closed while frames we sent it were unread
// (unix_release_sock sets it); the kernel reports it once, on the next recv or send, ahead of the frames the
// peer sent before it closed, which are still queued. It is not end of file (readPeer reads on).
bool transient(int e) { return e == EAGAIN || e == EWOULDBLOCK || e == EINTR; }

std::runtime_error sysError(const std::string& what, const std::string& path) {
  return std::runtime_error("can_hub '" + path + "': " + what + " failed: " + std::strerror(errno));
}

}  // namespace

CanHub::CanHub(const std::string& path, std::size_t queue_frames) : path_(path), queue_frames_(queue_frames) {
  sockaddr_un addr;
  std::memset(&addr, 0, sizeof addr);
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    throw std::invalid_argument("can_hub path = '" + path + "': must have 1 to " +
                                std::to_string(sizeof addr.sun_path - 1) + " characters");
  }
  if (queue_frames == 0) throw std::invalid_argument("can_hub queue_frames = 0: must be >= 1");
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.data(), path.size());
  listen_fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw sysError("socket", path);
  ::unlink(path.c_str());  // a stale socket of a hub that died
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_fd_, 64) != 0) {
    const std::runtime_error e = sysError("bind/listen", path);
    ::close(listen_fd_);
    throw e;
  }
}

CanHub::~CanHub() {
  for (auto& p : peers_) ::close(p->fd);
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
}

void CanHub::acceptPeers() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    auto p = std::make_unique<Peer>();
    p->fd = fd;
    p->number = drops_by_number_.size();
    p->ring.resize(queue_frames_);
    drops_by_number_.push_back(0);
    peers_.push_back(std::move(p));
    ++counters_.peers_accepted;
  }
}

void CanHub::flush(Peer& p) {
  while (p.size > 0) {
    const ssize_t n = ::send(p.fd, &p.ring[p.head], sizeof(CanFrame), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n != static_cast<ssize_t>(sizeof(CanFrame))) {
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) return;
      p.write_dead = true;  // gone for writing; its own frames are still read until end of file
      p.size = 0;
      return;
    }
    ++counters_.deliveries;
    p.head = (p.head + 1) % p.ring.size();
    --p.size;
  }
}

void CanHub::deliver(const CanFrame& frame, const Peer* from) {
  for (auto& up : peers_) {
    Peer& p = *up;
    if (&p == from || p.closed || p.write_dead) continue;
    if (p.size == 0) {  // in order: write directly only when nothing is waiting
      const ssize_t n = ::send(p.fd, &frame, sizeof frame, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n == static_cast<ssize_t>(sizeof frame)) {
        ++counters_.deliveries;
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != ENOBUFS) {
        p.write_dead = true;  // not closed: what it sent before it went is still to be read
        continue;
      }
    }
    if (p.size == p.ring.size()) {
      ++counters_.dropped;
      ++drops_by_number_[p.number];
      continue;
    }
    p.ring[(p.head + p.size) % p.ring.size()] = frame;
    ++p.size;
    ++counters_.queued;
  }
}

void CanHub::readPeer(std::size_t index) {
  Peer& p = *peers_[index];
  // A bounded batch per round, so one chatty peer cannot starve the others' turns.
  for (int i = 0; i < 64 && !p.closed; ++i) {
    CanFrame f;
    const ssize_t n = ::recv(p.fd, &f, sizeof f, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == ECONNRESET) {  // reported once; the frames behind it are read on
        p.write_dead = true;
        continue;
      }
      if (!transient(errno)) p.closed = true;
      return;
    }
    if (n == 0) {
      p.closed = true;
      return;
    }
    if (n != static_cast<ssize_t>(sizeof f) || f.len > CAN_MAX_DLEN) {
      ++counters_.malformed;
      continue;
    }
    ++counters_.frames_in;
    deliver(f, &p);
  }
}

void CanHub::inject(const CanFrame& frame) { deliver(frame, nullptr); }

void CanHub::runOnce(int timeout_ms) {
  std::vector<pollfd>& fds = fds_;  // kept between rounds: no allocation once the peers are known
  fds.clear();
  fds.push_back(pollfd{listen_fd_, POLLIN, 0});
  for (auto& p : peers_) {
    fds.push_back(pollfd{p->fd, static_cast<short>(POLLIN | (p->size && !p->write_dead ? POLLOUT : 0)), 0});
  }
  if (::poll(fds.data(), fds.size(), timeout_ms) < 0) return;
  const std::size_t n = peers_.size();  // peers accepted below join in the next round
  for (std::size_t i = 0; i < n; ++i) {
    const short re = fds[i + 1].revents;
    if ((re & POLLOUT) && !peers_[i]->write_dead) flush(*peers_[i]);
    if (re & (POLLIN | POLLHUP | POLLERR)) readPeer(i);
  }
  if (fds[0].revents & POLLIN) acceptPeers();
  for (std::size_t i = 0; i < peers_.size();) {
    if (peers_[i]->closed) {
      ::close(peers_[i]->fd);
      peers_.erase(peers_.begin() + static_cast<std::ptrdiff_t>(i));
      ++counters_.peers_closed;
    } else {
      ++i;
    }
  }
  peer_count_.store(peers_.size());
}

void CanHub::run() {
  while (!stop_.load()) runOnce(100);
}

std::uint64_t CanHub::droppedFor(std::size_t peer_number) const {
  return peer_number < drops_by_number_.size() ? drops_by_number_[peer_number] : 0;
}

}  // namespace can
}  // namespace active_yoke
