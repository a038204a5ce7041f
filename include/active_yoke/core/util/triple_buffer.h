// Non-blocking hand-off of a small POD value from non-real-time threads (reconfigure, subscriber and
// service callbacks) to ONE real-time reader thread (the control loop).
//
// Triple buffer: the writer fills its private slot and atomically swaps it into the middle slot with a
// "fresh" flag; the reader swaps the middle slot into its private slot only when the flag is set. The
// reader never blocks, never spins and never sees a torn value, and there is no data race on the payload
// (unlike a seqlock, which reads the payload while it may be written). Writers are serialized by a mutex:
// they are non-real-time, so they may block each other; the reader never touches that mutex.
//
// Header-only. Not realtime_tools' RealtimeBox, which is a mutex box: this one never blocks the reader.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <type_traits>

namespace active_yoke {

template <typename T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable<T>::value, "TripleBuffer holds trivially copyable values only");

 public:
  explicit TripleBuffer(const T& initial = T{}) : slots_{initial, initial, initial} {}
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Any non-real-time thread. The value becomes visible to the next read().
  void write(const T& value) {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    slots_[back_] = value;
    const std::uint8_t previous = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh),
                                                   std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  // The single real-time reader: wait-free. Copies the newest written value into `out` and returns true if
  // it was written since the previous read(); otherwise copies the value it already had and returns false.
  bool read(T& out) {
    const bool fresh = takeFresh();
    out = slots_[front_];
    return fresh;
  }

  // The single real-time reader: reference to the newest value (valid until its next read()/latest()).
  const T& latest() {
    takeFresh();
    return slots_[front_];
  }

 private:
  bool takeFresh() {
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    return true;
  }

  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;

  T slots_[3];
  std::uint8_t front_ = 0;                 // owned by the reader
  std::atomic<std::uint8_t> middle_{1};    // shared: slot index | kFresh
  std::uint8_t back_ = 2;                  // owned by the writers (under writer_mutex_)
  std::mutex writer_mutex_;
};

}  // namespace active_yoke
