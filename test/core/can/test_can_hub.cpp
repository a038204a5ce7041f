// The virtual bus: delivery to every other peer in order and never back to the sender, a peer that stops
// reading gets its own drops while the others get everything, error-frame injection, malformed datagrams,
// disconnects. The hub runs its poll loop in a thread; peers are CanTransport::open("unix:<path>").
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "active_yoke/core/can/can_hub.h"
#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/error_frame.h"

namespace active_yoke {
namespace can {
namespace {

std::string socketPath(const char* tag) {
  return "/tmp/active_yoke_test_hub_" + std::to_string(::getpid()) + "_" + tag + ".sock";
}

struct RunningHub {
  CanHub hub;
  std::thread thread;
  RunningHub(const std::string& path, std::size_t queue) : hub(path, queue), thread([this] { hub.run(); }) {}
  ~RunningHub() { halt(); }
  void halt() {
    hub.stop();
    if (thread.joinable()) thread.join();
  }
  void waitPeers(std::size_t n) {
    for (int i = 0; i < 2000 && hub.peerCount() != n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_EQ(hub.peerCount(), n);
  }
};

// Sends, retrying while the queue towards the hub is full.
void sendAll(CanTransport& t, const CanFrame& f) {
  for (int i = 0; i < 10000; ++i) {
    if (t.trySend(f) == SendResult::kSent) return;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  FAIL() << "could not send";
}

bool receiveWithin(CanTransport& t, CanFrame& f, int timeout_ms) {
  if (t.receive(f) == ReceiveResult::kFrame) return true;
  return t.waitReadable(timeout_ms) && t.receive(f) == ReceiveResult::kFrame;
}

TEST(CanHub, DeliversToEveryOtherPeerInOrderNeverBack) {
  const std::string path = socketPath("order");
  RunningHub h(path, 4096);
  CanTransport a = CanTransport::open("unix:" + path);
  CanTransport b = CanTransport::open("unix:" + path);
  CanTransport c = CanTransport::open("unix:" + path);
  h.waitPeers(3);
  const int n = 1000;
  int got_b = 0, got_c = 0;
  CanFrame f;
  for (int i = 0; i < n; ++i) {
    sendAll(a, makeFrame(0x181, {std::uint8_t(i), std::uint8_t(i >> 8)}));
    while (b.receive(f) == ReceiveResult::kFrame) {
      ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_b);
      ++got_b;
    }
    while (c.receive(f) == ReceiveResult::kFrame) {
      ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_c);
      ++got_c;
    }
  }
  while (got_b < n && receiveWithin(b, f, 1000)) ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_b++);
  while (got_c < n && receiveWithin(c, f, 1000)) ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_c++);
  EXPECT_EQ(got_b, n);
  EXPECT_EQ(got_c, n);
  // B answers: A and C get it, B does not.
  sendAll(b, makeFrame(0x581, {0x60}));
  ASSERT_TRUE(receiveWithin(a, f, 1000));
  EXPECT_EQ(f.can_id, 0x581u);
  ASSERT_TRUE(receiveWithin(c, f, 1000));
  EXPECT_EQ(f.can_id, 0x581u);
  EXPECT_FALSE(b.waitReadable(50));
  EXPECT_EQ(a.counters().received, 1u);  // never its own 1000 frames
}

TEST(CanHub, ASilentPeerGetsItsOwnDropsAndStallsNobody) {
  const std::string path = socketPath("slow");
  // The queue (1024) covers any burst a reading peer can see (A runs at most one socket, ~280 frames, ahead
  // of the hub); the silent peer's socket (~280) and queue overflow.
  const std::size_t queue = 1024;
  RunningHub h(path, queue);
  CanTransport a = CanTransport::open("unix:" + path);
  CanTransport b = CanTransport::open("unix:" + path);
  CanTransport silent = CanTransport::open("unix:" + path);  // never reads
  h.waitPeers(3);
  const int n = 3000;
  int got_b = 0;
  CanFrame f;
  for (int i = 0; i < n; ++i) {
    sendAll(a, makeFrame(0x181, {std::uint8_t(i), std::uint8_t(i >> 8)}));
    while (b.receive(f) == ReceiveResult::kFrame) {
      ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_b);
      ++got_b;
    }
  }
  while (got_b < n && receiveWithin(b, f, 1000)) ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_b++);
  EXPECT_EQ(got_b, n);
  h.halt();
  EXPECT_EQ(h.hub.droppedFor(1), 0u);  // b
  EXPECT_GT(h.hub.droppedFor(2), 0u);  // the silent one
  EXPECT_EQ(h.hub.counters().dropped, h.hub.droppedFor(2));
  // What the silent peer can still read is the head of the stream, in order, without gaps.
  int got_s = 0;
  while (silent.receive(f) == ReceiveResult::kFrame) {
    ASSERT_EQ(f.data[0] | (f.data[1] << 8), got_s);
    ++got_s;
  }
  EXPECT_GT(got_s, 0);
  // Each frame was read, or is still in the silent peer's full queue, or was dropped for it.
  EXPECT_EQ(static_cast<std::uint64_t>(got_s) + queue + h.hub.droppedFor(2), static_cast<std::uint64_t>(n));
}

TEST(CanHub, InjectsErrorFramesIgnoresMalformedAndForgetsClosedPeers) {
  const std::string path = socketPath("inject");
  RunningHub h(path, 16);
  CanTransport a = CanTransport::open("unix:" + path);
  {
    CanTransport b = CanTransport::open("unix:" + path);
    h.waitPeers(2);
    // A datagram that is not a can_frame (7 bytes) is not forwarded.
    const char junk[7] = {0};
    ASSERT_EQ(::send(b.fd(), junk, sizeof junk, 0), 7);
    sendAll(b, makeFrame(0x701, {0x05}));
    CanFrame f;
    ASSERT_TRUE(receiveWithin(a, f, 1000));
    EXPECT_EQ(f.can_id, 0x701u);  // the junk never arrived
    EXPECT_EQ(a.counters().malformed, 0u);
  }
  h.waitPeers(1);  // b closed
  h.halt();
  EXPECT_EQ(h.hub.counters().malformed, 1u);
  EXPECT_EQ(h.hub.counters().peers_closed, 1u);
  h.hub.inject(makeErrorFrame(CAN_ERR_BUSOFF));  // no thread now: inject writes directly
  CanFrame f;
  ASSERT_TRUE(receiveWithin(a, f, 1000));
  CanErrorInfo e;
  ASSERT_TRUE(decodeErrorFrame(f, e));
  EXPECT_TRUE(e.bus_off);
}

TEST(CanHub, RejectsBadPaths) {
  EXPECT_THROW(CanHub(""), std::invalid_argument);
  EXPECT_THROW(CanHub("/nonexistent_dir/x.sock"), std::runtime_error);
  EXPECT_THROW(CanHub(socketPath("q"), 0), std::invalid_argument);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
