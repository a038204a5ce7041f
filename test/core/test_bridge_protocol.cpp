// The Foxglove WebSocket protocol's frames against the examples of the published spec
// (github.com/foxglove/ws-protocol, docs/spec.md) and hand-computed byte layouts; malformed input is refused with
// a reason, never a throw.
#include <gtest/gtest.h>

#include <random>

#include "active_yoke/core/bridge/protocol.h"

using namespace active_yoke::bridge;
using nlohmann::json;

TEST(BridgeProtocol, ServerInfoMatchesTheSpecExample) {
  ServerInfo info;
  info.name = "example server";
  info.capabilities = {"clientPublish", "time"};
  info.supported_encodings = {"json"};
  info.metadata = {{"key", "value"}};
  info.session_id = "1675789422160";
  const json spec = json::parse(R"({"op": "serverInfo", "name": "example server",
      "capabilities": ["clientPublish", "time"], "supportedEncodings": ["json"],
      "metadata": {"key": "value"}, "sessionId": "1675789422160"})");
  EXPECT_EQ(json::parse(encodeServerInfo(info)), spec);
}

TEST(BridgeProtocol, AdvertiseStatusUnadvertiseMatchTheSpecExamples) {
  Channel c{1, "foo", "json", "ExampleMsg", "{\"type\": \"object\"}"};
  EXPECT_EQ(json::parse(encodeAdvertise({c})), json::parse(R"({"op": "advertise", "channels": [{"id": 1,
      "topic": "foo", "encoding": "json", "schemaName": "ExampleMsg", "schema": "{\"type\": \"object\"}"}]})"));
  EXPECT_EQ(json::parse(encodeUnadvertise({1, 2})), json::parse(R"({"op": "unadvertise", "channelIds": [1, 2]})"));
  EXPECT_EQ(json::parse(encodeStatus(StatusLevel::Error, "Something went wrong")),
            json::parse(R"({"op": "status", "level": 2, "message": "Something went wrong"})"));
  EXPECT_EQ(json::parse(encodeParameterValues({{"/int_param", 3}, {"/float_param", 4.1}}, "request-123")),
            json::parse(R"({"op": "parameterValues", "parameters": [{"name": "/int_param", "value": 3},
                {"name": "/float_param", "value": 4.1}], "id": "request-123"})"));
  EXPECT_EQ(json::parse(encodeServiceCallFailure(1, 2, "Service does not exist")),
            json::parse(R"({"op": "serviceCallFailure", "serviceId": 1, "callId": 2,
                "message": "Service does not exist"})"));
  const json services = json::parse(encodeAdvertiseServices({{7, "/pilot/safety/reset", "std_srvs/Trigger", "",
                                                              "bool success\nstring message"}}));
  EXPECT_EQ(services["op"], "advertiseServices");
  EXPECT_EQ(services["services"][0]["id"], 7);
  EXPECT_EQ(services["services"][0]["type"], "std_srvs/Trigger");
  EXPECT_EQ(services["services"][0]["responseSchema"], "bool success\nstring message");
}

TEST(BridgeProtocol, MessageDataIsOpcodeSubscriptionTimestampPayloadLittleEndian) {
  const uint8_t payload[] = {0xaa, 0xbb};
  const std::string f = encodeMessageData(0x05, 0x0102030405060708ull, payload, 2);
  const std::string expected("\x01\x05\x00\x00\x00\x08\x07\x06\x05\x04\x03\x02\x01\xaa\xbb", 15);
  EXPECT_EQ(f, expected);
  EXPECT_EQ(encodeTime(1), std::string("\x02\x01\x00\x00\x00\x00\x00\x00\x00", 9));
  const uint8_t r[] = {0x01};
  EXPECT_EQ(encodeServiceCallResponse(1, 0x0100, "ros1", r, 1),
            std::string("\x03\x01\x00\x00\x00\x00\x01\x00\x00\x04\x00\x00\x00ros1\x01", 18));
}

TEST(BridgeProtocol, DecodesTheSpecsClientExamples) {
  Decoded d = decodeClientText(
      R"({"op": "subscribe", "subscriptions": [{"id": 0, "channelId": 3}, {"id": 1, "channelId": 5}]})");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.op, ClientOp::Subscribe);
  ASSERT_EQ(d.message.subscriptions.size(), 2u);
  EXPECT_EQ(d.message.subscriptions[1].id, 1u);
  EXPECT_EQ(d.message.subscriptions[1].channel_id, 5u);
  EXPECT_EQ(d.message.subscriptions[1].max_rate_hz, 0.0);

  d = decodeClientText(R"({"op": "unsubscribe", "subscriptionIds": [0, 1]})");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.ids, (std::vector<uint32_t>{0, 1}));

  d = decodeClientText(
      R"({"op": "advertise", "channels": [{"id": 2, "topic": "foo", "encoding": "json", "schemaName": "ExampleMsg"}]})");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.op, ClientOp::Advertise);
  EXPECT_EQ(d.message.channels[0].topic, "foo");
  EXPECT_EQ(d.message.channels[0].schema_name, "ExampleMsg");

  d = decodeClientText(R"({"op": "getParameters", "parameterNames": ["/int_param", "/float_param"], "id": "request-123"})");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.parameter_names[1], "/float_param");
  EXPECT_EQ(d.message.request_id, "request-123");

  d = decodeClientText(R"({"op": "setParameters", "parameters": [{"name": "/int_param", "value": 3},
      {"name": "/float_param", "value": 4.1}], "id": "request-456"})");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.parameters[1].value.get<double>(), 4.1);
  EXPECT_EQ(d.message.request_id, "request-456");

  d = decodeClientText(R"({"op": "subscribe", "subscriptions": [{"id": 4, "channelId": 1, "maxRateHz": 200}]})");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.subscriptions[0].max_rate_hz, 200.0);
}

TEST(BridgeProtocol, DecodesClientBinaryFrames) {
  const std::string pub("\x01\x02\x00\x00\x00hello", 10);
  Decoded d = decodeClientBinary(reinterpret_cast<const uint8_t*>(pub.data()), pub.size());
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.op, ClientOp::MessageData);
  EXPECT_EQ(d.message.channel_id, 2u);
  EXPECT_EQ(std::string(d.message.payload.begin(), d.message.payload.end()), "hello");

  const std::string call("\x02\x07\x00\x00\x00\x2a\x00\x00\x00\x04\x00\x00\x00ros1\x01", 18);
  d = decodeClientBinary(reinterpret_cast<const uint8_t*>(call.data()), call.size());
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.message.op, ClientOp::ServiceCallRequest);
  EXPECT_EQ(d.message.service_id, 7u);
  EXPECT_EQ(d.message.call_id, 42u);
  EXPECT_EQ(d.message.encoding, "ros1");
  EXPECT_EQ(d.message.payload, (std::vector<uint8_t>{1}));
}

TEST(BridgeProtocol, MalformedTextIsRefusedWithAReason) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"not json", "not valid JSON"},
      {"[1,2]", "JSON object"},
      {R"({"subscriptions": []})", "'op'"},
      {R"({"op": 3})", "'op'"},
      {R"({"op": "launchMissiles"})", "unknown op"},
      {R"({"op": "subscribe"})", "'subscriptions'"},
      {R"({"op": "subscribe", "subscriptions": [{"id": -1, "channelId": 1}]})", "'id'"},
      {R"({"op": "subscribe", "subscriptions": [{"id": 1.5, "channelId": 1}]})", "'id'"},
      {R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": "a"}]})", "'channelId'"},
      {R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 4294967296}]})", "'channelId'"},
      {R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 1, "maxRateHz": -5}]})", "maxRateHz"},
      {R"({"op": "subscribe", "subscriptions": [7]})", "objects"},
      {R"({"op": "unsubscribe", "subscriptionIds": "all"})", "'subscriptionIds'"},
      {R"({"op": "setParameters", "parameters": [{"value": 1}]})", "'name'"},
      {R"({"op": "getParameters", "parameterNames": ["a"], "id": 5})", "'id'"},
  };
  for (const auto& c : cases) {
    const Decoded d = decodeClientText(c.first);
    EXPECT_FALSE(d.ok) << c.first;
    EXPECT_NE(d.error.find(c.second), std::string::npos) << c.first << " -> " << d.error;
  }
}

TEST(BridgeProtocol, MalformedBinaryIsRefusedWithAReason) {
  auto decode = [](const std::string& s) {
    return decodeClientBinary(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  };
  EXPECT_FALSE(decode("").ok);
  EXPECT_NE(decode(std::string("\x01\x02\x00", 3)).error.find("5-byte header"), std::string::npos);
  EXPECT_NE(decode(std::string("\x02\x01\x00\x00\x00", 5)).error.find("13-byte header"), std::string::npos);
  // An encoding length beyond the frame (here 0xffffffff) must not read past it.
  const Decoded d = decode(std::string("\x02\x01\x00\x00\x00\x01\x00\x00\x00\xff\xff\xff\xffros1", 17));
  EXPECT_FALSE(d.ok);
  EXPECT_NE(d.error.find("exceeds"), std::string::npos) << d.error;
  EXPECT_NE(decode("\x09").error.find("unknown binary opcode 9"), std::string::npos);
}

TEST(BridgeProtocol, RandomInputNeverThrows) {
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 64);
  const std::string alphabet = "{}[]\":,0123456789-.eE opsubcrietlanmhdvCIR\\";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string s(len(rng), '\0');
    for (char& ch : s) ch = static_cast<char>(byte(rng));
    EXPECT_NO_THROW(decodeClientBinary(reinterpret_cast<const uint8_t*>(s.data()), s.size()));
    std::string t;
    for (int k = len(rng); k > 0; --k) t.push_back(alphabet[pick(rng)]);
    Decoded d;
    EXPECT_NO_THROW(d = decodeClientText(t));
    EXPECT_TRUE(d.ok || !d.error.empty());
    accepted += d.ok;
  }
  EXPECT_EQ(accepted, 0);  // random text is never a valid client message
}
