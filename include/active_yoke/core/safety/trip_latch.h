// The hardware's own latch of a monitor trip (issue 18 item 11). The monitor latches its trip, but a monitor that
// is reloaded (nodelet unload/load, a respawned node) starts untripped and would say "not tripped" at once: the
// drive would be enabled again without anyone having called safety/reset. So the hardware keeps every trip it
// sees until a verdict shows a reset: the same monitor run with more resets than at the trip, or another monitor
// run with at least one reset (someone reset the reloaded monitor). Allocation-free, for the verdict callback.
#pragma once

#include <cstdint>

namespace active_yoke {

class TripLatch {
 public:
  // One verdict of the monitor (already screened for its sender). Returns latched().
  bool onVerdict(bool tripped, std::uint32_t monitor_run, std::uint32_t resets) {
    if (tripped) {
      latched_ = true;
      run_ = monitor_run;
      resets_ = resets;
    } else if (latched_ && ((monitor_run == run_ && resets > resets_) || (monitor_run != run_ && resets > 0))) {
      latched_ = false;
    }
    return latched_;
  }
  bool latched() const { return latched_; }

 private:
  bool latched_ = false;
  std::uint32_t run_ = 0;
  std::uint32_t resets_ = 0;
};

}  // namespace active_yoke
