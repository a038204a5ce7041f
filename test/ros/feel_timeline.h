// Shared by the feel rostests: a sim-time timeline that publishes the simulator bridge's inputs from the /clock
// callback (every `period_ms` of sim time, stamped with that time), and look-ups of FeelState by stamp.
#pragma once

#include <rosgraph_msgs/Clock.h>

#include <cmath>
#include <functional>
#include <vector>

#include "active_yoke/FeelState.h"
#include "suite_fixture.h"

namespace active_yoke {
namespace rostest {

class SimTimeline {
 public:
  // `tick(t_ms, stamp)` on every tick that is a multiple of period_ms.
  SimTimeline(ros::NodeHandle& nh, long period_ms, std::function<void(long, const ros::Time&)> tick)
      : period_ms_(period_ms), tick_(std::move(tick)) {
    sub_ = nh.subscribe<rosgraph_msgs::Clock>("/clock", 64, [this](const rosgraph_msgs::Clock::ConstPtr& c) {
      const long t_ms = std::lround(c->clock.toSec() * 1000.0);
      if (t_ms <= last_ms_ || t_ms % period_ms_ != 0) return;
      last_ms_ = t_ms;
      tick_(t_ms, c->clock);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }

 private:
  long period_ms_;
  long last_ms_ = -1;
  std::function<void(long, const ros::Time&)> tick_;
  ros::Subscriber sub_;
};

// The newest FeelState stamped at or before t [s] (null if none).
inline FeelState::ConstPtr stateAt(const std::vector<FeelState::ConstPtr>& v, double t) {
  FeelState::ConstPtr best;
  for (const auto& m : v)
    if (m->header.stamp.toSec() <= t + 1e-9) best = m;
  return best;
}

// The largest change of f between consecutive FeelStates stamped in [t0, t1].
inline double maxStep(const std::vector<FeelState::ConstPtr>& v, double t0, double t1,
                      const std::function<double(const FeelState&)>& f) {
  double worst = 0.0;
  const FeelState* prev = nullptr;
  for (const auto& m : v) {
    const double t = m->header.stamp.toSec();
    if (t < t0 || t > t1) continue;
    if (prev) worst = std::max(worst, std::abs(f(*m) - f(*prev)));
    prev = m.get();
  }
  return worst;
}

}  // namespace rostest
}  // namespace active_yoke
