// CanTransport over socketpair(AF_UNIX, SOCK_SEQPACKET) (the hub transport's socket type), error-frame
// decoding, the full-TX-queue path, malformed datagrams, and a real vcan0 where the kernel has one.
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/error_frame.h"

namespace active_yoke {
namespace can {
namespace {

struct Pair {
  CanTransport a, b;
  Pair() {
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) != 0) throw std::runtime_error("socketpair");
    a = CanTransport::adopt(sv[0], "a");
    b = CanTransport::adopt(sv[1], "b");
  }
};

TEST(CanFrame, LayoutIsTheKernelCanFrame) {
  EXPECT_EQ(sizeof(CanFrame), 16u);
  EXPECT_EQ(offsetof(CanFrame, can_id), 0u);
  EXPECT_EQ(offsetof(CanFrame, len), 4u);
  EXPECT_EQ(offsetof(CanFrame, data), 8u);
  const CanFrame f = makeFrame(0x181, {0x0A, 0x00, 0xF4, 0x01});
  std::uint8_t raw[16];
  std::memcpy(raw, &f, 16);
  EXPECT_EQ(raw[0], 0x81);  // can_id little-endian on x86
  EXPECT_EQ(raw[1], 0x01);
  EXPECT_EQ(raw[4], 4);
  EXPECT_EQ(raw[8], 0x0A);
  EXPECT_EQ(raw[10], 0xF4);
  EXPECT_EQ(raw[12], 0);  // unused data bytes are zero
  EXPECT_EQ(getU16(f.data + 2), 0x01F4);
}

TEST(CanTransport, CarriesFramesBothWaysWithTimestampsAndCounts) {
  Pair p;
  const CanFrame f = makeFrame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0});
  const std::int64_t before = wallClockMicros();
  ASSERT_EQ(p.a.trySend(f), SendResult::kSent);
  ASSERT_TRUE(p.b.waitReadable(1000));
  CanFrame got;
  std::int64_t t = 0;
  ASSERT_EQ(p.b.receive(got, &t), ReceiveResult::kFrame);
  EXPECT_TRUE(sameFrame(f, got));
  EXPECT_GE(t, before - 1000);  // kernel time may be a touch coarser than ours
  EXPECT_LE(t, wallClockMicros() + 1000);
  EXPECT_EQ(p.b.receive(got), ReceiveResult::kNone);  // non-blocking, empty
  EXPECT_TRUE(p.b.send(makeFrame(0x581, {0x60, 0x60, 0x60, 0, 0, 0, 0, 0})));
  ASSERT_EQ(p.a.receive(got), ReceiveResult::kFrame);
  EXPECT_EQ(got.can_id, 0x581u);
  EXPECT_EQ(p.a.counters().sent, 1u);
  EXPECT_EQ(p.a.counters().received, 1u);
  EXPECT_EQ(p.b.counters().sent, 1u);
  EXPECT_EQ(p.b.counters().received, 1u);
  EXPECT_EQ(p.b.counters().errors(), 0u);
}

TEST(CanTransport, KeepsOrderOfManyFrames) {
  Pair p;
  for (std::uint32_t i = 0; i < 100; ++i) ASSERT_TRUE(p.a.send(makeFrame(0x100 + i, {std::uint8_t(i)})));
  CanFrame got;
  for (std::uint32_t i = 0; i < 100; ++i) {
    ASSERT_EQ(p.b.receive(got), ReceiveResult::kFrame);
    EXPECT_EQ(got.can_id, 0x100 + i);
    EXPECT_EQ(got.data[0], i);
  }
}

TEST(CanTransport, FullTxQueueIsCountedNotFatal) {
  Pair p;
  const CanFrame f = makeFrame(0x201, {1, 2, 3, 4});
  int sent = 0;
  SendResult r = SendResult::kSent;
  while (sent < 100000 && (r = p.a.trySend(f)) == SendResult::kSent) ++sent;
  ASSERT_EQ(r, SendResult::kQueueFull) << "errno " << p.a.counters().last_errno;
  EXPECT_GT(sent, 0);
  EXPECT_EQ(p.a.counters().tx_full, 1u);
  EXPECT_EQ(p.a.counters().sent, static_cast<std::uint64_t>(sent));
  EXPECT_FALSE(p.a.send(f));
  EXPECT_EQ(p.a.counters().tx_full, 2u);
  // The reader drains; the writer works again.
  CanFrame got;
  int read = 0;
  while (p.b.receive(got) == ReceiveResult::kFrame) ++read;
  EXPECT_EQ(read, sent);
  EXPECT_EQ(p.a.trySend(f), SendResult::kSent);
  EXPECT_EQ(p.a.counters().io_errors, 0u);
}

TEST(CanTransport, ErrorFramesAreReceivedAndDecoded) {
  Pair p;
  ASSERT_TRUE(p.a.send(makeErrorFrame(CAN_ERR_BUSOFF)));
  ASSERT_TRUE(p.a.send(makeErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)));
  ASSERT_TRUE(p.a.send(makeErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)));
  ASSERT_TRUE(p.a.send(makeErrorFrame(CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT)));
  ASSERT_TRUE(p.a.send(makeErrorFrame(CAN_ERR_RESTARTED)));
  CanFrame got;
  CanErrorInfo e;
  char text[128];

  ASSERT_EQ(p.b.receive(got), ReceiveResult::kFrame);
  ASSERT_TRUE(decodeErrorFrame(got, e));
  EXPECT_TRUE(e.bus_off);
  EXPECT_TRUE(e.fatal());
  EXPECT_FALSE(e.error_passive);
  EXPECT_STREQ(describeErrorFrame(got, text, sizeof text), "bus-off");

  ASSERT_EQ(p.b.receive(got), ReceiveResult::kFrame);
  ASSERT_TRUE(decodeErrorFrame(got, e));
  EXPECT_TRUE(e.error_passive);
  EXPECT_FALSE(e.bus_off);
  EXPECT_FALSE(e.fatal());
  EXPECT_STREQ(describeErrorFrame(got, text, sizeof text), "error-passive");

  ASSERT_EQ(p.b.receive(got), ReceiveResult::kFrame);
  ASSERT_TRUE(decodeErrorFrame(got, e));
  EXPECT_TRUE(e.rx_overflow);
  EXPECT_FALSE(e.error_passive);

  ASSERT_EQ(p.b.receive(got), ReceiveResult::kFrame);
  ASSERT_TRUE(decodeErrorFrame(got, e));
  EXPECT_TRUE(e.no_ack);
  EXPECT_TRUE(e.tx_timeout);
  EXPECT_TRUE(e.fatal());
  EXPECT_STREQ(describeErrorFrame(got, text, sizeof text), "TX timeout; no ACK (no other node on the bus?)");

  ASSERT_EQ(p.b.receive(got), ReceiveResult::kFrame);
  ASSERT_TRUE(decodeErrorFrame(got, e));
  EXPECT_TRUE(e.restarted);
  EXPECT_FALSE(e.fatal());

  EXPECT_EQ(p.b.counters().error_frames, 5u);
  EXPECT_EQ(p.b.counters().received, 0u);
  EXPECT_FALSE(decodeErrorFrame(makeFrame(0x181, {1}), e));
  // A small buffer is truncated, still terminated.
  char tiny[5];
  describeErrorFrame(makeErrorFrame(CAN_ERR_BUSOFF | CAN_ERR_ACK), tiny, sizeof tiny);
  EXPECT_EQ(std::strlen(tiny), 4u);
}

TEST(CanTransport, MalformedDatagramsAndPeerCloseAreReported) {
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  CanTransport b = CanTransport::adopt(sv[1], "b");
  const char short_dgram[7] = {1, 2, 3, 4, 5, 6, 7};
  ASSERT_EQ(::send(sv[0], short_dgram, sizeof short_dgram, 0), 7);
  char long_dgram[24] = {0};
  ASSERT_EQ(::send(sv[0], long_dgram, sizeof long_dgram, 0), 24);
  CanFrame bad_len = makeFrame(0x181, {1});
  bad_len.len = 12;  // not a classic CAN length
  ASSERT_EQ(::send(sv[0], &bad_len, sizeof bad_len, 0), 16);
  CanFrame got;
  EXPECT_EQ(b.receive(got), ReceiveResult::kMalformed);
  EXPECT_EQ(b.receive(got), ReceiveResult::kMalformed);
  EXPECT_EQ(b.receive(got), ReceiveResult::kMalformed);
  EXPECT_EQ(b.counters().malformed, 3u);
  EXPECT_EQ(b.counters().received, 0u);
  ::close(sv[0]);
  EXPECT_EQ(b.receive(got), ReceiveResult::kClosed);
  EXPECT_EQ(b.trySend(makeFrame(0x80, {})), SendResult::kError);  // EPIPE, no SIGPIPE
  EXPECT_EQ(b.counters().io_errors, 1u);
}

TEST(CanTransport, OpenRejectsBadInterfaceStringsNamingThem) {
  try {
    CanTransport::open("");
    FAIL() << "empty accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("can_interface = ''"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unix:<path>"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CanTransport::open("tcp:1.2.3.4"), std::invalid_argument);
  EXPECT_THROW(CanTransport::open("a_very_long_interface_name0"), std::invalid_argument);
  EXPECT_THROW(CanTransport::open("unix:"), std::invalid_argument);
  try {
    CanTransport::open("unix:/nonexistent/dir/hub.sock");
    FAIL() << "connected to nothing";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("can_hub"), std::string::npos) << e.what();
  }
}

TEST(CanTransport, RealVcan0WhereTheKernelHasIt) {
  CanTransport port;
  try {
    port = CanTransport::open("vcan0");
  } catch (const std::exception& e) {
    std::printf("SKIPPED: no vcan0/AF_CAN in this kernel (%s)\n", e.what());
    GTEST_SKIP() << "SKIPPED: no vcan0/AF_CAN in this kernel";
  }
  CanTransport second = CanTransport::open("vcan0");
  ASSERT_TRUE(port.isSocketCan());
  const CanFrame f = makeFrame(0x080, {});
  ASSERT_EQ(port.trySend(f), SendResult::kSent);
  ASSERT_TRUE(second.waitReadable(1000));
  CanFrame got;
  std::int64_t t = 0;
  ASSERT_EQ(second.receive(got, &t), ReceiveResult::kFrame);
  EXPECT_TRUE(sameFrame(f, got));
  EXPECT_GT(t, 0);
}

}  // namespace
}  // namespace can
}  // namespace active_yoke
