// Per-subscription rate limit: at most one message per period-long bucket of the message timestamps
// (bucket = t / period), so a 1 kHz topic reaches a browser at exactly the configured rate, however the
// timestamps jitter, and a slower topic passes whole. Timestamps that go back (a restarted sim clock) start over.
#pragma once

#include <cmath>
#include <cstdint>

namespace active_yoke {
namespace bridge {

class Decimator {
 public:
  // max_rate_hz <= 0 or not finite: no limit.
  explicit Decimator(double max_rate_hz = 0.0) { setRate(max_rate_hz); }

  void setRate(double max_rate_hz) {
    period_ns_ = (std::isfinite(max_rate_hz) && max_rate_hz > 0.0)
                     ? static_cast<uint64_t>(std::llround(1e9 / max_rate_hz))
                     : 0;
    if (period_ns_ == 0 && std::isfinite(max_rate_hz) && max_rate_hz > 0.0) period_ns_ = 1;
    has_last_ = false;
  }

  uint64_t periodNs() const { return period_ns_; }

  // True: send the message stamped t_ns.
  bool accept(uint64_t t_ns) {
    if (period_ns_ == 0) return true;
    const uint64_t bucket = t_ns / period_ns_;
    if (has_last_ && bucket == last_bucket_) return false;
    has_last_ = true;
    last_bucket_ = bucket;
    return true;
  }

 private:
  uint64_t period_ns_ = 0;
  uint64_t last_bucket_ = 0;
  bool has_last_ = false;
};

}  // namespace bridge
}  // namespace active_yoke
