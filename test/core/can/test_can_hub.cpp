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

// Issue 18 item 5: a sender that closes with frames still queued towards the hub, while the hub also has frames
// for it that it never read. Linux then sets ECONNRESET on the hub's end (unix_release_sock: the closing peer
// left unread data): the next recv or send on it returns ECONNRESET once, and the sender's frames are still in
// the queue behind it. A hub that takes ECONNRESET for end of file loses them. Stepped by hand (no thread):
// every frame is in the kernel before the hub looks, so the test does not depend on timing.
TEST(CanHub, ASenderThatClosesWithFramesQueuedHasEveryFrameDelivered) {
  const std::string path = socketPath("reset");
  CanHub hub(path, 4096);
  CanTransport noisy = CanTransport::open("unix:" + path);
  CanTransport receiver = CanTransport::open("unix:" + path);
  CanTransport sender = CanTransport::open("unix:" + path);
  for (int i = 0; i < 100 && hub.peerCount() != 3; ++i) hub.runOnce(10);
  ASSERT_EQ(hub.peerCount(), 3u);
  // The bus is busy: the hub gives the sender frames it never reads.
  for (int i = 0; i < 50; ++i) ASSERT_EQ(noisy.trySend(makeFrame(0x080, {std::uint8_t(i)})), SendResult::kSent);
  for (int i = 0; i < 10; ++i) hub.runOnce(0);
  // The sender writes its burst and closes before the hub has read any of it.
  int sent = 0;
  while (sent < 200 && sender.trySend(makeFrame(0x181, {std::uint8_t(sent), std::uint8_t(sent >> 8)})) ==
                           SendResult::kSent) {
    ++sent;
  }
  ASSERT_GE(sent, 100);
  sender.close();
  // Still under load: more noise while the hub drains.
  int got = 0, noise = 0;
  CanFrame f;
  for (int round = 0; round < 400; ++round) {
    if (round < 100) (void)noisy.trySend(makeFrame(0x080, {0xEE}));
    hub.runOnce(0);
    while (receiver.receive(f) == ReceiveResult::kFrame) {
      if (f.can_id == 0x181u) {
        ASSERT_EQ(f.data[0] | (f.data[1] << 8), got);
        ++got;
      } else {
        ++noise;
      }
    }
    CanFrame drop;
    while (noisy.receive(drop) == ReceiveResult::kFrame) {
    }
  }
  EXPECT_EQ(got, sent) << "frames of the closed sender lost";
  EXPECT_GT(noise, 50);
  EXPECT_EQ(hub.peerCount(), 2u);  // the sender is forgotten once read out
  EXPECT_EQ(hub.counters().peers_closed, 1u);
}

// The same with the hub in its own thread: 20 short-lived senders, each 50 frames and gone, while a chatty
// peer loads the bus; the receiver gets every frame of every sender.
TEST(CanHub, ShortLivedSendersUnderLoadLoseNothing) {
  const std::string path = socketPath("shortlived");
  RunningHub h(path, 4096);
  CanTransport noisy = CanTransport::open("unix:" + path);
  CanTransport receiver = CanTransport::open("unix:" + path);
  h.waitPeers(2);
  int expected = 0, got = 0;
  CanFrame f;
  auto drain = [&] {
    while (receiver.receive(f) == ReceiveResult::kFrame) {
      if (f.can_id == 0x181u) ++got;
    }
    while (noisy.receive(f) == ReceiveResult::kFrame) {
    }
  };
  for (int s = 0; s < 20; ++s) {
    CanTransport sender = CanTransport::open("unix:" + path);
    h.waitPeers(3);
    for (int i = 0; i < 20; ++i) (void)noisy.trySend(makeFrame(0x080, {0xEE}));
    for (int i = 0; i < 50; ++i) {
      sendAll(sender, makeFrame(0x181, {std::uint8_t(i)}));
      ++expected;
    }
    sender.close();
    h.waitPeers(2);
    drain();
  }
  for (int i = 0; i < 2000 && got < expected; ++i) {
    receiver.waitReadable(1);
    drain();
  }
  EXPECT_EQ(got, expected);
}

TEST(CanHub, RejectsBadPaths) {
  EXPECT_THROW(CanHub(""), std::invalid_argument);
  EXPECT_THROW(CanHub("/nonexistent_dir/x.sock"), std::runtime_error);
  EXPECT_THROW(CanHub(socketPath("q"), 0), std::invalid_argument);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
