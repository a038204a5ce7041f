#include "active_yoke/core/safety/deadline_judge.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

DeadlineJudge::DeadlineJudge(std::uint64_t command_slack, double startup_grace)
    : slack_(command_slack), grace_(startup_grace) {
  if (command_slack > kRing - 2) {
    std::ostringstream os;
    os << "command_slack_cycles = " << command_slack << ": must be in [0, " << kRing - 2 << "] [cycles]";
    throw std::invalid_argument(os.str());
  }
  if (!(std::isfinite(startup_grace) && startup_grace >= 0.0)) {
    std::ostringstream os;
    os << "startup_grace = " << startup_grace << ": must be a finite number >= 0 [s]";
    throw std::invalid_argument(os.str());
  }
  command_seen_.fill(kNoCycle);
  state_seen_.fill(kNoCycle);
}

void DeadlineJudge::restart() {
  command_seen_.fill(kNoCycle);
  state_seen_.fill(kNoCycle);
  have_command_ = false;
  first_command_cycle_ = 0;
  have_state_ = false;
  last_state_cycle_ = 0;
  first_state_stamp_ = 0.0;
}

void DeadlineJudge::onCommand(std::uint64_t cycle) {
  if (!have_command_) first_command_cycle_ = cycle;
  have_command_ = true;
  command_seen_[cycle % kRing] = cycle;
}

DeadlineJudge::Verdict DeadlineJudge::onState(std::uint64_t cycle, double stamp) {
  if (have_state_ && cycle == last_state_cycle_) return Verdict::kRepeated;
  if (!have_state_) first_state_stamp_ = stamp;
  const bool in_grace = !have_command_ && stamp - first_state_stamp_ < grace_;
  bool on_time = true;
  if (have_state_ && !in_grace && cycle >= slack_ + 1) {
    const std::uint64_t j = cycle - 1 - slack_;
    const bool before_first = have_command_ && j < first_command_cycle_;
    const bool state_seen = state_seen_[j % kRing] == j;
    on_time = before_first || !state_seen || (have_command_ && command_seen_[j % kRing] == j);
  }
  state_seen_[cycle % kRing] = cycle;
  have_state_ = true;
  last_state_cycle_ = cycle;
  if (on_time) return Verdict::kOnTime;
  ++missed_total_;
  return Verdict::kMissed;
}

}  // namespace active_yoke
