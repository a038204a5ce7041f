// Per-subscription rate limit: at most one message per period-long bucket of the message timestamps
// (bucket = t / period), so a 1 kHz topic reaches a browser at exactly the configured rate, however the
// timestamps jitter, and a slower topic passes whole. Timestamps that go back (a restarted sim clock) start over.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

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

  // Period-long buckets of period_ns (0 = no limit), as the Decimator(rate) whose periodNs() it was.
  static Decimator withPeriodNs(uint64_t period_ns) {
    Decimator d;
    d.period_ns_ = period_ns;
    return d;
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

// The bridge's decimation done where the messages arrive, before anything is serialized or handed to the I/O
// thread: a message passes when the Decimator of one of the distinct periods its clients asked (Bridge::
// channelPeriods) accepts it. Each client's own Decimator of period P then sees the first message of every
// P-bucket, which is what it accepts from the whole stream: the gate changes nothing of what a client gets, and a
// 1 kHz topic costs the bridge only the messages some client takes. No period (no subscriber): nothing passes;
// a period 0 (a client asked every message): everything passes.
class SourceGate {
 public:
  void setPeriods(const std::vector<uint64_t>& periods_ns) {
    all_ = false;
    decimators_.clear();
    for (uint64_t p : periods_ns) {
      if (p == 0) all_ = true;
      else decimators_.push_back(Decimator::withPeriodNs(p));
    }
  }
  bool open() const { return all_ || !decimators_.empty(); }

  bool accept(uint64_t t_ns) {
    bool pass = all_;
    for (Decimator& d : decimators_) pass = d.accept(t_ns) || pass;  // every decimator sees every message
    return pass;
  }

 private:
  bool all_ = false;
  std::vector<Decimator> decimators_;
};

}  // namespace bridge
}  // namespace active_yoke
