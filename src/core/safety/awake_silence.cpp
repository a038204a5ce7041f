#include "active_yoke/core/safety/awake_silence.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

AwakeSilence::AwakeSilence(double max_tick) : max_tick_(max_tick) {
  if (!std::isfinite(max_tick) || max_tick <= 0.0) {
    std::ostringstream os;
    os << "AwakeSilence: max_tick = " << max_tick << " s; allowed: a finite value > 0 s";
    throw std::invalid_argument(os.str());
  }
}

void AwakeSilence::heard(double now) {
  silence_ = 0.0;
  last_ = now;
  started_ = true;
  heard_any_ = true;
}

void AwakeSilence::tick(double now) {
  if (!std::isfinite(now)) return;
  if (started_) {
    const double gap = now - last_;
    if (gap > 0.0) silence_ += std::min(gap, max_tick_);
  }
  if (!started_ || now > last_) last_ = now;
  started_ = true;
}

}  // namespace active_yoke
