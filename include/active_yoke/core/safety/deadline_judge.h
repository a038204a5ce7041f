// Whether the controller answered each state in time, for the monitor's deadline-miss trip.
// The command answering cycle j is judged when the state of cycle j + 1 + command_slack arrives: states and
// commands come over different connections (from different processes with plain nodes), so a command may be
// read after the next state although it was sent first. In lockstep it reached the clock before that state
// existed; only a clock timeout makes a real miss there, hence a large lockstep slack.
// Not a miss: a cycle before the first command (the controller was not up yet), a cycle whose state was never
// seen (nothing to answer: the stale check covers it), any state within startup_grace of the first state while
// no command has been seen yet (nodes and subscriptions connect in any order). A re-sent state (the lockstep
// clock re-sends t_0) is nothing new and is not judged. Allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace active_yoke {

class DeadlineJudge {
 public:
  static constexpr std::size_t kRing = 1024;  // cycles remembered; command_slack must be at most kRing - 2

  enum class Verdict {
    kRepeated,  // the state of the cycle seen last, again: ignore it
    kOnTime,    // the judged command was in time, or nothing was due
    kMissed,    // the command of cycle cycle - 1 - command_slack never came
  };

  // command_slack [cycles] <= kRing - 2, startup_grace [s] >= 0; throws std::invalid_argument naming the value.
  DeadlineJudge(std::uint64_t command_slack, double startup_grace);

  void onCommand(std::uint64_t cycle);
  // A restarted hardware: forget every cycle seen (its count starts again); the totals stay.
  void restart();
  // A state of `cycle` stamped `stamp` [s] (its header stamp).
  Verdict onState(std::uint64_t cycle, double stamp);

  std::uint64_t commandSlack() const { return slack_; }
  std::uint64_t missedTotal() const { return missed_total_; }

 private:
  static constexpr std::uint64_t kNoCycle = ~std::uint64_t{0};

  std::uint64_t slack_;
  double grace_;
  std::array<std::uint64_t, kRing> command_seen_;
  std::array<std::uint64_t, kRing> state_seen_;
  bool have_command_ = false;
  std::uint64_t first_command_cycle_ = 0;
  bool have_state_ = false;
  std::uint64_t last_state_cycle_ = 0;
  double first_state_stamp_ = 0.0;
  std::uint64_t missed_total_ = 0;
};

}  // namespace active_yoke
