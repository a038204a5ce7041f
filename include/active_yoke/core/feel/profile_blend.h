// Blending from one profile to the next on a switch: F = (1 - s) F_old + s F_new with s the smoothstep
// 3 w^2 - 2 w^3 of w = elapsed / blend_time, so the force (and its rate) is continuous: a switch is never a
// force step. A switch asked for during a blend waits for it to end (at most one blend_time).
#pragma once

#include <algorithm>

namespace active_yoke {

class ProfileBlend {
 public:
  void start(double blend_time) {
    duration_ = blend_time > 0.0 ? blend_time : 0.0;
    w_ = duration_ > 0.0 ? 0.0 : 1.0;
  }
  void update(double dt) {
    if (w_ < 1.0) w_ = duration_ > 0.0 ? std::min(1.0, w_ + dt / duration_) : 1.0;
  }
  bool blending() const { return w_ < 1.0; }
  double progress() const { return w_; }                            // [0, 1]
  double weight() const { return w_ * w_ * (3.0 - 2.0 * w_); }     // s of the new profile [0, 1]

 private:
  double duration_ = 0.0;
  double w_ = 1.0;
};

}  // namespace active_yoke
