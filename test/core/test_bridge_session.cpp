// The bridge's engine without a transport: bounded per-client queues under a stalled client, per-subscription
// decimation rates, the access policy's refusals and the counting of malformed and oversized frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "active_yoke/core/bridge/bridge.h"

using namespace active_yoke::bridge;
using nlohmann::json;

namespace {

// The suite side, recording what it was asked.
struct RecordingHandler : BridgeHandler {
  std::vector<std::vector<Parameter>> sets;
  std::vector<std::string> calls;
  std::vector<std::string> published;
  std::vector<uint32_t> first, last;
  void onFirstSubscriber(uint32_t c) override { first.push_back(c); }
  void onLastUnsubscribed(uint32_t c) override { last.push_back(c); }
  void setParameters(ClientId, const std::string&, const std::vector<Parameter>& p, const std::string&) override {
    sets.push_back(p);
  }
  void getParameters(ClientId, const std::vector<std::string>&, const std::string&) override {}
  void callService(ClientId, const std::string&, const Service& s, uint32_t, const std::string&,
                   const std::vector<uint8_t>&) override {
    calls.push_back(s.name);
  }
  void clientPublish(const std::string&, const ClientChannel& c, const std::vector<uint8_t>&) override {
    published.push_back(c.topic);
  }
};

// Every frame queued to a client, popped.
std::vector<Frame> take(Bridge& b, ClientId c) {
  std::vector<Frame> out;
  ClientQueue* q = b.queue(c);
  while (!q->empty()) {
    out.push_back(q->front());
    q->pop();
  }
  return out;
}

std::vector<json> texts(const std::vector<Frame>& frames) {
  std::vector<json> out;
  for (const Frame& f : frames) {
    if (!f.binary) out.push_back(json::parse(f.data));
  }
  return out;
}

std::size_t dataFrames(const std::vector<Frame>& frames) {
  std::size_t n = 0;
  for (const Frame& f : frames) n += f.binary && !f.data.empty() && f.data[0] == 0x01;
  return n;
}

BridgeOptions localOptions() {
  BridgeOptions o;
  o.policy.bind_address = "127.0.0.1";
  o.policy.settable_parameters = {"/pilot/controller/Ja", "/coupling/*"};
  o.policy.callable_services = {"/pilot/safety/reset"};
  o.policy.publishable_topics = {"/console/note"};
  o.default_max_rate_hz = 60.0;
  return o;
}

std::string subscribe(uint32_t id, uint32_t channel, double rate = 0.0) {
  json s{{"id", id}, {"channelId", channel}};
  if (rate > 0) s["maxRateHz"] = rate;
  return json{{"op", "subscribe"}, {"subscriptions", {s}}}.dump();
}

}  // namespace

TEST(ClientQueue, KeepsTheNewestDataWithinItsBoundAndCountsTheDropped) {
  ClientQueue q(ClientQueue::Limits{4, 1000, 10});
  q.pushControl("hello", false);
  for (int i = 0; i < 10; ++i) q.pushData("m" + std::to_string(i));
  EXPECT_EQ(q.dataFrames(), 4u);
  EXPECT_EQ(q.dropped(), 6u);
  std::vector<std::string> left;
  while (!q.empty()) {
    left.push_back(q.front().data);
    q.pop();
  }
  EXPECT_EQ(left, (std::vector<std::string>{"hello", "m6", "m7", "m8", "m9"}));  // control kept, oldest data gone
}

TEST(ClientQueue, BoundsBytesToo) {
  ClientQueue q(ClientQueue::Limits{100, 250, 10});
  for (int i = 0; i < 10; ++i) q.pushData(std::string(100, 'a' + i));
  EXPECT_EQ(q.dataFrames(), 2u);  // 2 x 100 <= 250 < 3 x 100
  EXPECT_LE(q.dataBytes(), 250u);
  EXPECT_EQ(q.dropped(), 8u);
  q.pushData(std::string(251, 'z'));  // larger than the whole bound: dropped itself, the rest kept
  EXPECT_EQ(q.dataFrames(), 2u);
  EXPECT_EQ(q.dropped(), 9u);
  EXPECT_EQ(q.front().data[0], 'i');
}

TEST(ClientQueue, ControlFramesOverTheirLimitMarkTheClientOverflowed) {
  ClientQueue q(ClientQueue::Limits{4, 1000, 3});
  for (int i = 0; i < 3; ++i) q.pushControl("c", false);
  EXPECT_FALSE(q.overflowed());
  q.pushControl("c", false);
  EXPECT_TRUE(q.overflowed());
}

TEST(BridgeSession, ConnectSendsServerInfoChannelsAndServices) {
  RecordingHandler h;
  Bridge b(localOptions(), &h);
  b.addChannel({1, "/pilot/hw/state", "ros1", "active_yoke/YokeState", "float64 theta_y"});
  b.addService({3, "/pilot/safety/reset", "std_srvs/Trigger", "", "bool success\nstring message"});
  const ClientId c = b.connect("127.0.0.1:1", "/");
  const std::vector<json> t = texts(take(b, c));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0]["op"], "serverInfo");
  EXPECT_EQ(t[0]["supportedEncodings"], json::array({"ros1"}));
  EXPECT_NE(std::find(t[0]["capabilities"].begin(), t[0]["capabilities"].end(), "services"),
            t[0]["capabilities"].end());
  EXPECT_EQ(t[1]["op"], "advertise");
  EXPECT_EQ(t[1]["channels"][0]["topic"], "/pilot/hw/state");
  EXPECT_EQ(t[1]["channels"][0]["encoding"], "ros1");
  EXPECT_EQ(t[1]["channels"][0]["schema"], "float64 theta_y");
  EXPECT_EQ(t[2]["op"], "advertiseServices");
  // A channel added later is advertised to the connected client.
  b.addChannel({2, "/copilot/hw/state", "ros1", "active_yoke/YokeState", "float64 theta_y"});
  const std::vector<json> later = texts(take(b, c));
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0]["channels"][0]["id"], 2);
  EXPECT_THROW(b.addChannel({2, "/x", "ros1", "x/X", ""}), std::invalid_argument);
}

TEST(BridgeSession, AStalledClientDropsItsOwnOldestDataAndTheOtherGetsEverything) {
  RecordingHandler h;
  BridgeOptions o = localOptions();
  o.queue = ClientQueue::Limits{16, 1u << 20, 100};
  Bridge b(o, &h);
  b.addChannel({1, "/pilot/hw/state", "ros1", "active_yoke/YokeState", ""});
  const ClientId fast = b.connect("127.0.0.1:1", "/"), stalled = b.connect("127.0.0.1:2", "/");
  b.onText(fast, subscribe(10, 1, 1000));
  b.onText(stalled, subscribe(20, 1, 1000));
  EXPECT_EQ(h.first, (std::vector<uint32_t>{1}));  // the suite subscribes once, for the first subscriber
  take(b, fast);
  take(b, stalled);
  std::size_t fast_received = 0;
  uint64_t last_t = 0;
  for (uint64_t k = 0; k < 1000; ++k) {
    const uint8_t payload[4] = {uint8_t(k), uint8_t(k >> 8), 0, 0};
    b.publish(1, k * 1000000ull, payload, sizeof payload);
    for (const Frame& f : take(b, fast)) {  // the fast client reads everything as it comes
      ++fast_received;
      last_t = readU64(reinterpret_cast<const uint8_t*>(f.data.data()) + 5);
    }
  }
  EXPECT_EQ(fast_received, 1000u);
  EXPECT_EQ(last_t, 999000000ull);
  EXPECT_EQ(b.queue(fast)->dropped(), 0u);
  // The stalled one holds its 16 newest and counted the rest as dropped.
  EXPECT_EQ(b.queue(stalled)->dataFrames(), 16u);
  EXPECT_EQ(b.queue(stalled)->dropped(), 1000u - 16u);
  EXPECT_EQ(b.counters().dropped, 1000u - 16u);
  const std::vector<Frame> held = take(b, stalled);
  EXPECT_EQ(readU64(reinterpret_cast<const uint8_t*>(held.front().data.data()) + 5), 984000000ull);
  EXPECT_EQ(readU32(reinterpret_cast<const uint8_t*>(held.front().data.data()) + 1), 20u);  // its subscription id
  b.disconnect(fast);
  EXPECT_TRUE(h.last.empty());
  b.disconnect(stalled);
  EXPECT_EQ(h.last, (std::vector<uint32_t>{1}));
}

// A 1 kHz topic with jittered stamps for 1 s: the count each subscription receives.
namespace {
std::size_t receivedIn1s(double max_rate_hz, double source_hz = 1000.0, double default_rate = 60.0) {
  RecordingHandler h;
  BridgeOptions o = localOptions();
  o.default_max_rate_hz = default_rate;
  o.queue = ClientQueue::Limits{100000, 1u << 30, 100};
  Bridge b(o, &h);
  b.addChannel({1, "/t", "ros1", "x/X", ""});
  const ClientId c = b.connect("127.0.0.1:1", "/");
  b.onText(c, subscribe(1, 1, max_rate_hz));
  take(b, c);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int64_t> jitter(-200000, 200000);  // +-0.2 ms
  const int64_t period = static_cast<int64_t>(1e9 / source_hz);
  const int64_t t0 = 5'000'000'000;  // bucket-aligned start
  for (int64_t k = 0; t0 + k * period < t0 + 1'000'000'000; ++k) {
    const int64_t t = t0 + k * period + (k == 0 ? 0 : jitter(rng));
    const uint8_t p = 0;
    b.publish(1, static_cast<uint64_t>(t), &p, 1);
  }
  return dataFrames(take(b, c));
}
}  // namespace

TEST(BridgeSession, DecimatesA1kHzTopicToTheRequestedRate) {
  // A 1 s window spans `rate` buckets, or rate + 1 when it does not start on a bucket boundary (1/60 s).
  const std::size_t at60 = receivedIn1s(0.0);  // the server's default
  EXPECT_TRUE(at60 == 60u || at60 == 61u) << at60;
  EXPECT_EQ(receivedIn1s(30.0), 30u);  // 5 s is a whole number of 1/30 s: aligned
  EXPECT_EQ(receivedIn1s(100.0), 100u);
  EXPECT_EQ(receivedIn1s(0.0, 1000.0, 25.0), 25u);
  EXPECT_EQ(receivedIn1s(1000.0), 1000u);  // asking 1 kHz or more: every message, jitter or not
  EXPECT_EQ(receivedIn1s(5000.0), 1000u);
  EXPECT_EQ(receivedIn1s(30.0, 10.0), 10u);  // a slower topic passes whole
  const std::size_t at500 = receivedIn1s(500.0);  // 2 ms buckets of a jittered 1 kHz source
  EXPECT_GE(at500, 450u);
  EXPECT_LE(at500, 501u);
}

TEST(Decimator, OnePerBucketAndStartsOverWhenTimeGoesBack) {
  Decimator d(10.0);  // 100 ms buckets
  EXPECT_TRUE(d.accept(0));
  EXPECT_FALSE(d.accept(99'999'999));
  EXPECT_TRUE(d.accept(100'000'000));
  EXPECT_TRUE(d.accept(5'000'000));  // a restarted clock: a new bucket
  EXPECT_FALSE(d.accept(6'000'000));
  Decimator all(0.0);
  EXPECT_TRUE(all.accept(1));
  EXPECT_TRUE(all.accept(1));
}

TEST(AccessPolicy, LoopbackTokensAndPatterns) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "localhost", "::1", "[::1]", "::ffff:127.0.0.1", "LOCALHOST"}) {
    EXPECT_TRUE(isLoopbackAddress(h)) << h;
  }
  for (const char* h : {"0.0.0.0", "192.168.1.2", "128.0.0.1", "127.0.0", "127.0.0.1.5", "127.0.0.256", "::", "",
                        "localhost.evil.com", "1127.0.0.1"}) {
    EXPECT_FALSE(isLoopbackAddress(h)) << h;
  }
  EXPECT_EQ(tokenFromResource("/?token=abc"), "abc");
  EXPECT_EQ(tokenFromResource("/ws?x=1&token=a%2Fb&y=2"), "a/b");
  EXPECT_EQ(tokenFromResource("/?tokens=abc"), "");
  EXPECT_EQ(tokenFromResource("/"), "");
  EXPECT_TRUE(tokensEqual("secret", "secret"));
  EXPECT_FALSE(tokensEqual("secret", "secreT"));
  EXPECT_FALSE(tokensEqual("secret", "secret2"));
  EXPECT_FALSE(tokensEqual("", "x"));
  EXPECT_TRUE(matchesPattern("/coupling/Kc", "/coupling/*"));
  EXPECT_FALSE(matchesPattern("/couplingX", "/coupling/*"));
  EXPECT_FALSE(matchesPattern("/pilot/controller/Ja2", "/pilot/controller/Ja"));
}

TEST(AccessPolicy, NothingMayPublishCommandsVerdictsCouplingTorquesOrTheClock) {
  for (const char* t : {"/pilot/hw/command", "hw/command", "/copilot/safety/verdict", "/pilot/coupling/torque",
                        "/a/b/hw/command", "/clock"}) {
    EXPECT_TRUE(isForbiddenPublication(t, "")) << t;
  }
  EXPECT_FALSE(isForbiddenPublication("/pilot/hw/commander", ""));
  EXPECT_TRUE(isForbiddenPublication("/console/note", "active_yoke/MotorCommand"));
  AccessPolicy p;
  p.publishable_topics = {"/pilot/hw/command"};
  EXPECT_NE(p.validate().find("no client may publish"), std::string::npos);  // cannot even be configured
  EXPECT_FALSE(p.mayPublish("/pilot/hw/command", "active_yoke/MotorCommand"));
  AccessPolicy open;
  open.bind_address = "0.0.0.0";
  EXPECT_TRUE(open.tokenRequired());
  EXPECT_NE(open.validate().find("token"), std::string::npos);
  BridgeOptions o;
  o.policy = open;
  EXPECT_THROW(Bridge(o, nullptr), std::invalid_argument);
}

TEST(BridgeSession, ControlsOutsideTheAllowListAreRefusedAndNeverReachTheSuite) {
  RecordingHandler h;
  Bridge b(localOptions(), &h);
  b.addService({3, "/pilot/safety/reset", "std_srvs/Trigger", "", ""});
  b.addService({4, "/pilot/hw/set_anything", "std_srvs/Trigger", "", ""});
  const ClientId c = b.connect("127.0.0.1:1", "/");
  take(b, c);
  b.onText(c, R"({"op": "setParameters", "parameters": [{"name": "/pilot/controller/Ja", "value": 0.5},
      {"name": "/pilot/hardware/auto_enable", "value": true}], "id": "r1"})");
  ASSERT_EQ(h.sets.size(), 1u);
  ASSERT_EQ(h.sets[0].size(), 1u);  // only the allowed one went on
  EXPECT_EQ(h.sets[0][0].name, "/pilot/controller/Ja");
  std::vector<json> t = texts(take(b, c));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0]["level"], 2);
  EXPECT_NE(t[0]["message"].get<std::string>().find("/pilot/hardware/auto_enable"), std::string::npos);

  // A client advertising the motor command topic (whatever its type) is refused; so is publishing on it.
  b.onText(c, R"({"op": "advertise", "channels": [{"id": 9, "topic": "/pilot/hw/command", "encoding": "ros1",
      "schemaName": "active_yoke/MotorCommand"}]})");
  b.onText(c, R"({"op": "advertise", "channels": [{"id": 8, "topic": "/console/note", "encoding": "ros1",
      "schemaName": "active_yoke/CouplingTorque"}]})");
  b.onText(c, R"({"op": "advertise", "channels": [{"id": 7, "topic": "/console/note", "encoding": "ros1",
      "schemaName": "std_msgs/String"}]})");
  const std::string pub9("\x01\x09\x00\x00\x00xx", 7), pub8("\x01\x08\x00\x00\x00xx", 7),
      pub7("\x01\x07\x00\x00\x00xx", 7);
  b.onBinary(c, reinterpret_cast<const uint8_t*>(pub9.data()), pub9.size());
  b.onBinary(c, reinterpret_cast<const uint8_t*>(pub8.data()), pub8.size());
  b.onBinary(c, reinterpret_cast<const uint8_t*>(pub7.data()), pub7.size());
  EXPECT_EQ(h.published, (std::vector<std::string>{"/console/note"}));  // only the allowed String
  t = texts(take(b, c));
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NE(t[0]["message"].get<std::string>().find("never"), std::string::npos);

  // Services: only the allow-listed one is called.
  const std::string call3("\x02\x03\x00\x00\x00\x01\x00\x00\x00\x04\x00\x00\x00ros1", 17);
  const std::string call4("\x02\x04\x00\x00\x00\x02\x00\x00\x00\x04\x00\x00\x00ros1", 17);
  b.onBinary(c, reinterpret_cast<const uint8_t*>(call3.data()), call3.size());
  b.onBinary(c, reinterpret_cast<const uint8_t*>(call4.data()), call4.size());
  EXPECT_EQ(h.calls, (std::vector<std::string>{"/pilot/safety/reset"}));
  t = texts(take(b, c));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0]["op"], "serviceCallFailure");
  EXPECT_EQ(t[0]["callId"], 2);
  // auto_enable, advertising hw/command and a CouplingTorque, publishing on both, calling set_anything.
  EXPECT_EQ(b.counters().refused, 6u);
}

TEST(BridgeSession, WithoutTheTokenAClientBoundElsewhereIsReadOnly) {
  RecordingHandler h;
  BridgeOptions o = localOptions();
  o.policy.bind_address = "0.0.0.0";
  o.policy.token = "s3cret";
  Bridge b(o, &h);
  b.addChannel({1, "/pilot/hw/state", "ros1", "active_yoke/YokeState", ""});
  b.addService({3, "/pilot/safety/reset", "std_srvs/Trigger", "", ""});
  const ClientId anon = b.connect("10.0.0.2:1", "/"), wrong = b.connect("10.0.0.3:1", "/?token=guess"),
                 owner = b.connect("10.0.0.4:1", "/?token=s3cret");
  EXPECT_FALSE(b.hasControl(anon));
  EXPECT_FALSE(b.hasControl(wrong));
  EXPECT_TRUE(b.hasControl(owner));
  const std::vector<json> hello = texts(take(b, anon));
  EXPECT_EQ(hello[0]["metadata"]["control"], "false");
  EXPECT_NE(hello[1]["message"].get<std::string>().find("read-only"), std::string::npos);
  take(b, wrong);
  take(b, owner);
  const std::string set = R"({"op": "setParameters", "parameters": [{"name": "/pilot/controller/Ja", "value": 0.5}]})";
  const std::string call("\x02\x03\x00\x00\x00\x01\x00\x00\x00\x04\x00\x00\x00ros1", 17);
  for (ClientId c : {anon, wrong}) {
    b.onText(c, set);
    b.onBinary(c, reinterpret_cast<const uint8_t*>(call.data()), call.size());
    const std::vector<json> t = texts(take(b, c));
    ASSERT_EQ(t.size(), 2u);
    EXPECT_NE(t[0]["message"].get<std::string>().find("read-only"), std::string::npos);
    EXPECT_EQ(t[1]["op"], "serviceCallFailure");
  }
  EXPECT_TRUE(h.sets.empty());
  EXPECT_TRUE(h.calls.empty());
  // Read-only clients still see the data.
  b.onText(anon, subscribe(1, 1, 1000));
  const uint8_t p = 7;
  b.publish(1, 1, &p, 1);
  EXPECT_EQ(dataFrames(take(b, anon)), 1u);
  b.onText(owner, set);
  b.onBinary(owner, reinterpret_cast<const uint8_t*>(call.data()), call.size());
  EXPECT_EQ(h.sets.size(), 1u);
  EXPECT_EQ(h.calls.size(), 1u);
}

TEST(BridgeSession, MalformedAndOversizedFramesAreCountedAndAnswered) {
  RecordingHandler h;
  BridgeOptions o = localOptions();
  o.max_frame_bytes = 1024;
  Bridge b(o, &h);
  b.addChannel({1, "/t", "ros1", "x/X", ""});
  const ClientId c = b.connect("127.0.0.1:1", "/");
  take(b, c);
  b.onText(c, "{{{");
  b.onText(c, R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 99}]})");  // no such channel
  b.onText(c, R"({"op": "unsubscribe", "subscriptionIds": [5]})");                         // no such subscription
  b.onText(c, subscribe(1, 1));
  b.onText(c, subscribe(1, 1));  // id in use
  const uint8_t junk[] = {0x7f, 1, 2};
  b.onBinary(c, junk, sizeof junk);
  EXPECT_EQ(b.counters().malformed, 5u);
  b.onText(c, std::string(2000, ' '));
  const std::vector<uint8_t> big(4096, 1);
  b.onBinary(c, big.data(), big.size());
  EXPECT_EQ(b.counters().oversized, 2u);
  const std::vector<json> t = texts(take(b, c));
  ASSERT_EQ(t.size(), 7u);
  for (const json& j : t) EXPECT_EQ(j["level"], 2) << j.dump();
  EXPECT_NE(t[5]["message"].get<std::string>().find("max_frame_bytes = 1024"), std::string::npos);
  EXPECT_EQ(b.subscriberCount(1), 1u);  // the good subscription stands
}

// The gate where the messages arrive (SourceGate) against the brute-force oracle: for clients of several rates,
// what each client's decimator accepts from the gated stream equals what it accepts from the whole stream, on a
// jittered 1 kHz source whose clock restarts once.
TEST(SourceGate, ChangesNothingOfWhatEachClientAccepts) {
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> jitter_us(-400, 400);
  std::vector<uint64_t> stamps;
  for (int k = 0; k < 20000; ++k) {
    const int64_t base = (k < 12000 ? k : k - 11000) * 1'000'000LL + 5'000'000'000LL;  // restart at k = 12000
    stamps.push_back(static_cast<uint64_t>(base + 1000LL * jitter_us(rng)));
  }
  for (const std::vector<double>& rates : std::vector<std::vector<double>>{
           {60.0}, {60.0, 60.0}, {60.0, 25.0}, {7.0, 60.0, 333.0}, {45.0, 60.0}, {0.0, 60.0}}) {
    std::vector<uint64_t> periods;
    for (double r : rates) periods.push_back(Decimator(r).periodNs());
    SourceGate gate;
    gate.setPeriods(periods);
    std::vector<Decimator> whole, gated;
    for (double r : rates) whole.emplace_back(r), gated.emplace_back(r);
    std::vector<std::vector<uint64_t>> got_whole(rates.size()), got_gated(rates.size());
    std::size_t passed = 0;
    for (uint64_t t : stamps) {
      for (std::size_t i = 0; i < rates.size(); ++i) {
        if (whole[i].accept(t)) got_whole[i].push_back(t);
      }
      if (!gate.accept(t)) continue;
      ++passed;
      for (std::size_t i = 0; i < rates.size(); ++i) {
        if (gated[i].accept(t)) got_gated[i].push_back(t);
      }
    }
    for (std::size_t i = 0; i < rates.size(); ++i) {
      EXPECT_EQ(got_gated[i], got_whole[i]) << "rate " << rates[i] << " of " << rates.size() << " clients";
      EXPECT_GT(got_whole[i].size(), 0u);
    }
    const bool takes_all = std::find(rates.begin(), rates.end(), 0.0) != rates.end();
    if (takes_all) EXPECT_EQ(passed, stamps.size());
    else EXPECT_LT(passed, stamps.size() / 2) << "the gate thins a 1 kHz stream";
  }
  SourceGate closed;
  EXPECT_FALSE(closed.open());
  EXPECT_FALSE(closed.accept(1));
}

// The periods the suite side's gate needs follow the subscriptions: distinct, per channel, empty once none is left.
TEST(BridgeSession, TellsTheSuiteTheDecimationPeriodsOfEachChannel) {
  struct PeriodHandler : RecordingHandler {
    std::vector<std::pair<uint32_t, std::vector<uint64_t>>> periods;
    void onChannelPeriods(uint32_t c, const std::vector<uint64_t>& p) override { periods.emplace_back(c, p); }
  } h;
  Bridge b(localOptions(), &h);
  b.addChannel(Channel{1, "/pilot/hw/state", "ros1", "active_yoke/YokeState", "uint64 cycle"});
  b.addChannel(Channel{2, "/copilot/hw/state", "ros1", "active_yoke/YokeState", "uint64 cycle"});
  const ClientId a = b.connect("127.0.0.1:1", "/"), c = b.connect("127.0.0.1:2", "/");
  const uint64_t p60 = Decimator(60.0).periodNs(), p25 = Decimator(25.0).periodNs();
  b.onText(a, subscribe(1, 1));  // the default 60 Hz
  b.onText(c, subscribe(7, 1, 25.0));
  b.onText(c, subscribe(8, 1, 60.0));
  b.onText(c, subscribe(9, 2, 5000.0));  // every message
  ASSERT_EQ(h.periods.size(), 4u);
  EXPECT_EQ(h.periods[0], (std::pair<uint32_t, std::vector<uint64_t>>{1, {p60}}));
  EXPECT_EQ(h.periods[1], (std::pair<uint32_t, std::vector<uint64_t>>{1, {p60, p25}}));  // ascending periods
  EXPECT_EQ(h.periods[2].second, (std::vector<uint64_t>{p60, p25}));
  EXPECT_EQ(h.periods[3], (std::pair<uint32_t, std::vector<uint64_t>>{2, {0}}));
  EXPECT_EQ(b.channelPeriods(1), (std::vector<uint64_t>{p60, p25}));
  b.disconnect(c);
  EXPECT_EQ(b.channelPeriods(1), (std::vector<uint64_t>{p60}));
  EXPECT_TRUE(b.channelPeriods(2).empty());
  EXPECT_EQ(h.periods.back(), (std::pair<uint32_t, std::vector<uint64_t>>{2, {}}));
  b.disconnect(a);
  EXPECT_TRUE(b.channelPeriods(1).empty());
}
