// The bridge's transport: one TCP port (websocketpp over standalone asio, as foxglove_bridge) that upgrades
// WebSocket requests offering the subprotocol foxglove.websocket.v1 to Bridge clients and answers plain HTTP GETs
// with the console's static files. One I/O thread owns the Bridge; every other thread reaches it through post(),
// which never blocks. Each client's queue is drained into its socket only while the socket's own send buffer
// is below `send_buffer_limit`, so a stalled client's data piles up in its bounded queue (dropping its oldest)
// and nowhere else.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "active_yoke/core/bridge/bridge.h"

namespace active_yoke {
namespace bridge {

struct WebSocketServerOptions {
  uint16_t port = 8765;              // 0 = any free port (see port())
  std::string static_root;           // directory served over HTTP ("" = none: 404)
  std::size_t send_buffer_limit = 512 * 1024;  // [bytes] in a socket's send buffer before its queue holds
  unsigned drain_period_ms = 5;      // [ms] how often queues are drained besides after each post
  std::size_t hard_frame_limit = 0;  // [bytes] a frame larger closes the connection (1009); 0 = 4 x max_frame_bytes
};

class WebSocketServer {
 public:
  // The bind address is bridge_options.policy.bind_address. Throws std::invalid_argument for a bad policy.
  WebSocketServer(WebSocketServerOptions options, BridgeOptions bridge_options, BridgeHandler* handler);
  ~WebSocketServer();
  WebSocketServer(const WebSocketServer&) = delete;
  WebSocketServer& operator=(const WebSocketServer&) = delete;

  // Binds and starts the I/O thread. Throws std::runtime_error naming the address and port when it cannot bind.
  void start();
  void stop();
  uint16_t port() const;

  // Runs fn(bridge) on the I/O thread, then drains the queues. Thread-safe, never blocks.
  void post(std::function<void(Bridge&)> fn);
  // Thread-safe: publish a serialized message on a channel.
  void publish(uint32_t channel_id, uint64_t t_ns, std::shared_ptr<const std::vector<uint8_t>> payload);

  // A copy of the counters as of the last drain (thread-safe).
  BridgeCounters counters() const;
  std::size_t clientCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bridge
}  // namespace active_yoke
