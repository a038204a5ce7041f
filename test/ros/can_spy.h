// A rostest's own peer on a virtual CAN bus (a can_hub's unix:<path>): it records every frame the hub delivers
// with its CLOCK_MONOTONIC arrival time, and reads an object of a node by SDO upload. What the drive did is then
// read where a bench engineer would read it, on the bus (its heartbeat's NMT state, its EMCY, its statusword),
// not from the node under test.
#pragma once

#include <time.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "active_yoke/core/can/can_transport.h"
#include "active_yoke/core/can/sdo_client.h"

namespace active_yoke {
namespace rostest {

inline double monotonicNow() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct SpiedFrame {
  double t;  // CLOCK_MONOTONIC arrival [s]
  can::CanFrame f;
};

class CanSpy {
 public:
  // Retries until the hub of the same launch listens (wall timeout [s]); throws if it never does.
  explicit CanSpy(const std::string& can_interface, double timeout = 30.0) {
    const double until = monotonicNow() + timeout;
    for (;;) {
      try {
        port_ = can::CanTransport::open(can_interface);
        break;
      } catch (const std::runtime_error&) {
        if (monotonicNow() > until) throw;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    thread_ = std::thread([this] { run(); });
  }
  ~CanSpy() {
    stop_ = true;
    thread_.join();
  }
  std::vector<SpiedFrame> snapshot() const {
    std::lock_guard<std::mutex> l(m_);
    return frames_;
  }
  // SDO upload of index:sub from `node` (expedited); nothing if aborted or no answer within timeout [s].
  std::optional<std::uint32_t> upload(std::uint8_t node, std::uint16_t index, std::uint8_t sub, double timeout = 1.0) {
    std::unique_lock<std::mutex> l(m_);
    request_ = Request{node, index, sub, timeout};
    done_ = false;
    cv_.wait(l, [this] { return done_; });
    return result_;
  }

 private:
  struct Request {
    std::uint8_t node;
    std::uint16_t index;
    std::uint8_t sub;
    double timeout;
  };
  void run() {
    std::optional<can::SdoClient> sdo;
    can::CanFrame f;
    while (!stop_) {
      port_.waitReadable(2);
      {
        std::lock_guard<std::mutex> l(m_);
        if (request_ && !sdo) {
          sdo.emplace(request_->node, request_->timeout);
          sdo->startUpload(request_->index, request_->sub, monotonicNow(), port_);
          request_.reset();
        }
      }
      while (port_.receive(f) == can::ReceiveResult::kFrame) {
        const double now = monotonicNow();
        if (sdo) sdo->onFrame(f, now, port_);
        std::lock_guard<std::mutex> l(m_);
        frames_.push_back({now, f});
      }
      if (sdo) {
        sdo->poll(monotonicNow(), port_);
        if (!sdo->busy()) {
          std::lock_guard<std::mutex> l(m_);
          result_ = sdo->state() == can::SdoState::kDone ? std::optional<std::uint32_t>(sdo->valueU32()) : std::nullopt;
          done_ = true;
          sdo.reset();
          cv_.notify_all();
        }
      }
    }
  }

  can::CanTransport port_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::vector<SpiedFrame> frames_;
  std::optional<Request> request_;
  std::optional<std::uint32_t> result_;
  bool done_ = true;
};

}  // namespace rostest
}  // namespace active_yoke
