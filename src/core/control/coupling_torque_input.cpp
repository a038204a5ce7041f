#include "active_yoke/core/control/coupling_torque_input.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

CouplingTorqueInput::CouplingTorqueInput(bool lockstep, double timeout) : lockstep_(lockstep), timeout_(timeout) {
  if (!(std::isfinite(timeout) && timeout > 0.0)) {
    std::ostringstream os;
    os << "coupling_timeout = " << timeout << ": must be a finite number > 0 [s]";
    throw std::invalid_argument(os.str());
  }
}

void CouplingTorqueInput::answered(std::uint64_t cycle) {
  have_answered_ = true;
  answered_cycle_ = cycle;
}

bool CouplingTorqueInput::torqueFor(std::uint64_t cycle, double& torque) const {
  if (lockstep_) {
    if (cycle == 0) {
      torque = 0.0;
      return true;
    }
    const Sample& s = ring_[(cycle - 1) % kRing];
    if (!s.valid || s.cycle != cycle - 1) return false;
    torque = s.torque;
    return true;
  }
  const Sample& s = latest_;
  torque = (s.valid && s.cycle <= cycle && cycle - s.cycle <= kRealtimeMaxAge) ? s.torque : 0.0;
  return true;
}

CouplingTorqueInput::StateDecision CouplingTorqueInput::onState(std::uint64_t cycle, double now) {
  StateDecision d;
  // Stepping the law again for a re-sent state would make the run depend on how often it was re-sent.
  if (have_answered_ && cycle == answered_cycle_) {
    d.action = StateDecision::Action::kResend;
    return d;
  }
  // The held state itself again: it still waits for the same torque.
  if (pending_ && cycle == pending_cycle_) {
    d.action = StateDecision::Action::kDefer;
    return d;
  }
  if (pending_) {
    // The hardware moved on without our answer (its own timeout): the held state is answered now, uncoupled.
    d.answer_pending_uncoupled = true;
    pending_ = false;
    ++timeouts_;
    answered(pending_cycle_);
  }
  if (torqueFor(cycle, d.torque)) {
    d.action = StateDecision::Action::kAnswer;
    answered(cycle);
    return d;
  }
  d.action = StateDecision::Action::kDefer;
  pending_ = true;
  pending_cycle_ = cycle;
  pending_since_ = now;
  return d;
}

bool CouplingTorqueInput::onTorque(std::uint64_t cycle, double torque) {
  Sample s;
  s.cycle = cycle;
  s.torque = torque;
  s.valid = true;
  ring_[cycle % kRing] = s;
  latest_ = s;
  if (pending_ && pending_cycle_ > 0 && cycle == pending_cycle_ - 1) {
    pending_ = false;
    answered(pending_cycle_);
    return true;
  }
  return false;
}

bool CouplingTorqueInput::onTimer(double now) {
  if (!pending_ || now - pending_since_ < timeout_) return false;
  pending_ = false;
  ++timeouts_;
  answered(pending_cycle_);
  return true;
}

}  // namespace active_yoke
