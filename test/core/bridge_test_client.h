// A Foxglove WebSocket client on websocketpp for the bridge's tests (test_bridge_server, the bridge rostest):
// connects with the subprotocol, collects every text (parsed) and binary frame it receives, and waits for them.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#include <nlohmann/json.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "active_yoke/core/bridge/protocol.h"

namespace active_yoke {
namespace test {

using nlohmann::json;
using bridge::kSubprotocol;

using WsClient = websocketpp::client<websocketpp::config::asio_client>;

// A Foxglove client on websocketpp, collecting what it receives.
class TestClient {
 public:
  explicit TestClient(const std::string& uri, bool subprotocol = true) {
    c_.clear_access_channels(websocketpp::log::alevel::all);
    c_.clear_error_channels(websocketpp::log::elevel::all);
    c_.init_asio();
    c_.set_open_handler([this](websocketpp::connection_hdl) { set([this] { open_ = true; }); });
    c_.set_close_handler([this](websocketpp::connection_hdl h) {
      auto con = c_.get_con_from_hdl(h);
      set([this, con] {
        closed_ = true;
        close_code_ = con->get_remote_close_code();
      });
    });
    c_.set_fail_handler([this](websocketpp::connection_hdl) { set([this] { closed_ = true; }); });
    c_.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr msg) {
      set([this, msg] {
        if (msg->get_opcode() == websocketpp::frame::opcode::text) {
          texts_.push_back(json::parse(msg->get_payload()));
        } else {
          binaries_.push_back(msg->get_payload());
        }
      });
    });
    std::error_code ec;
    auto con = c_.get_connection(uri, ec);
    if (ec) throw std::runtime_error(ec.message());
    if (subprotocol) con->add_subprotocol(kSubprotocol);
    hdl_ = con->get_handle();
    c_.connect(con);
    thread_ = std::thread([this] { c_.run(); });
  }
  ~TestClient() {
    std::error_code ec;
    c_.close(hdl_, websocketpp::close::status::normal, "", ec);
    c_.stop();
    thread_.join();
  }
  template <class Pred>
  bool waitFor(Pred pred, double seconds = 20.0) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, std::chrono::duration<double>(seconds), [&] { return pred(); });
  }
  bool waitOpen() { return waitFor([this] { return open_ || closed_; }) && open_; }
  void sendText(const std::string& s) { c_.send(hdl_, s, websocketpp::frame::opcode::text); }
  void sendBinary(const std::string& s) { c_.send(hdl_, s, websocketpp::frame::opcode::binary); }
  // Under the lock of waitFor only.
  std::vector<json> texts_;
  std::vector<std::string> binaries_;
  bool open_ = false, closed_ = false;
  int close_code_ = 0;
  std::size_t textCount() {
    std::lock_guard<std::mutex> l(m_);
    return texts_.size();
  }
  json text(std::size_t i) {
    std::lock_guard<std::mutex> l(m_);
    return texts_.at(i);
  }
  // The first text message with this op after index `from`.
  json waitOp(const std::string& op, std::size_t from = 0) {
    json found;
    waitFor([&] {
      for (std::size_t i = from; i < texts_.size(); ++i) {
        if (texts_[i]["op"] == op) {
          found = texts_[i];
          return true;
        }
      }
      return false;
    });
    return found;
  }

 private:
  template <class F>
  void set(F f) {
    {
      std::lock_guard<std::mutex> l(m_);
      f();
    }
    cv_.notify_all();
  }
  WsClient c_;
  websocketpp::connection_hdl hdl_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
};

}  // namespace test
}  // namespace active_yoke
