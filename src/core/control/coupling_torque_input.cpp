#include "active_yoke/core/control/coupling_torque_input.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

CouplingTorqueInput::CouplingTorqueInput(bool lockstep, double timeout, std::uint64_t fade_cycles)
    : lockstep_(lockstep), timeout_(timeout), fade_cycles_(fade_cycles), weight_steps_(fade_cycles) {
  if (!(std::isfinite(timeout) && timeout > 0.0)) {
    std::ostringstream os;
    os << "coupling_timeout = " << timeout << ": must be a finite number > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  if (fade_cycles < 1 || fade_cycles > 100000) {
    std::ostringstream os;
    os << "coupling fade = " << fade_cycles << " cycles: must be in [1, 100000] cycles";
    throw std::invalid_argument(os.str());
  }
}

double CouplingTorqueInput::onTime(double torque) {
  held_ = torque;
  have_held_ = true;
  if (weight_steps_ < fade_cycles_) ++weight_steps_;
  weight_ = static_cast<double>(weight_steps_) / static_cast<double>(fade_cycles_);
  return weight_ * torque;
}

double CouplingTorqueInput::late() {
  // Before the first torque there is nothing to hold and nothing late (an uncoupled yoke).
  if (!have_held_) return 0.0;
  ++late_answers_;
  if (weight_steps_ > 0) --weight_steps_;
  weight_ = static_cast<double>(weight_steps_) / static_cast<double>(fade_cycles_);
  return weight_ * held_;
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
  if (!(s.valid && s.cycle <= cycle && cycle - s.cycle <= kRealtimeMaxAge)) return false;
  torque = s.torque;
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
    d.pending_torque = late();
    pending_ = false;
    ++timeouts_;
    answered(pending_cycle_);
  }
  double raw = 0.0;
  if (torqueFor(cycle, raw)) {
    d.action = StateDecision::Action::kAnswer;
    d.torque = onTime(raw);
    answered(cycle);
    return d;
  }
  if (!lockstep_) {  // realtime never holds a state: the late torque is held and fades
    d.action = StateDecision::Action::kAnswer;
    d.torque = late();
    answered(cycle);
    return d;
  }
  d.action = StateDecision::Action::kDefer;
  pending_ = true;
  pending_cycle_ = cycle;
  pending_since_ = now;
  return d;
}

bool CouplingTorqueInput::onTorque(std::uint64_t cycle, double torque, double& answer) {
  Sample s;
  s.cycle = cycle;
  s.torque = torque;
  s.valid = true;
  ring_[cycle % kRing] = s;
  latest_ = s;
  if (pending_ && pending_cycle_ > 0 && cycle == pending_cycle_ - 1) {
    pending_ = false;
    answered(pending_cycle_);
    answer = onTime(torque);
    return true;
  }
  return false;
}

bool CouplingTorqueInput::onTimer(double now, double& answer) {
  if (!pending_ || now - pending_since_ < timeout_) return false;
  pending_ = false;
  answer = late();
  ++timeouts_;
  answered(pending_cycle_);
  return true;
}

}  // namespace active_yoke
