// Preallocated messages for a 1 kHz publisher (ROS-free: any type held by boost::shared_ptr): roscpp hands a published boost::shared_ptr to every subscriber in
// the same process (zero copy), so a message must not be rewritten while a subscriber holds it. The pool hands
// out the next message that nobody but the pool holds (use_count 1) and allocates only when every one is still
// held (a subscriber that lags by the whole pool), which it counts.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

namespace active_yoke {

template <class Msg>
class MessagePool {
 public:
  // `prototype` sizes the messages' strings and arrays.
  explicit MessagePool(std::size_t size = 256, const Msg& prototype = Msg()) : prototype_(prototype) {
    pool_.reserve(size);
    for (std::size_t i = 0; i < size; ++i) pool_.push_back(boost::make_shared<Msg>(prototype));
  }

  // One thread only (the loop). The returned message holds whatever it held last: the caller sets every field.
  boost::shared_ptr<Msg> acquire() {
    for (std::size_t probe = 0; probe < pool_.size(); ++probe) {
      const std::size_t i = next_;
      next_ = next_ + 1 == pool_.size() ? 0 : next_ + 1;
      if (pool_[i].use_count() == 1) {
        // The last holder's release happened before (its count decrement); its reads of the message too.
        std::atomic_thread_fence(std::memory_order_acquire);
        return pool_[i];
      }
    }
    allocations_.fetch_add(1, std::memory_order_relaxed);
    return boost::make_shared<Msg>(prototype_);
  }

  // Messages allocated because the whole pool was held (0 in a healthy run).
  std::uint64_t allocations() const { return allocations_.load(std::memory_order_relaxed); }

 private:
  Msg prototype_;
  std::vector<boost::shared_ptr<Msg>> pool_;
  std::size_t next_ = 0;
  std::atomic<std::uint64_t> allocations_{0};
};

}  // namespace active_yoke
