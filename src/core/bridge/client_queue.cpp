// Bounded per-client queue: see include/active_yoke/core/bridge/client_queue.h.
#include "active_yoke/core/bridge/client_queue.h"

#include <utility>

namespace active_yoke {
namespace bridge {

void ClientQueue::pushData(std::string data) {
  ++pushed_;
  if (data.size() > limits_.max_bytes || limits_.max_frames == 0) {
    ++dropped_;
    return;
  }
  while (data_frames_ >= limits_.max_frames || data_bytes_ + data.size() > limits_.max_bytes) dropOldestData();
  data_bytes_ += data.size();
  ++data_frames_;
  frames_.push_back(Frame{std::move(data), true, true});
}

void ClientQueue::pushControl(std::string data, bool binary) {
  ++control_frames_;
  frames_.push_back(Frame{std::move(data), binary, false});
}

void ClientQueue::pop() {
  const Frame& f = frames_.front();
  if (f.droppable) {
    --data_frames_;
    data_bytes_ -= f.data.size();
  } else {
    --control_frames_;
  }
  frames_.pop_front();
}

void ClientQueue::dropOldestData() {
  // The oldest droppable frame; control frames before it stay in order. Called only while data_frames_ > 0.
  for (auto it = frames_.begin(); it != frames_.end(); ++it) {
    if (!it->droppable) continue;
    --data_frames_;
    data_bytes_ -= it->data.size();
    frames_.erase(it);
    ++dropped_;
    return;
  }
}

}  // namespace bridge
}  // namespace active_yoke
