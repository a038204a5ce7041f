// The bridge's protocol engine, without a transport: clients connect, subscribe, set parameters and call
// services in Foxglove WebSocket protocol frames; the suite side (a BridgeHandler, the node) is asked to act; every
// frame a client is to receive lands in that client's bounded ClientQueue, which the transport drains
// (websocket_server.h). Message data is rate-limited per subscription (Decimator) before it is queued.
//
// Not thread-safe: the transport calls everything on its one I/O thread (the node posts to it), so there is no
// lock and a publisher never waits for a client.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "active_yoke/core/bridge/access_policy.h"
#include "active_yoke/core/bridge/client_queue.h"
#include "active_yoke/core/bridge/decimator.h"
#include "active_yoke/core/bridge/protocol.h"

namespace active_yoke {
namespace bridge {

using ClientId = uint32_t;

struct BridgeCounters {
  uint64_t connections = 0;      // clients accepted so far
  uint64_t malformed = 0;        // frames that do not parse (bad JSON, unknown op, short binary, bad ids)
  uint64_t oversized = 0;        // frames over max_frame_bytes
  uint64_t refused = 0;          // control requests refused by the access policy (no token, not allowed)
  uint64_t dropped = 0;          // message data dropped from full client queues (slow clients)
  uint64_t queued_data = 0;      // message data frames queued to clients
  uint64_t control_actions = 0;  // parameter sets and service calls passed to the suite
};

struct BridgeOptions {
  std::string name = "active_yoke bridge";
  AccessPolicy policy;
  ClientQueue::Limits queue;
  double default_max_rate_hz = 60.0;  // [Hz] per subscription unless the client asks (maxRateHz)
  double max_rate_cap_hz = 1000.0;    // [Hz] asking this or more: every message, undecimated
  std::size_t max_frame_bytes = 64 * 1024;  // [bytes] a larger client frame is refused and counted
  // Logging of refusals and control actions: level 0 info, 1 warning, 2 error.
  std::function<void(int level, const std::string& text)> log;
};

// The suite side. Called on the bridge's thread; it must not block: it answers later (from any thread, through
// the transport's post) with Bridge::sendParameterValues / sendStatus / sendServiceResponse / sendServiceFailure.
// `origin` names the client ("client 3 (127.0.0.1:40112)") for the log of control actions.
class BridgeHandler {
 public:
  virtual ~BridgeHandler() = default;
  virtual void onFirstSubscriber(uint32_t /*channel_id*/) {}
  virtual void onLastUnsubscribed(uint32_t /*channel_id*/) {}
  // The distinct decimation periods [ns] of a channel's subscriptions changed (channelPeriods; empty when none):
  // the suite side may thin the messages it publishes with a SourceGate of these periods.
  virtual void onChannelPeriods(uint32_t /*channel_id*/, const std::vector<uint64_t>& /*periods_ns*/) {}
  virtual void setParameters(ClientId client, const std::string& origin, const std::vector<Parameter>& parameters,
                             const std::string& request_id) = 0;
  virtual void getParameters(ClientId client, const std::vector<std::string>& names,
                             const std::string& request_id) = 0;
  virtual void callService(ClientId client, const std::string& origin, const Service& service, uint32_t call_id,
                           const std::string& encoding, const std::vector<uint8_t>& payload) = 0;
  virtual void clientPublish(const std::string& /*origin*/, const ClientChannel& /*channel*/,
                             const std::vector<uint8_t>& /*payload*/) {}
};

class Bridge {
 public:
  // Throws std::invalid_argument when options.policy.validate() is not empty.
  Bridge(BridgeOptions options, BridgeHandler* handler);

  // A client connected with request resource `resource` (its token, if any, is in the query). Queues
  // serverInfo, the channels and the services; a client without control gets a status saying it is read-only.
  ClientId connect(const std::string& remote, const std::string& resource);
  void disconnect(ClientId client);

  void onText(ClientId client, const std::string& text);
  void onBinary(ClientId client, const uint8_t* data, std::size_t size);

  // Channels and services have ids chosen by the caller (unique; a duplicate throws std::invalid_argument).
  void addChannel(const Channel& channel);
  void removeChannel(uint32_t channel_id);
  void addService(const Service& service);

  // Message data on a channel, stamped t_ns: queued to every subscription whose decimator accepts it.
  void publish(uint32_t channel_id, uint64_t t_ns, const uint8_t* payload, std::size_t size);
  // New values in force: sent to the clients subscribed to their updates.
  void updateParameters(const std::vector<Parameter>& parameters);

  // Answers of the suite side.
  void sendParameterValues(ClientId client, const std::vector<Parameter>& parameters, const std::string& request_id);
  void sendStatus(ClientId client, StatusLevel level, const std::string& message);
  void sendServiceResponse(ClientId client, uint32_t service_id, uint32_t call_id, const std::string& encoding,
                           const std::vector<uint8_t>& payload);
  void sendServiceFailure(ClientId client, uint32_t service_id, uint32_t call_id, const std::string& message);
  void countOversized(ClientId client, std::size_t size);

  ClientQueue* queue(ClientId client);
  std::vector<ClientId> clients() const;
  bool hasControl(ClientId client) const;
  std::string origin(ClientId client) const;
  std::size_t subscriberCount(uint32_t channel_id) const;
  // The distinct periods [ns] of the decimators of every subscription to the channel, ascending (0 = a client
  // takes every message).
  std::vector<uint64_t> channelPeriods(uint32_t channel_id) const;
  const BridgeCounters& counters() const { return counters_; }
  const BridgeOptions& options() const { return options_; }
  ServerInfo serverInfo() const;

 private:
  struct ClientSubscription {
    uint32_t channel_id = 0;
    Decimator decimator;
  };
  struct Client {
    std::string origin;
    bool control = false;
    ClientQueue queue;
    std::map<uint32_t, ClientSubscription> subscriptions;  // by subscription id
    std::map<uint32_t, ClientChannel> channels;            // client-advertised, by client channel id
    std::set<std::string> parameter_updates;
  };

  void handle(ClientId id, Client& c, const ClientMessage& m);
  void subscribe(Client& c, const Subscription& s);
  void unsubscribe(Client& c, uint32_t subscription_id);
  void refuse(Client& c, const std::string& what);
  void malformed(Client& c, const std::string& what);
  void log(int level, const std::string& text) const;

  BridgeOptions options_;
  BridgeHandler* handler_;
  std::map<ClientId, std::unique_ptr<Client>> clients_;
  std::map<uint32_t, Channel> channels_;
  std::map<uint32_t, Service> services_;
  std::map<uint32_t, std::size_t> subscribers_;  // per channel, over all clients
  ClientId next_client_ = 1;
  BridgeCounters counters_;
};

}  // namespace bridge
}  // namespace active_yoke
