#include "active_yoke/core/coupling/state_pairing.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

bool finiteCouplingInput(const CouplingYokeInput& in) {
  return std::isfinite(in.theta_y) && std::isfinite(in.omega_y) && std::isfinite(in.torque_measured);
}

namespace {
void requirePositive(const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream os;
  os << name << " = " << value << ": must be a finite number > 0 [s]";
  throw std::invalid_argument(os.str());
}
}  // namespace

StatePairing::StatePairing(bool lockstep, double stale_timeout, double lockstep_timeout)
    : lockstep_(lockstep), stale_timeout_(stale_timeout), lockstep_timeout_(lockstep_timeout) {
  requirePositive("stale_timeout", stale_timeout);
  requirePositive("lockstep_timeout", lockstep_timeout);
}

bool StatePairing::fresh(const Slot& s, double now) const {
  return s.have && now - s.stamp <= stale_timeout_ && finiteCouplingInput(s.input);
}

StatePairing::Decision StatePairing::compute(bool pilot_fresh, bool copilot_fresh) const {
  Decision d;
  d.action = Decision::Action::kCompute;
  d.fresh = {{pilot_fresh, copilot_fresh}};
  return d;
}

StatePairing::Decision StatePairing::onState(int yoke, std::uint64_t cycle, double stamp,
                                             const CouplingYokeInput& input, double now, double wall) {
  Slot& slot = slots_[yoke];
  slot.have = true;
  slot.cycle = cycle;
  slot.stamp = stamp;
  slot.input = input;
  const Slot& other = slots_[1 - yoke];

  if (lockstep_) {
    if (computed_any_ && cycle < last_computed_cycle_) return Decision{};  // late half of a timed-out pair
    if (computed_any_ && cycle == last_computed_cycle_) {
      Decision d;
      if (answers_[yoke].have && answers_[yoke].cycle == cycle) d.action = Decision::Action::kResend;
      return d;
    }
    if (other.have && other.cycle == cycle) {
      waiting_for_pair_ = false;
      return compute(finiteCouplingInput(slots_[kPilot].input), finiteCouplingInput(slots_[kCopilot].input));
    }
    waiting_for_pair_ = true;
    pair_since_ = wall;
    return Decision{};
  }

  const bool pilot_fresh = fresh(slots_[kPilot], now);
  if (yoke == kPilot || !pilot_fresh) return compute(pilot_fresh, fresh(slots_[kCopilot], now));
  return Decision{};
}

StatePairing::Decision StatePairing::onWatchdog(double now, double wall) {
  if (lockstep_) {
    if (!waiting_for_pair_ || !computed_any_ || wall - pair_since_ < lockstep_timeout_) return Decision{};
    // One yoke's state of this cycle never came: that yoke is stale for this cycle.
    waiting_for_pair_ = false;
    ++lockstep_timeouts_;
    const std::uint64_t k = std::max(slots_[kPilot].have ? slots_[kPilot].cycle : 0,
                                     slots_[kCopilot].have ? slots_[kCopilot].cycle : 0);
    auto present = [&](const Slot& s) { return s.have && s.cycle == k && finiteCouplingInput(s.input); };
    return compute(present(slots_[kPilot]), present(slots_[kCopilot]));
  }
  // The watchdog's clock starts with the pairing, so the first link-loss report comes one stale_timeout in.
  if (!have_compute_time_) {
    have_compute_time_ = true;
    last_compute_ = wall;
  }
  if (wall - last_compute_ < stale_timeout_) return Decision{};
  return compute(fresh(slots_[kPilot], now), fresh(slots_[kCopilot], now));
}

double StatePairing::computed(const std::array<bool, 2>& fresh, double wall, std::array<Answer, 2>& answers) {
  last_compute_ = wall;
  have_compute_time_ = true;
  const std::uint64_t latest = std::max(slots_[kPilot].cycle, slots_[kCopilot].cycle);
  std::uint64_t cycle = 0;
  double stamp = 0.0;
  for (int i : {kPilot, kCopilot}) {
    Answer& a = answers_[i];
    if (!slots_[i].have) continue;
    a.have = true;
    a.stamp = slots_[i].stamp;
    a.cycle = slots_[i].cycle;
    a.publish = !lockstep_ || fresh[i];
    // Not published now: answered with the pair's cycle if its state comes late (onState's kResend).
    if (!a.publish) {
      a.cycle = latest;
      continue;
    }
    if (slots_[i].cycle >= cycle) {
      cycle = slots_[i].cycle;
      stamp = slots_[i].stamp;
    }
  }
  if (lockstep_) {
    computed_any_ = true;
    last_computed_cycle_ = latest;
  }
  answers = answers_;
  return stamp;
}

}  // namespace active_yoke
