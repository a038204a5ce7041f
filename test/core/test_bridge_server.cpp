// The bridge end to end on a real loopback socket: websocketpp clients in this process against the
// WebSocketServer. The console's files over HTTP on the same port; the handshake's subprotocol; subscribe and
// receive message data byte for byte; a stalled client (a raw socket that never reads) loses its own data while
// a reading client gets every message; malformed and oversized frames over the wire; the token when bound to a
// non-loopback address. No timing margin is asserted: every wait is for an event, with a generous timeout.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <future>
#include <mutex>
#include <thread>

#include <unistd.h>

#include "active_yoke/core/bridge/websocket_server.h"
#include "bridge_test_client.h"

using namespace active_yoke::bridge;
using active_yoke::test::TestClient;
using nlohmann::json;

namespace {

struct Handler : BridgeHandler {
  std::mutex m;
  std::vector<Parameter> sets;
  void setParameters(ClientId, const std::string&, const std::vector<Parameter>& p, const std::string&) override {
    std::lock_guard<std::mutex> l(m);
    sets.insert(sets.end(), p.begin(), p.end());
  }
  void getParameters(ClientId, const std::vector<std::string>&, const std::string&) override {}
  void callService(ClientId, const std::string&, const Service&, uint32_t, const std::string&,
                   const std::vector<uint8_t>&) override {}
  std::size_t setCount() {
    std::lock_guard<std::mutex> l(m);
    return sets.size();
  }
};

// A plain TCP request/answer on the server's port.
std::string httpGet(uint16_t port, const std::string& path) {
  asio::io_context io;
  asio::ip::tcp::socket s(io);
  s.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  const std::string req = "GET " + path + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n";
  asio::write(s, asio::buffer(req));
  std::string out;
  std::error_code ec;
  char buf[4096];
  for (;;) {
    const std::size_t n = s.read_some(asio::buffer(buf), ec);
    out.append(buf, n);
    if (ec) break;
  }
  return out;
}

struct Fixture {
  Handler handler;
  std::unique_ptr<WebSocketServer> server;
  std::string root;
  explicit Fixture(BridgeOptions b = BridgeOptions(), WebSocketServerOptions w = WebSocketServerOptions()) {
    root = ::testing::TempDir() + "bridge_root_" + std::to_string(::getpid());
    std::system(("mkdir -p " + root).c_str());
    std::ofstream(root + "/index.html") << "<html>console</html>";
    w.port = 0;
    w.static_root = root;
    if (b.policy.settable_parameters.empty()) b.policy.settable_parameters = {"/pilot/controller/Ja"};
    server.reset(new WebSocketServer(w, b, &handler));
    server->post([](Bridge& br) { br.addChannel({1, "/pilot/hw/state", "ros1", "active_yoke/YokeState", "float64 x"}); });
    server->start();
  }
  std::string uri(const std::string& query = "") const {
    return "ws://127.0.0.1:" + std::to_string(server->port()) + "/" + query;
  }
};

std::shared_ptr<const std::vector<uint8_t>> payloadOf(uint32_t k, std::size_t size) {
  auto p = std::make_shared<std::vector<uint8_t>>(size, 0);
  for (int i = 0; i < 4 && i < static_cast<int>(size); ++i) (*p)[i] = static_cast<uint8_t>(k >> (8 * i));
  return p;
}

std::size_t subscribers(WebSocketServer& server) {
  std::promise<std::size_t> n;
  server.post([&](Bridge& b) { n.set_value(b.subscriberCount(1)); });
  return n.get_future().get();
}

bool waitSubscribers(WebSocketServer& server, std::size_t n) {
  for (int tries = 0; tries < 4000; ++tries) {
    if (subscribers(server) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace

TEST(BridgeServer, ServesTheConsoleFilesOverHttpOnTheSamePort) {
  Fixture f;
  const std::string ok = httpGet(f.server->port(), "/");
  EXPECT_NE(ok.find("200 OK"), std::string::npos) << ok;
  EXPECT_NE(ok.find("text/html"), std::string::npos);
  EXPECT_NE(ok.find("<html>console</html>"), std::string::npos);
  EXPECT_NE(httpGet(f.server->port(), "/missing.js").find("404"), std::string::npos);
  EXPECT_NE(httpGet(f.server->port(), "/../../etc/passwd").find("400"), std::string::npos);
  EXPECT_NE(httpGet(f.server->port(), "/%2e%2e/etc/passwd").find("400"), std::string::npos);
}

TEST(BridgeServer, RefusesAWebSocketClientWithoutTheSubprotocol) {
  Fixture f;
  TestClient c(f.uri(), /*subprotocol=*/false);
  EXPECT_FALSE(c.waitOpen());
}

TEST(BridgeServer, SubscribeAndReceiveMessageDataByteForByte) {
  Fixture f;
  TestClient c(f.uri());
  ASSERT_TRUE(c.waitOpen());
  const json info = c.waitOp("serverInfo");
  EXPECT_EQ(info["supportedEncodings"], json::array({"ros1"}));
  const json adv = c.waitOp("advertise");
  ASSERT_EQ(adv["channels"][0]["topic"], "/pilot/hw/state");
  c.sendText(R"({"op": "subscribe", "subscriptions": [{"id": 42, "channelId": 1, "maxRateHz": 1000}]})");
  // Once the server has the subscription, 100 numbered messages 1 ms apart.
  ASSERT_TRUE(waitSubscribers(*f.server, 1));
  uint64_t t = 1'000'000'000;
  for (uint32_t k = 0; k < 100; ++k, t += 1'000'000) f.server->publish(1, t, payloadOf(k, 64));
  ASSERT_TRUE(c.waitFor([&] { return c.binaries_.size() >= 100; }));
  for (uint32_t k = 0; k < 100; ++k) {
    const std::string& m = c.binaries_[k];
    ASSERT_EQ(m.size(), 1u + 4 + 8 + 64);
    const uint8_t* p = reinterpret_cast<const uint8_t*>(m.data());
    EXPECT_EQ(p[0], 0x01);
    EXPECT_EQ(readU32(p + 1), 42u);
    EXPECT_EQ(readU64(p + 5), 1'000'000'000ull + k * 1'000'000ull);
    EXPECT_EQ(readU32(p + 13), k);
  }
}

namespace {
// The WebSocket handshake and one masked text frame by hand on a raw socket, which then never reads.
void rawSubscribe(asio::ip::tcp::socket& s, uint16_t port) {
  const std::string req = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                          "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
  asio::write(s, asio::buffer(req));
  asio::streambuf answer;
  asio::read_until(s, answer, "\r\n\r\n");
  std::string head(asio::buffers_begin(answer.data()), asio::buffers_end(answer.data()));
  ASSERT_NE(head.find("101"), std::string::npos) << head;
  const std::string text = R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1,"maxRateHz":1000}]})";
  std::string frame;
  frame.push_back(static_cast<char>(0x81));
  ASSERT_LT(text.size(), 126u);  // the 7-bit length (a longer encoding of a short length is refused)
  frame.push_back(static_cast<char>(0x80 | text.size()));
  const char mask[4] = {1, 2, 3, 4};
  frame.append(mask, 4);
  for (std::size_t i = 0; i < text.size(); ++i) frame.push_back(static_cast<char>(text[i] ^ mask[i % 4]));
  asio::write(s, asio::buffer(frame));
}
}  // namespace

TEST(BridgeServer, AStalledClientDropsItsOwnDataAndNeitherBlocksThePublisherNorTheOtherClient) {
  BridgeOptions b;
  b.queue = ClientQueue::Limits{64, 2u << 20, 1024};
  WebSocketServerOptions w;
  w.send_buffer_limit = 256 * 1024;
  Fixture f(b, w);
  asio::io_context io;
  asio::ip::tcp::socket stalled(io);
  stalled.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), f.server->port()));
  rawSubscribe(stalled, f.server->port());
  TestClient reader(f.uri());
  ASSERT_TRUE(reader.waitOpen());
  reader.sendText(R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 1, "maxRateHz": 1000}]})");
  ASSERT_TRUE(waitSubscribers(*f.server, 2));
  // 64 MB in batches of 16 x 64 kB: far more than the stalled socket's kernel buffers, its send buffer and its
  // queue hold. After each batch wait until the reader has it, so the reader is never behind.
  const std::size_t kSize = 64 * 1024, kBatches = 64, kPerBatch = 16;
  uint64_t t = 0;
  uint32_t k = 0;
  for (std::size_t batch = 0; batch < kBatches; ++batch) {
    const auto before = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < kPerBatch; ++i, ++k, t += 1'000'000) f.server->publish(1, t, payloadOf(k, kSize));
    // publish() only posts: it returns long before 16 x 64 kB could be written anywhere.
    EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(5));
    ASSERT_TRUE(reader.waitFor([&] { return reader.binaries_.size() >= k; }, 60.0)) << "batch " << batch;
  }
  for (uint32_t i = 0; i < k; ++i) {
    ASSERT_EQ(readU32(reinterpret_cast<const uint8_t*>(reader.binaries_[i].data()) + 13), i);
  }
  std::promise<std::pair<uint64_t, uint64_t>> drops;
  f.server->post([&](Bridge& br) {
    const std::vector<ClientId> ids = br.clients();  // in connection order: the stalled socket first
    drops.set_value({br.queue(ids.at(1))->dropped(), br.queue(ids.at(0))->dropped()});
  });
  const auto d = drops.get_future().get();
  EXPECT_EQ(d.first, 0u);
  EXPECT_GT(d.second, 0u);
  EXPECT_GT(f.server->counters().dropped, 0u);
}

TEST(BridgeServer, MalformedAndOversizedFramesOverTheWireAreCountedAndTheConnectionStays) {
  BridgeOptions b;
  b.max_frame_bytes = 4096;
  WebSocketServerOptions w;
  w.hard_frame_limit = 64 * 1024;
  Fixture f(b, w);
  TestClient c(f.uri());
  ASSERT_TRUE(c.waitOpen());
  c.waitOp("advertise");
  const std::size_t n0 = c.textCount();
  c.sendText("this is not json");
  c.sendBinary(std::string("\x02\x01", 2));
  c.sendText(std::string(8000, 'x'));
  ASSERT_TRUE(c.waitFor([&] { return c.texts_.size() >= n0 + 3; }));
  EXPECT_NE(c.text(n0)["message"].get<std::string>().find("not valid JSON"), std::string::npos);
  EXPECT_NE(c.text(n0 + 1)["message"].get<std::string>().find("13-byte header"), std::string::npos);
  EXPECT_NE(c.text(n0 + 2)["message"].get<std::string>().find("max_frame_bytes"), std::string::npos);
  // Still connected and served.
  c.sendText(R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 1, "maxRateHz": 1000}]})");
  ASSERT_TRUE(waitSubscribers(*f.server, 1));
  f.server->publish(1, 5, payloadOf(9, 8));
  ASSERT_TRUE(c.waitFor([&] { return c.binaries_.size() == 1; }));
  // Beyond the hard limit websocketpp closes the connection (1009, message too big); counted, no crash.
  c.sendText(std::string(100 * 1024, 'y'));
  ASSERT_TRUE(c.waitFor([&] { return c.closed_; }));
  EXPECT_EQ(c.close_code_, 1009);
  for (int tries = 0; tries < 2000 && f.server->clientCount() > 0; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const BridgeCounters counters = f.server->counters();
  EXPECT_EQ(counters.malformed, 2u);
  EXPECT_EQ(counters.oversized, 2u);
  // The server still takes new clients.
  TestClient again(f.uri());
  EXPECT_TRUE(again.waitOpen());
}

TEST(BridgeServer, BoundToANonLoopbackAddressControlNeedsTheToken) {
  BridgeOptions b;
  b.policy.bind_address = "0.0.0.0";
  b.policy.token = "tok-21";
  Fixture f(b);
  const std::string set = R"({"op": "setParameters", "parameters": [{"name": "/pilot/controller/Ja", "value": 0.5}]})";
  {
    TestClient anon(f.uri("?token=wrong"));
    ASSERT_TRUE(anon.waitOpen());
    EXPECT_EQ(anon.waitOp("serverInfo")["metadata"]["control"], "false");
    const std::size_t n0 = anon.textCount();
    anon.sendText(set);
    const json refusal = anon.waitOp("status", n0);
    EXPECT_NE(refusal["message"].get<std::string>().find("read-only"), std::string::npos) << refusal.dump();
  }
  EXPECT_EQ(f.handler.setCount(), 0u);
  TestClient owner(f.uri("?token=tok-21"));
  ASSERT_TRUE(owner.waitOpen());
  EXPECT_EQ(owner.waitOp("serverInfo")["metadata"]["control"], "true");
  owner.sendText(set);
  for (int tries = 0; tries < 4000 && f.handler.setCount() == 0; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(f.handler.setCount(), 1u);
}
