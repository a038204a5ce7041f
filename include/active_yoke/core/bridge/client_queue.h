// The outgoing queue of one client of the bridge, bounded in frames and bytes. Message data (the topics) is
// droppable: when the queue is full the client's OWN oldest message data goes, counted, so a slow or stalled
// browser loses its own history and never holds up the publisher or the other clients (foxglove_bridge's rule).
// Control frames (serverInfo, advertise, status, parameter values, service responses) are never dropped; a
// client that lets more than `max_control` of them pile up is to be disconnected (overflowed()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

namespace active_yoke {
namespace bridge {

struct Frame {
  std::string data;
  bool binary = false;
  bool droppable = false;  // message data
};

struct QueueLimits {
  std::size_t max_frames = 256;      // droppable frames held at most
  std::size_t max_bytes = 4u << 20;  // [bytes] droppable bytes held at most
  std::size_t max_control = 1024;    // control frames held before the client counts as overflowed
};

class ClientQueue {
 public:
  using Limits = QueueLimits;

  explicit ClientQueue(Limits limits = Limits()) : limits_(limits) {}

  // Message data: drops the oldest droppable frames (counted) until this one fits. A frame larger than
  // max_bytes on its own is dropped itself (counted). Never blocks.
  void pushData(std::string data);
  // Control frame (text or binary): always queued.
  void pushControl(std::string data, bool binary);

  bool empty() const { return frames_.empty(); }
  std::size_t size() const { return frames_.size(); }
  std::size_t dataFrames() const { return data_frames_; }
  std::size_t dataBytes() const { return data_bytes_; }
  bool overflowed() const { return control_frames_ > limits_.max_control; }
  const Frame& front() const { return frames_.front(); }
  void pop();

  uint64_t dropped() const { return dropped_; }
  uint64_t pushed() const { return pushed_; }
  const Limits& limits() const { return limits_; }

 private:
  void dropOldestData();

  Limits limits_;
  std::deque<Frame> frames_;
  std::size_t data_frames_ = 0;
  std::size_t data_bytes_ = 0;
  std::size_t control_frames_ = 0;
  uint64_t dropped_ = 0;
  uint64_t pushed_ = 0;
};

}  // namespace bridge
}  // namespace active_yoke
