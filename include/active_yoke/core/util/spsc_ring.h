// A fixed-capacity single-producer/single-consumer ring: the producer (a 1 kHz thread) copies an element into a
// slot without waiting and without allocating (the slots are assigned in place, so strings and arrays no longer
// than the prototype's reuse their storage); the consumer takes them in order. When the ring is full the new
// element is refused (the caller counts it): the producer never waits for a slow consumer.
#pragma once

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace active_yoke {

template <class T>
class SpscRing {
 public:
  explicit SpscRing(std::size_t capacity = 1, const T& prototype = T()) { reset(capacity, prototype); }

  // Not concurrent with push/pop.
  void reset(std::size_t capacity, const T& prototype = T()) {
    if (capacity == 0) throw std::invalid_argument("SpscRing: capacity must be at least 1");
    slots_.assign(capacity + 1, prototype);
    head_.store(0);
    tail_.store(0);
  }

  std::size_t capacity() const { return slots_.size() - 1; }

  // Producer. False: full, `value` not stored.
  bool push(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = advance(head);
    if (next == tail_.load(std::memory_order_acquire)) return false;
    slots_[head] = value;
    head_.store(next, std::memory_order_release);
    return true;
  }

  // Consumer: calls f(element) for the oldest element, then frees its slot. False: empty.
  template <class F>
  bool pop(F&& f) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    f(static_cast<const T&>(slots_[tail]));
    tail_.store(advance(tail), std::memory_order_release);
    return true;
  }

 private:
  std::size_t advance(std::size_t i) const { return i + 1 == slots_.size() ? 0 : i + 1; }

  std::vector<T> slots_;
  std::atomic<std::size_t> head_{0}, tail_{0};
};

}  // namespace active_yoke
