// Staleness of one input of the feel (a topic from the simulator bridge): fresh while its last message is at
// most max_age old. Never received counts as stale. Time is passed in (seconds, any monotonic origin).
#pragma once

#include <limits>

namespace active_yoke {

class InputWatch {
 public:
  explicit InputWatch(double max_age = 0.2) : max_age_(max_age) {}
  void setMaxAge(double max_age) { max_age_ = max_age; }
  // stamp [s] of the latest message; a non-finite stamp (no message yet) is stale.
  bool fresh(double now, double stamp) const {
    return stamp == stamp && stamp > -std::numeric_limits<double>::infinity() && now - stamp <= max_age_ &&
           now - stamp >= -max_age_;  // a stamp from the far future is as suspicious as an old one
  }
  double maxAge() const { return max_age_; }

 private:
  double max_age_;
};

}  // namespace active_yoke
