// The bridge's protocol engine: see include/active_yoke/core/bridge/bridge.h.
#include "active_yoke/core/bridge/bridge.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace active_yoke {
namespace bridge {

Bridge::Bridge(BridgeOptions options, BridgeHandler* handler) : options_(std::move(options)), handler_(handler) {
  const std::string error = options_.policy.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  if (!(options_.default_max_rate_hz >= 0.0) || !std::isfinite(options_.default_max_rate_hz)) {
    throw std::invalid_argument("default_max_rate_hz must be a finite rate >= 0 [Hz]");
  }
}

ServerInfo Bridge::serverInfo() const {
  ServerInfo info;
  info.name = options_.name;
  info.capabilities = {"clientPublish", "parameters", "parametersSubscribe", "services"};
  info.supported_encodings = {"ros1"};
  info.metadata = {{"tokenRequired", options_.policy.tokenRequired() ? "true" : "false"}};
  return info;
}

ClientId Bridge::connect(const std::string& remote, const std::string& resource) {
  const ClientId id = next_client_++;
  auto c = std::make_unique<Client>();
  c->origin = "client " + std::to_string(id) + " (" + remote + ")";
  c->control = options_.policy.grantsControl(resource);
  c->queue = ClientQueue(options_.queue);
  ++counters_.connections;

  ServerInfo info = serverInfo();
  info.metadata["control"] = c->control ? "true" : "false";
  c->queue.pushControl(encodeServerInfo(info), false);
  if (!c->control) {
    c->queue.pushControl(encodeStatus(StatusLevel::Warning,
                                      "read-only: the bridge is bound to " + options_.policy.bind_address +
                                          " and controls need the token (?token=...)"),
                         false);
  }
  std::vector<Channel> channels;
  for (const auto& kv : channels_) channels.push_back(kv.second);
  if (!channels.empty()) c->queue.pushControl(encodeAdvertise(channels), false);
  std::vector<Service> services;
  for (const auto& kv : services_) services.push_back(kv.second);
  if (!services.empty()) c->queue.pushControl(encodeAdvertiseServices(services), false);
  log(0, c->origin + " connected" + (c->control ? " (control)" : " (read-only)"));
  clients_[id] = std::move(c);
  return id;
}

void Bridge::disconnect(ClientId id) {
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  std::vector<uint32_t> subs;
  for (const auto& kv : it->second->subscriptions) subs.push_back(kv.first);
  for (uint32_t s : subs) unsubscribe(*it->second, s);
  log(0, it->second->origin + " disconnected (" + std::to_string(it->second->queue.dropped()) +
             " message frames dropped for it)");
  clients_.erase(it);
}

void Bridge::onText(ClientId id, const std::string& text) {
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = *it->second;
  if (text.size() > options_.max_frame_bytes) {
    countOversized(id, text.size());
    return;
  }
  const Decoded d = decodeClientText(text);
  if (!d.ok) {
    malformed(c, d.error);
    return;
  }
  handle(id, c, d.message);
}

void Bridge::onBinary(ClientId id, const uint8_t* data, std::size_t size) {
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = *it->second;
  if (size > options_.max_frame_bytes) {
    countOversized(id, size);
    return;
  }
  const Decoded d = decodeClientBinary(data, size);
  if (!d.ok) {
    malformed(c, d.error);
    return;
  }
  handle(id, c, d.message);
}

void Bridge::countOversized(ClientId id, std::size_t size) {
  ++counters_.oversized;
  auto it = clients_.find(id);
  const std::string text = "frame of " + std::to_string(size) + " bytes refused: more than max_frame_bytes = " +
                           std::to_string(options_.max_frame_bytes);
  if (it == clients_.end()) return;
  log(1, it->second->origin + ": " + text);
  it->second->queue.pushControl(encodeStatus(StatusLevel::Error, text), false);
}

void Bridge::malformed(Client& c, const std::string& what) {
  ++counters_.malformed;
  log(1, c.origin + ": malformed frame refused: " + what);
  c.queue.pushControl(encodeStatus(StatusLevel::Error, "malformed frame refused: " + what), false);
}

void Bridge::refuse(Client& c, const std::string& what) {
  ++counters_.refused;
  log(1, c.origin + ": refused: " + what);
  c.queue.pushControl(encodeStatus(StatusLevel::Error, "refused: " + what), false);
}

void Bridge::handle(ClientId id, Client& c, const ClientMessage& m) {
  switch (m.op) {
    case ClientOp::Subscribe:
      for (const Subscription& s : m.subscriptions) subscribe(c, s);
      break;
    case ClientOp::Unsubscribe:
      for (uint32_t s : m.ids) {
        if (!c.subscriptions.count(s)) {
          malformed(c, "unsubscribe: no subscription " + std::to_string(s));
          continue;
        }
        unsubscribe(c, s);
      }
      break;
    case ClientOp::Advertise:
      for (const ClientChannel& ch : m.channels) {
        if (!c.control) {
          refuse(c, "advertise '" + ch.topic + "': read-only client (no token)");
        } else if (!options_.policy.mayPublish(ch.topic, ch.schema_name)) {
          refuse(c, "advertise '" + ch.topic + "'" + (ch.schema_name.empty() ? "" : " (" + ch.schema_name + ")") +
                        ": not a topic a client may publish" +
                        (isForbiddenPublication(ch.topic, ch.schema_name)
                             ? " (motor commands, safety verdicts, coupling torques and /clock never are)"
                             : ""));
        } else if (ch.encoding != "ros1") {
          refuse(c, "advertise '" + ch.topic + "': encoding '" + ch.encoding + "' (only ros1)");
        } else {
          c.channels[ch.id] = ch;
          log(0, c.origin + " advertised '" + ch.topic + "'");
        }
      }
      break;
    case ClientOp::Unadvertise:
      for (uint32_t ch : m.ids) c.channels.erase(ch);
      break;
    case ClientOp::MessageData: {
      auto ch = c.channels.find(m.channel_id);
      if (ch == c.channels.end()) {
        refuse(c, "message on client channel " + std::to_string(m.channel_id) + ", which it has not advertised");
        break;
      }
      if (!c.control || !options_.policy.mayPublish(ch->second.topic, ch->second.schema_name)) {
        refuse(c, "publish on '" + ch->second.topic + "'");
        break;
      }
      ++counters_.control_actions;
      if (handler_) handler_->clientPublish(c.origin, ch->second, m.payload);
      break;
    }
    case ClientOp::GetParameters:
      if (handler_) handler_->getParameters(id, m.parameter_names, m.request_id);
      break;
    case ClientOp::SetParameters: {
      std::vector<Parameter> allowed;
      for (const Parameter& p : m.parameters) {
        if (!c.control) {
          refuse(c, "set " + p.name + ": read-only client (no token)");
        } else if (!options_.policy.maySetParameter(p.name)) {
          refuse(c, "set " + p.name + ": not a parameter a client may set");
        } else {
          allowed.push_back(p);
        }
      }
      if (!allowed.empty()) {
        ++counters_.control_actions;
        std::string text = c.origin + " sets";
        for (const Parameter& p : allowed) text += " " + p.name + " = " + p.value.dump();
        log(0, text);
        if (handler_) handler_->setParameters(id, c.origin, allowed, m.request_id);
      } else if (!m.request_id.empty() && handler_) {
        // The client waits for an answer to its id: the values in force of what it asked for.
        std::vector<std::string> names;
        for (const Parameter& p : m.parameters) names.push_back(p.name);
        handler_->getParameters(id, names, m.request_id);
      }
      break;
    }
    case ClientOp::SubscribeParameterUpdates:
      for (const std::string& n : m.parameter_names) c.parameter_updates.insert(n);
      break;
    case ClientOp::UnsubscribeParameterUpdates:
      for (const std::string& n : m.parameter_names) c.parameter_updates.erase(n);
      break;
    case ClientOp::SubscribeConnectionGraph:
    case ClientOp::UnsubscribeConnectionGraph:
      c.queue.pushControl(encodeStatus(StatusLevel::Warning, "connection graph not supported"), false);
      break;
    case ClientOp::ServiceCallRequest: {
      auto s = services_.find(m.service_id);
      if (s == services_.end()) {
        ++counters_.malformed;
        c.queue.pushControl(encodeServiceCallFailure(m.service_id, m.call_id,
                                                     "no service " + std::to_string(m.service_id)),
                            false);
        break;
      }
      std::string why;
      if (!c.control) {
        why = "read-only client (no token)";
      } else if (!options_.policy.mayCallService(s->second.name)) {
        why = "not a service a client may call";
      } else if (m.encoding != "ros1") {
        why = "encoding '" + m.encoding + "' (only ros1)";
      }
      if (!why.empty()) {
        ++counters_.refused;
        log(1, c.origin + ": refused: call " + s->second.name + ": " + why);
        c.queue.pushControl(encodeServiceCallFailure(m.service_id, m.call_id, "refused: " + why), false);
        break;
      }
      ++counters_.control_actions;
      log(0, c.origin + " calls " + s->second.name);
      if (handler_) handler_->callService(id, c.origin, s->second, m.call_id, m.encoding, m.payload);
      break;
    }
  }
}

void Bridge::subscribe(Client& c, const Subscription& s) {
  if (!channels_.count(s.channel_id)) {
    malformed(c, "subscribe: no channel " + std::to_string(s.channel_id));
    return;
  }
  if (c.subscriptions.count(s.id)) {
    malformed(c, "subscribe: subscription id " + std::to_string(s.id) + " is in use");
    return;
  }
  // Asking for max_rate_cap_hz or more means every message: a grid of 1 ms buckets would drop jittered
  // messages of a 1 kHz topic.
  const double rate = s.max_rate_hz >= options_.max_rate_cap_hz ? 0.0
                      : s.max_rate_hz > 0.0                     ? s.max_rate_hz
                                                                : options_.default_max_rate_hz;
  c.subscriptions[s.id] = ClientSubscription{s.channel_id, Decimator(rate)};
  if (handler_) handler_->onChannelPeriods(s.channel_id, channelPeriods(s.channel_id));
  if (subscribers_[s.channel_id]++ == 0 && handler_) handler_->onFirstSubscriber(s.channel_id);
}

std::vector<uint64_t> Bridge::channelPeriods(uint32_t channel_id) const {
  std::set<uint64_t> periods;
  for (const auto& kv : clients_) {
    for (const auto& s : kv.second->subscriptions) {
      if (s.second.channel_id == channel_id) periods.insert(s.second.decimator.periodNs());
    }
  }
  return std::vector<uint64_t>(periods.begin(), periods.end());
}

void Bridge::unsubscribe(Client& c, uint32_t subscription_id) {
  auto it = c.subscriptions.find(subscription_id);
  if (it == c.subscriptions.end()) return;
  const uint32_t channel = it->second.channel_id;
  c.subscriptions.erase(it);
  if (handler_) handler_->onChannelPeriods(channel, channelPeriods(channel));
  auto n = subscribers_.find(channel);
  if (n != subscribers_.end() && n->second > 0 && --n->second == 0 && handler_) handler_->onLastUnsubscribed(channel);
}

void Bridge::addChannel(const Channel& channel) {
  if (channels_.count(channel.id)) {
    throw std::invalid_argument("bridge: channel id " + std::to_string(channel.id) + " is in use");
  }
  channels_[channel.id] = channel;
  const std::string frame = encodeAdvertise({channel});
  for (auto& kv : clients_) kv.second->queue.pushControl(frame, false);
}

void Bridge::removeChannel(uint32_t channel_id) {
  if (!channels_.erase(channel_id)) return;
  for (auto& kv : clients_) {
    Client& c = *kv.second;
    std::vector<uint32_t> subs;
    for (const auto& s : c.subscriptions) {
      if (s.second.channel_id == channel_id) subs.push_back(s.first);
    }
    for (uint32_t s : subs) unsubscribe(c, s);
    c.queue.pushControl(encodeUnadvertise({channel_id}), false);
  }
  subscribers_.erase(channel_id);
}

void Bridge::addService(const Service& service) {
  if (services_.count(service.id)) {
    throw std::invalid_argument("bridge: service id " + std::to_string(service.id) + " is in use");
  }
  services_[service.id] = service;
  const std::string frame = encodeAdvertiseServices({service});
  for (auto& kv : clients_) kv.second->queue.pushControl(frame, false);
}

void Bridge::publish(uint32_t channel_id, uint64_t t_ns, const uint8_t* payload, std::size_t size) {
  auto n = subscribers_.find(channel_id);
  if (n == subscribers_.end() || n->second == 0) return;
  for (auto& kv : clients_) {
    Client& c = *kv.second;
    for (auto& s : c.subscriptions) {
      if (s.second.channel_id != channel_id || !s.second.decimator.accept(t_ns)) continue;
      const uint64_t dropped_before = c.queue.dropped();
      c.queue.pushData(encodeMessageData(s.first, t_ns, payload, size));
      counters_.dropped += c.queue.dropped() - dropped_before;
      ++counters_.queued_data;
    }
  }
}

void Bridge::updateParameters(const std::vector<Parameter>& parameters) {
  for (auto& kv : clients_) {
    Client& c = *kv.second;
    std::vector<Parameter> mine;
    for (const Parameter& p : parameters) {
      if (c.parameter_updates.count(p.name)) mine.push_back(p);
    }
    if (!mine.empty()) c.queue.pushControl(encodeParameterValues(mine, ""), false);
  }
}

void Bridge::sendParameterValues(ClientId client, const std::vector<Parameter>& parameters,
                                 const std::string& request_id) {
  auto it = clients_.find(client);
  if (it != clients_.end()) it->second->queue.pushControl(encodeParameterValues(parameters, request_id), false);
}

void Bridge::sendStatus(ClientId client, StatusLevel level, const std::string& message) {
  auto it = clients_.find(client);
  if (it != clients_.end()) it->second->queue.pushControl(encodeStatus(level, message), false);
}

void Bridge::sendServiceResponse(ClientId client, uint32_t service_id, uint32_t call_id, const std::string& encoding,
                                 const std::vector<uint8_t>& payload) {
  auto it = clients_.find(client);
  if (it == clients_.end()) return;
  it->second->queue.pushControl(
      encodeServiceCallResponse(service_id, call_id, encoding, payload.data(), payload.size()), true);
}

void Bridge::sendServiceFailure(ClientId client, uint32_t service_id, uint32_t call_id, const std::string& message) {
  auto it = clients_.find(client);
  if (it != clients_.end()) it->second->queue.pushControl(encodeServiceCallFailure(service_id, call_id, message), false);
}

ClientQueue* Bridge::queue(ClientId client) {
  auto it = clients_.find(client);
  return it == clients_.end() ? nullptr : &it->second->queue;
}

std::vector<ClientId> Bridge::clients() const {
  std::vector<ClientId> ids;
  for (const auto& kv : clients_) ids.push_back(kv.first);
  return ids;
}

bool Bridge::hasControl(ClientId client) const {
  auto it = clients_.find(client);
  return it != clients_.end() && it->second->control;
}

std::string Bridge::origin(ClientId client) const {
  auto it = clients_.find(client);
  return it == clients_.end() ? "" : it->second->origin;
}

std::size_t Bridge::subscriberCount(uint32_t channel_id) const {
  auto it = subscribers_.find(channel_id);
  return it == subscribers_.end() ? 0 : it->second;
}

void Bridge::log(int level, const std::string& text) const {
  if (options_.log) options_.log(level, text);
}

}  // namespace bridge
}  // namespace active_yoke
