// The Foxglove WebSocket protocol's messages: see include/active_yoke/core/bridge/protocol.h.
#include "active_yoke/core/bridge/protocol.h"

#include <cmath>
#include <limits>

namespace active_yoke {
namespace bridge {

using nlohmann::json;

void appendU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void appendU64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint32_t readU32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t readU64(const uint8_t* p) { return uint64_t(readU32(p)) | uint64_t(readU32(p + 4)) << 32; }

std::string encodeServerInfo(const ServerInfo& info) {
  json j{{"op", "serverInfo"},
         {"name", info.name},
         {"capabilities", info.capabilities},
         {"supportedEncodings", info.supported_encodings},
         {"metadata", info.metadata}};
  if (!info.session_id.empty()) j["sessionId"] = info.session_id;
  return j.dump();
}

std::string encodeStatus(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

std::string encodeAdvertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string encodeUnadvertise(const std::vector<uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string encodeAdvertiseServices(const std::vector<Service>& services) {
  json list = json::array();
  for (const Service& s : services) {
    list.push_back({{"id", s.id},
                    {"name", s.name},
                    {"type", s.type},
                    {"requestSchema", s.request_schema},
                    {"responseSchema", s.response_schema}});
  }
  return json{{"op", "advertiseServices"}, {"services", list}}.dump();
}

std::string encodeParameterValues(const std::vector<Parameter>& parameters, const std::string& request_id) {
  json list = json::array();
  for (const Parameter& p : parameters) {
    json entry{{"name", p.name}};
    if (!p.value.is_null()) entry["value"] = p.value;
    list.push_back(entry);
  }
  json j{{"op", "parameterValues"}, {"parameters", list}};
  if (!request_id.empty()) j["id"] = request_id;
  return j.dump();
}

std::string encodeServiceCallFailure(uint32_t service_id, uint32_t call_id, const std::string& message) {
  return json{{"op", "serviceCallFailure"}, {"serviceId", service_id}, {"callId", call_id}, {"message", message}}
      .dump();
}

std::string encodeMessageData(uint32_t subscription_id, uint64_t timestamp_ns, const uint8_t* payload,
                              std::size_t size) {
  std::string out;
  out.reserve(1 + 4 + 8 + size);
  out.push_back(static_cast<char>(ServerBinaryOp::MessageData));
  appendU32(out, subscription_id);
  appendU64(out, timestamp_ns);
  out.append(reinterpret_cast<const char*>(payload), size);
  return out;
}

std::string encodeTime(uint64_t timestamp_ns) {
  std::string out(1, static_cast<char>(ServerBinaryOp::Time));
  appendU64(out, timestamp_ns);
  return out;
}

std::string encodeServiceCallResponse(uint32_t service_id, uint32_t call_id, const std::string& encoding,
                                      const uint8_t* payload, std::size_t size) {
  std::string out(1, static_cast<char>(ServerBinaryOp::ServiceCallResponse));
  appendU32(out, service_id);
  appendU32(out, call_id);
  appendU32(out, static_cast<uint32_t>(encoding.size()));
  out += encoding;
  out.append(reinterpret_cast<const char*>(payload), size);
  return out;
}

namespace {

// Throws std::runtime_error with a text naming the field; decodeClientText turns it into Decoded::error.
struct Bad : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const json& field(const json& j, const char* name) {
  auto it = j.find(name);
  if (it == j.end()) throw Bad(std::string("missing field '") + name + "'");
  return *it;
}

uint32_t u32(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > std::numeric_limits<uint32_t>::max()) {
    throw Bad(std::string("field '") + name + "' must be an integer in [0, 4294967295], got " + v.dump());
  }
  return static_cast<uint32_t>(v.get<int64_t>());
}

std::string str(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_string()) throw Bad(std::string("field '") + name + "' must be a string, got " + v.dump());
  return v.get<std::string>();
}

const json& array(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_array()) throw Bad(std::string("field '") + name + "' must be an array");
  return v;
}

std::vector<uint32_t> u32Array(const json& j, const char* name) {
  std::vector<uint32_t> out;
  for (const json& v : array(j, name)) {
    if (!v.is_number_integer() || v.get<int64_t>() < 0 ||
        v.get<int64_t>() > std::numeric_limits<uint32_t>::max()) {
      throw Bad(std::string("'") + name + "' must hold integers in [0, 4294967295], got " + v.dump());
    }
    out.push_back(static_cast<uint32_t>(v.get<int64_t>()));
  }
  return out;
}

std::vector<std::string> stringArray(const json& j, const char* name) {
  std::vector<std::string> out;
  for (const json& v : array(j, name)) {
    if (!v.is_string()) throw Bad(std::string("'") + name + "' must hold strings, got " + v.dump());
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::string requestId(const json& j) {
  auto it = j.find("id");
  if (it == j.end()) return "";
  if (!it->is_string()) throw Bad("field 'id' must be a string, got " + it->dump());
  return it->get<std::string>();
}

}  // namespace

Decoded decodeClientText(const std::string& text) {
  Decoded d;
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    d.error = "not valid JSON";
    return d;
  }
  if (!j.is_object()) {
    d.error = "a text message must be a JSON object";
    return d;
  }
  try {
    const std::string op = str(j, "op");
    ClientMessage& m = d.message;
    if (op == "subscribe") {
      m.op = ClientOp::Subscribe;
      for (const json& s : array(j, "subscriptions")) {
        if (!s.is_object()) throw Bad("'subscriptions' must hold objects");
        Subscription sub{u32(s, "id"), u32(s, "channelId"), 0.0};
        auto rate = s.find("maxRateHz");
        if (rate != s.end()) {
          if (!rate->is_number() || !std::isfinite(rate->get<double>()) || rate->get<double>() < 0.0) {
            throw Bad("'maxRateHz' must be a finite number >= 0 [Hz], got " + rate->dump());
          }
          sub.max_rate_hz = rate->get<double>();
        }
        m.subscriptions.push_back(sub);
      }
    } else if (op == "unsubscribe") {
      m.op = ClientOp::Unsubscribe;
      m.ids = u32Array(j, "subscriptionIds");
    } else if (op == "advertise") {
      m.op = ClientOp::Advertise;
      for (const json& c : array(j, "channels")) {
        if (!c.is_object()) throw Bad("'channels' must hold objects");
        ClientChannel ch{u32(c, "id"), str(c, "topic"), str(c, "encoding"), ""};
        auto sn = c.find("schemaName");
        if (sn != c.end() && sn->is_string()) ch.schema_name = sn->get<std::string>();
        m.channels.push_back(ch);
      }
    } else if (op == "unadvertise") {
      m.op = ClientOp::Unadvertise;
      m.ids = u32Array(j, "channelIds");
    } else if (op == "getParameters") {
      m.op = ClientOp::GetParameters;
      m.parameter_names = stringArray(j, "parameterNames");
      m.request_id = requestId(j);
    } else if (op == "setParameters") {
      m.op = ClientOp::SetParameters;
      for (const json& p : array(j, "parameters")) {
        if (!p.is_object()) throw Bad("'parameters' must hold objects");
        Parameter param{str(p, "name"), nullptr};
        auto v = p.find("value");
        if (v != p.end()) param.value = *v;
        m.parameters.push_back(param);
      }
      m.request_id = requestId(j);
    } else if (op == "subscribeParameterUpdates") {
      m.op = ClientOp::SubscribeParameterUpdates;
      m.parameter_names = stringArray(j, "parameterNames");
    } else if (op == "unsubscribeParameterUpdates") {
      m.op = ClientOp::UnsubscribeParameterUpdates;
      m.parameter_names = stringArray(j, "parameterNames");
    } else if (op == "subscribeConnectionGraph") {
      m.op = ClientOp::SubscribeConnectionGraph;
    } else if (op == "unsubscribeConnectionGraph") {
      m.op = ClientOp::UnsubscribeConnectionGraph;
    } else {
      throw Bad("unknown op '" + op + "'");
    }
  } catch (const Bad& e) {
    d.error = e.what();
    return d;
  } catch (const json::exception& e) {
    d.error = e.what();
    return d;
  }
  d.ok = true;
  return d;
}

Decoded decodeClientBinary(const uint8_t* data, std::size_t size) {
  Decoded d;
  if (size < 1) {
    d.error = "empty binary message";
    return d;
  }
  ClientMessage& m = d.message;
  const uint8_t op = data[0];
  if (op == static_cast<uint8_t>(ClientBinaryOp::MessageData)) {
    if (size < 5) {
      d.error = "client message data shorter than its 5-byte header (" + std::to_string(size) + " bytes)";
      return d;
    }
    m.op = ClientOp::MessageData;
    m.channel_id = readU32(data + 1);
    m.payload.assign(data + 5, data + size);
  } else if (op == static_cast<uint8_t>(ClientBinaryOp::ServiceCallRequest)) {
    if (size < 13) {
      d.error = "service call request shorter than its 13-byte header (" + std::to_string(size) + " bytes)";
      return d;
    }
    m.op = ClientOp::ServiceCallRequest;
    m.service_id = readU32(data + 1);
    m.call_id = readU32(data + 5);
    const uint32_t encoding_length = readU32(data + 9);
    if (encoding_length > size - 13) {
      d.error = "service call request: encoding length " + std::to_string(encoding_length) + " exceeds the " +
                std::to_string(size - 13) + " bytes that follow";
      return d;
    }
    m.encoding.assign(reinterpret_cast<const char*>(data + 13), encoding_length);
    m.payload.assign(data + 13 + encoding_length, data + size);
  } else {
    d.error = "unknown binary opcode " + std::to_string(op);
    return d;
  }
  d.ok = true;
  return d;
}

}  // namespace bridge
}  // namespace active_yoke
