// The bridge's transport: see include/active_yoke/core/bridge/websocket_server.h.
#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#include "active_yoke/core/bridge/websocket_server.h"

#include <pthread.h>
#include <sched.h>

#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "active_yoke/core/bridge/static_files.h"

namespace active_yoke {
namespace bridge {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
constexpr std::size_t kMaxStaticFileBytes = 16u << 20;
}  // namespace

struct WebSocketServer::Impl {
  WebSocketServerOptions options;
  asio::io_context io;
  Server server;
  Bridge bridge;
  std::thread thread;
  std::unique_ptr<asio::steady_timer> timer;
  std::map<Handle, ClientId, std::owner_less<Handle>> ids;
  std::map<ClientId, Handle> handles;
  uint16_t port = 0;
  bool running = false;
  // Read by other threads.
  mutable std::mutex snapshot_mutex;  // only between the I/O thread's copy and counters(); never on a hot path
  BridgeCounters snapshot;
  std::atomic<std::size_t> client_count{0};

  Impl(WebSocketServerOptions o, BridgeOptions b, BridgeHandler* h) : options(std::move(o)), bridge(std::move(b), h) {}

  void log(int level, const std::string& text) {
    if (bridge.options().log) bridge.options().log(level, text);
  }

  void drain() {
    std::vector<ClientId> overflowed;
    for (auto& kv : handles) {
      ClientQueue* q = bridge.queue(kv.first);
      if (!q) continue;
      if (q->overflowed()) {
        overflowed.push_back(kv.first);
        continue;
      }
      std::error_code ec;
      auto con = server.get_con_from_hdl(kv.second, ec);
      if (ec || !con || con->get_state() != websocketpp::session::state::open) continue;
      while (!q->empty() && con->get_buffered_amount() < options.send_buffer_limit) {
        const Frame& f = q->front();
        con->send(f.data, f.binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text);
        q->pop();
      }
    }
    for (ClientId id : overflowed) {
      log(2, bridge.origin(id) + ": control frames piled up unread: disconnected");
      std::error_code ec;
      server.close(handles[id], websocketpp::close::status::policy_violation, "queue overflow", ec);
    }
    std::lock_guard<std::mutex> lock(snapshot_mutex);
    snapshot = bridge.counters();
  }

  void arm() {
    timer->expires_after(std::chrono::milliseconds(options.drain_period_ms));
    timer->async_wait([this](const std::error_code& ec) {
      if (ec) return;
      drain();
      arm();
    });
  }

  void onHttp(Handle h) {
    auto con = server.get_con_from_hdl(h);
    const StaticFile f = resolveStaticFile(options.static_root, con->get_resource());
    std::string body;
    int status = f.status;
    if (f.ok && !options.static_root.empty()) {
      std::ifstream in(f.path, std::ios::binary);
      if (in) {
        std::ostringstream ss;
        ss << in.rdbuf();
        body = ss.str();
        if (body.size() > kMaxStaticFileBytes) status = 500, body.clear();
      } else {
        status = 404;
      }
    } else if (f.ok) {
      status = 404;
    }
    if (status == 200) {
      con->append_header("Content-Type", f.content_type);
      con->append_header("Cache-Control", "no-cache");
      con->set_body(body);
    } else {
      con->append_header("Content-Type", "text/plain; charset=utf-8");
      con->set_body(status == 400 ? "bad path\n" : status == 404 ? "not found\n" : "error\n");
    }
    con->set_status(static_cast<websocketpp::http::status_code::value>(status));
  }

  bool onValidate(Handle h) {
    auto con = server.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    log(1, "refused a WebSocket client from " + con->get_remote_endpoint() + " without the subprotocol " +
               kSubprotocol);
    return false;
  }

  void onOpen(Handle h) {
    auto con = server.get_con_from_hdl(h);
    const ClientId id = bridge.connect(con->get_remote_endpoint(), con->get_resource());
    ids[h] = id;
    handles[id] = h;
    client_count = handles.size();
    drain();
  }

  void onClose(Handle h) {
    auto it = ids.find(h);
    if (it == ids.end()) return;
    std::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (!ec && con && con->get_local_close_code() == websocketpp::close::status::message_too_big) {
      bridge.countOversized(it->second, 0);
    }
    bridge.disconnect(it->second);
    handles.erase(it->second);
    ids.erase(it);
    client_count = handles.size();
    drain();  // also refreshes the counters' snapshot
  }

  void onMessage(Handle h, Server::message_ptr msg) {
    auto it = ids.find(h);
    if (it == ids.end()) return;
    const std::string& payload = msg->get_payload();
    if (msg->get_opcode() == websocketpp::frame::opcode::text) {
      bridge.onText(it->second, payload);
    } else {
      bridge.onBinary(it->second, reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
    }
    drain();
  }
};

WebSocketServer::WebSocketServer(WebSocketServerOptions options, BridgeOptions bridge_options, BridgeHandler* handler)
    : impl_(new Impl(std::move(options), std::move(bridge_options), handler)) {
  Impl& d = *impl_;
  d.server.clear_access_channels(websocketpp::log::alevel::all);
  d.server.clear_error_channels(websocketpp::log::elevel::all);
  d.server.init_asio(&d.io);
  d.server.set_reuse_addr(true);
  const std::size_t hard = d.options.hard_frame_limit ? d.options.hard_frame_limit
                                                      : 4 * d.bridge.options().max_frame_bytes;
  d.server.set_max_message_size(hard);
  d.server.set_max_http_body_size(64 * 1024);
  d.server.set_http_handler([&d](Handle h) { d.onHttp(h); });
  d.server.set_validate_handler([&d](Handle h) { return d.onValidate(h); });
  d.server.set_open_handler([&d](Handle h) { d.onOpen(h); });
  d.server.set_close_handler([&d](Handle h) { d.onClose(h); });
  d.server.set_fail_handler([&d](Handle h) { d.onClose(h); });
  d.server.set_message_handler([&d](Handle h, Server::message_ptr m) { d.onMessage(h, m); });
  d.timer.reset(new asio::steady_timer(d.io));
}

WebSocketServer::~WebSocketServer() { stop(); }

void WebSocketServer::start() {
  Impl& d = *impl_;
  if (d.running) return;
  const std::string& address = d.bridge.options().policy.bind_address;
  std::error_code ec;
  asio::ip::address ip = asio::ip::make_address(address == "localhost" ? "127.0.0.1" : address, ec);
  if (ec) throw std::runtime_error("bridge: bind address '" + address + "' is not an IP address: " + ec.message());
  d.server.listen(asio::ip::tcp::endpoint(ip, d.options.port), ec);
  if (ec) {
    throw std::runtime_error("bridge: cannot listen on " + address + ":" + std::to_string(d.options.port) + ": " +
                             ec.message());
  }
  d.server.start_accept(ec);
  if (ec) throw std::runtime_error("bridge: cannot accept on " + address + ": " + ec.message());
  d.port = d.server.get_local_endpoint(ec).port();
  d.arm();
  d.running = true;
  d.thread = std::thread([&d] {
    // Normal scheduling even when started from a real-time thread (the bridge may be a nodelet of the yokes'
    // manager): the browsers' traffic never competes with the loops.
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    pthread_setname_np(pthread_self(), "bridge_io");
    d.io.run();
  });
}

void WebSocketServer::stop() {
  Impl& d = *impl_;
  if (!d.running) return;
  d.running = false;
  asio::post(d.io, [&d] {
    std::error_code ec;
    d.timer->cancel();
    d.server.stop_listening(ec);
    for (auto& kv : d.handles) d.server.close(kv.second, websocketpp::close::status::going_away, "server stops", ec);
  });
  // Give the closes a moment to go out, then stop whatever is left.
  asio::post(d.io, [&d] {
    auto t = std::make_shared<asio::steady_timer>(d.io, std::chrono::milliseconds(100));
    t->async_wait([&d, t](const std::error_code&) { d.io.stop(); });
  });
  if (d.thread.joinable()) d.thread.join();
}

uint16_t WebSocketServer::port() const { return impl_->port; }

void WebSocketServer::post(std::function<void(Bridge&)> fn) {
  Impl* d = impl_.get();
  asio::post(d->io, [d, fn = std::move(fn)] {
    fn(d->bridge);
    d->drain();
  });
}

void WebSocketServer::publish(uint32_t channel_id, uint64_t t_ns, std::shared_ptr<const std::vector<uint8_t>> payload) {
  Impl* d = impl_.get();
  asio::post(d->io, [d, channel_id, t_ns, payload = std::move(payload)] {
    d->bridge.publish(channel_id, t_ns, payload->data(), payload->size());
    d->drain();
  });
}

BridgeCounters WebSocketServer::counters() const {
  std::lock_guard<std::mutex> lock(impl_->snapshot_mutex);
  return impl_->snapshot;
}

std::size_t WebSocketServer::clientCount() const { return impl_->client_count; }

}  // namespace bridge
}  // namespace active_yoke
