// A virtual CAN bus for the unix:<path> transport: a listening AF_UNIX SOCK_SEQPACKET socket; every frame a
// peer sends is delivered to every other connected peer, in order, never back to the sender, as on a real
// bus. A peer that stops reading must not stall the others: frames its socket does not take are kept in its
// own bounded queue, and when that is full they are dropped for that peer alone and counted. A peer that goes
// is read out to end of file before it is forgotten (ECONNRESET is not end of file: see can_hub.cpp), so a
// sender that closes with frames still queued has all of them delivered. Single-threaded
// poll loop; run() until stop() (stop() is async-signal-safe).
#pragma once

#include <poll.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

struct HubCounters {
  std::uint64_t frames_in = 0;       // frames received from peers
  std::uint64_t deliveries = 0;      // frame copies written to peers
  std::uint64_t queued = 0;          // copies that had to wait in a peer's queue
  std::uint64_t dropped = 0;         // copies dropped because a peer's queue was full
  std::uint64_t malformed = 0;       // datagrams that were not one valid 16-byte can_frame (not forwarded)
  std::uint64_t peers_accepted = 0;
  std::uint64_t peers_closed = 0;
};

class CanHub {
 public:
  // path: the socket file (a stale one is replaced); queue_frames: per-peer backlog [frames], >= 1.
  // Throws std::invalid_argument / std::runtime_error naming the path and the failing call.
  explicit CanHub(const std::string& path, std::size_t queue_frames = 4096);
  ~CanHub();
  CanHub(const CanHub&) = delete;
  CanHub& operator=(const CanHub&) = delete;

  // One round: waits up to timeout_ms [ms] for activity, accepts peers, forwards frames, flushes queues.
  void runOnce(int timeout_ms);
  void run();   // runOnce until stop()
  void stop() { stop_.store(true); }

  // Delivers a frame to every peer (e.g. an error frame: fault injection on the virtual bus).
  void inject(const CanFrame& frame);

  std::size_t peerCount() const { return peer_count_.load(); }  // any thread
  const HubCounters& counters() const { return counters_; }
  // Drops of the peer that connected n-th (0-based, in accept order; closed peers keep their numbers).
  std::uint64_t droppedFor(std::size_t peer_number) const;
  const std::string& path() const { return path_; }

 private:
  struct Peer;
  void acceptPeers();
  void readPeer(std::size_t index);
  void deliver(const CanFrame& frame, const Peer* from);
  void flush(Peer& p);

  std::string path_;
  std::size_t queue_frames_;
  int listen_fd_ = -1;
  std::vector<std::unique_ptr<Peer>> peers_;
  std::vector<std::uint64_t> drops_by_number_;
  std::vector<pollfd> fds_;
  HubCounters counters_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> peer_count_{0};
};

}  // namespace can
}  // namespace active_yoke
