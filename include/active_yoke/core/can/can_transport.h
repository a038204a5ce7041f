// A CAN port over one file descriptor, opened from the `can_interface` string:
//   "can0", "vcan0", ...   SocketCAN CAN_RAW bound to that interface, error frames on (defaultErrorMask()),
//                          kernel receive timestamps (SO_TIMESTAMP) and the kernel's drop count (SO_RXQ_OVFL);
//   "unix:<path>"          an AF_UNIX SOCK_SEQPACKET socket connected to a can_hub listening at <path>, one
//                          16-byte struct can_frame per datagram.
// All I/O is non-blocking and allocation-free: a full TX queue (EAGAIN/ENOBUFS) is counted and reported, never
// waited on; the per-cycle caller decides what a lost frame means.
#pragma once

#include <cstdint>
#include <string>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

struct CanCounters {
  std::uint64_t sent = 0;          // frames written
  std::uint64_t received = 0;      // data/remote frames read (error frames not included)
  std::uint64_t error_frames = 0;  // error frames read (bus-off, error-passive, ...)
  std::uint64_t tx_full = 0;       // writes refused because the TX queue was full (EAGAIN/ENOBUFS)
  std::uint64_t io_errors = 0;     // other failed reads/writes (errno kept in last_errno)
  std::uint64_t malformed = 0;     // datagrams that were not exactly one 16-byte can_frame
  std::uint64_t rx_dropped = 0;    // frames the kernel dropped for a full socket receive queue (SO_RXQ_OVFL)
  int last_errno = 0;
  std::uint64_t errors() const { return error_frames + io_errors + malformed; }
};

enum class SendResult { kSent, kQueueFull, kError };
enum class ReceiveResult {
  kFrame,      // one frame (data, remote or error frame) in `frame`
  kNone,       // nothing to read now
  kMalformed,  // a datagram of the wrong size was read and discarded (counted)
  kClosed,     // the peer (hub) closed the connection
  kError       // read failed (errno in counters().last_errno)
};

class CanTransport : public FrameSink {
 public:
  // Throws std::invalid_argument for a malformed string (naming can_interface, its value and the allowed
  // forms) and std::runtime_error naming the failing call and errno text (no such interface, no AF_CAN, no hub).
  static CanTransport open(const std::string& can_interface);
  // Takes ownership of an already connected datagram fd (a socketpair end in tests); made non-blocking.
  static CanTransport adopt(int fd, const std::string& name);

  CanTransport() = default;
  CanTransport(CanTransport&& other) noexcept;
  CanTransport& operator=(CanTransport&& other) noexcept;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  ~CanTransport() override;

  SendResult trySend(const CanFrame& frame);
  bool send(const CanFrame& frame) override { return trySend(frame) == SendResult::kSent; }

  // Non-blocking. `timestamp_us`: receive time [us since the Unix epoch], from the kernel when it gives one
  // (SO_TIMESTAMP), else the CLOCK_REALTIME time of the read.
  ReceiveResult receive(CanFrame& frame, std::int64_t* timestamp_us = nullptr);

  // Waits at most timeout_ms [ms] (0: just checks, -1: forever) until a frame can be read. For the receive
  // deadline inside a cycle and for off-cycle threads; never called with a lock held.
  bool waitReadable(int timeout_ms) const;

  bool isOpen() const { return fd_ >= 0; }
  bool isSocketCan() const { return socketcan_; }
  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  const CanCounters& counters() const { return counters_; }
  void close();

 private:
  CanTransport(int fd, std::string name, bool socketcan);
  int fd_ = -1;
  std::string name_;
  bool socketcan_ = false;
  CanCounters counters_;
};

// Current CLOCK_REALTIME [us since the Unix epoch].
std::int64_t wallClockMicros();

}  // namespace can
}  // namespace active_yoke
