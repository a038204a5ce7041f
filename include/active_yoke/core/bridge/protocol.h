// The Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1", github.com/foxglove/ws-protocol,
// docs/spec.md): the JSON text messages and the binary frames a server sends and a client sends, encoded and
// decoded here, with no transport. Lichtblick, Foxglove and the console page (web/) speak it; the suite's
// messages travel in the `ros1` encoding (the roscpp serialization) with the message definition text as schema.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace active_yoke {
namespace bridge {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";

// Server -> client binary opcodes.
enum class ServerBinaryOp : uint8_t { MessageData = 0x01, Time = 0x02, ServiceCallResponse = 0x03 };
// Client -> server binary opcodes.
enum class ClientBinaryOp : uint8_t { MessageData = 0x01, ServiceCallRequest = 0x02 };

enum class StatusLevel : int { Info = 0, Warning = 1, Error = 2 };

struct Channel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;     // "ros1"
  std::string schema_name;  // e.g. "active_yoke/YokeState"
  std::string schema;       // the message definition text (ros::message_traits::definition)
};

struct Service {
  uint32_t id = 0;
  std::string name;  // e.g. "/pilot/safety/reset"
  std::string type;  // e.g. "std_srvs/Trigger"
  std::string request_schema;
  std::string response_schema;
};

struct Parameter {
  std::string name;
  nlohmann::json value;  // null = unset
};

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;
  std::vector<std::string> supported_encodings;
  nlohmann::json metadata = nlohmann::json::object();
  std::string session_id;
};

// --- server -> client ------------------------------------------------------------------------------------------
std::string encodeServerInfo(const ServerInfo& info);
std::string encodeStatus(StatusLevel level, const std::string& message);
std::string encodeAdvertise(const std::vector<Channel>& channels);
std::string encodeUnadvertise(const std::vector<uint32_t>& channel_ids);
std::string encodeAdvertiseServices(const std::vector<Service>& services);
std::string encodeParameterValues(const std::vector<Parameter>& parameters, const std::string& request_id);
std::string encodeServiceCallFailure(uint32_t service_id, uint32_t call_id, const std::string& message);

// opcode 1: subscription id (u32 LE), receive timestamp [ns] (u64 LE), payload.
std::string encodeMessageData(uint32_t subscription_id, uint64_t timestamp_ns, const uint8_t* payload,
                              std::size_t size);
// opcode 2: current time [ns] (u64 LE).
std::string encodeTime(uint64_t timestamp_ns);
// opcode 3: service id, call id, encoding length (u32 LE each), encoding, payload.
std::string encodeServiceCallResponse(uint32_t service_id, uint32_t call_id, const std::string& encoding,
                                      const uint8_t* payload, std::size_t size);

// --- client -> server ------------------------------------------------------------------------------------------
struct Subscription {
  uint32_t id = 0;
  uint32_t channel_id = 0;
  // Extension of this server (Foxglove clients do not send it): the most messages per second the client wants on
  // this subscription; 0 = the server's default rate.
  double max_rate_hz = 0.0;
};

struct ClientChannel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};

enum class ClientOp {
  Subscribe,
  Unsubscribe,
  Advertise,
  Unadvertise,
  GetParameters,
  SetParameters,
  SubscribeParameterUpdates,
  UnsubscribeParameterUpdates,
  SubscribeConnectionGraph,
  UnsubscribeConnectionGraph,
  // binary
  MessageData,
  ServiceCallRequest,
};

struct ClientMessage {
  ClientOp op = ClientOp::Subscribe;
  std::vector<Subscription> subscriptions;  // subscribe
  std::vector<uint32_t> ids;                // unsubscribe: subscription ids; unadvertise: channel ids
  std::vector<ClientChannel> channels;      // advertise
  std::vector<std::string> parameter_names; // getParameters, (un)subscribeParameterUpdates
  std::vector<Parameter> parameters;        // setParameters
  std::string request_id;                   // get/setParameters "id" (empty = none)
  // binary
  uint32_t channel_id = 0;   // MessageData
  uint32_t service_id = 0;   // ServiceCallRequest
  uint32_t call_id = 0;
  std::string encoding;
  std::vector<uint8_t> payload;
};

// Parse result: ok, or an error text naming what is wrong (the frame is then refused and counted).
struct Decoded {
  bool ok = false;
  std::string error;
  ClientMessage message;
};

Decoded decodeClientText(const std::string& text);
Decoded decodeClientBinary(const uint8_t* data, std::size_t size);

// Little-endian helpers (the protocol's byte order whatever the host's).
void appendU32(std::string& out, uint32_t v);
void appendU64(std::string& out, uint64_t v);
uint32_t readU32(const uint8_t* p);
uint64_t readU64(const uint8_t* p);

}  // namespace bridge
}  // namespace active_yoke
