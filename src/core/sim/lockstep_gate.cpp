#include "active_yoke/core/sim/lockstep_gate.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

namespace {
constexpr double kFirstTickResend = 0.5;  // [s] wall: late starters catch t_0 quickly whatever the timeout

void require(bool ok, const char* name, double value, const char* range) {
  if (ok) return;
  std::ostringstream os;
  os << name << " = " << value << ": must be " << range;
  throw std::invalid_argument(os.str());
}
}  // namespace

LockstepGate::LockstepGate(const Config& config, bool held)
    : config_(config), held_(held), gate_recorder_(config.gate_recorder) {
  require(config.participants >= 1, "participants", static_cast<double>(config.participants), ">= 1");
  require(std::isfinite(config.timeout) && config.timeout > 0.0, "timeout", config.timeout, "> 0 [s]");
  require(std::isfinite(config.duration) && config.duration >= 0.0, "duration", config.duration, ">= 0 [s]");
  require(config.period_ns > 0, "period_ns", static_cast<double>(config.period_ns), "> 0 [ns]");
  require(config.recorder_window >= 1, "recorder_window", static_cast<double>(config.recorder_window),
          ">= 1 [cycles]");
  require(std::isfinite(config.recorder_timeout) && config.recorder_timeout > 0.0, "recorder_timeout",
          config.recorder_timeout, "> 0 [s]");
  have_command_.assign(config.participants, false);
  have_coupling_.assign(config.participants, false);
  missing_command_.assign(config.participants, false);
  missing_coupling_.assign(config.participants, false);
}

LockstepGate::Step LockstepGate::start(double now) {
  Step step;
  tick(now, step);
  return step;
}

LockstepGate::Step LockstepGate::release(double now) {
  Step step;
  if (!held_) return step;
  held_ = false;
  tick(now, step);
  return step;
}

LockstepGate::Step LockstepGate::onCommand(std::size_t participant, std::uint64_t cycle, double now) {
  return mark(have_command_, participant, cycle, now);
}

LockstepGate::Step LockstepGate::onCoupling(std::size_t participant, std::uint64_t cycle, double now) {
  if (!config_.gate_coupling) return Step{};
  return mark(have_coupling_, participant, cycle, now);
}

LockstepGate::Step LockstepGate::mark(std::vector<bool>& flags, std::size_t participant, std::uint64_t cycle,
                                      double now) {
  Step step;
  if (participant >= flags.size() || cycle < k_) return step;  // an answer to an earlier tick (a repeated t_0)
  flags[participant] = true;
  if (complete()) advance(now, step);
  return step;
}

bool LockstepGate::complete() const {
  for (std::size_t i = 0; i < have_command_.size(); ++i)
    if (!have_command_[i] || (config_.gate_coupling && !have_coupling_[i])) return false;
  return true;
}

bool LockstepGate::recorderAllows(std::uint64_t k) const {
  return k <= config_.recorder_window || (have_recorder_ack_ && recorder_acked_ + config_.recorder_window >= k);
}

void LockstepGate::advance(double now, Step& step) {
  if (held_) return;
  const double next_t = static_cast<double>((k_ + 1) * config_.period_ns) * 1e-9;
  if (config_.duration > 0.0 && next_t > config_.duration + 0.5e-9 * config_.period_ns) {
    if (!finished_) {
      finished_ = true;
      step.finished = true;
    }
    return;
  }
  if (gate_recorder_ && !recorderAllows(k_ + 1)) {
    if (!blocked_on_recorder_) blocked_since_ = now;
    blocked_on_recorder_ = true;  // the next acknowledgement ticks
    return;
  }
  ++k_;
  tick(now, step);
}

void LockstepGate::tick(double now, Step& step) {
  std::fill(have_command_.begin(), have_command_.end(), false);
  std::fill(have_coupling_.begin(), have_coupling_.end(), false);
  deadline_ = now + (k_ == 0 ? std::min(config_.timeout, kFirstTickResend) : config_.timeout);
  step.tick = true;
}

LockstepGate::Step LockstepGate::onRecorderAck(std::uint64_t cycle, double now) {
  Step step;
  recorder_acked_ = std::max(recorder_acked_, cycle);
  have_recorder_ack_ = true;
  last_recorder_ack_ = now;
  if (blocked_on_recorder_ && recorderAllows(k_ + 1)) {
    blocked_on_recorder_ = false;
    ++k_;
    tick(now, step);
  }
  return step;
}

void LockstepGate::noteMissing() {
  for (std::size_t i = 0; i < have_command_.size(); ++i) {
    missing_command_[i] = !have_command_[i];
    missing_coupling_[i] = config_.gate_coupling && !have_coupling_[i];
  }
}

LockstepGate::Step LockstepGate::onTimer(double now) {
  Step step;
  if (held_) return step;
  if (blocked_on_recorder_) {
    const double since = have_recorder_ack_ ? std::max(last_recorder_ack_, blocked_since_) : blocked_since_;
    if (now - since < config_.recorder_timeout) return step;
    step.recorder_given_up = true;
    gate_recorder_ = false;
    blocked_on_recorder_ = false;
    ++k_;
    tick(now, step);
    return step;
  }
  if (finished_ || now < deadline_) return step;
  noteMissing();
  if (k_ == 0) {
    const auto saved_command = have_command_, saved_coupling = have_coupling_;
    tick(now, step);  // t_0 again, keeping what already answered
    have_command_ = saved_command;
    have_coupling_ = saved_coupling;
    step.resent_first = true;
    return step;
  }
  ++timeouts_;
  step.timed_out = true;
  advance(now, step);
  return step;
}

}  // namespace active_yoke
