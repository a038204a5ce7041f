// Which coupling torque the controller adds to a state of cycle k, and when it may answer that state.
// Lockstep: state k uses exactly the torque of cycle k - 1 (cycle 0 uses 0), so a state whose torque has not
// come yet is held (pending) until the torque arrives, ~coupling_timeout of wall time passes, or the next state
// arrives (the hardware moved on: the held state is answered uncoupled). Realtime: the latest torque if it is
// at most kRealtimeMaxAge cycles old, else 0; a state is never held.
// Time is passed in (seconds on any monotonic clock), so the class holds no clock. Allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace active_yoke {

class CouplingTorqueInput {
 public:
  static constexpr std::size_t kRing = 8;               // lockstep keeps the torques of the last few cycles
  static constexpr std::uint64_t kRealtimeMaxAge = 3;   // [cycles]

  // What to do with a state that just arrived.
  struct StateDecision {
    enum class Action {
      kResend,  // the state of the cycle answered last, again (lockstep re-sends t_0): re-send that command
      kAnswer,  // answer it now with `torque`
      kDefer,   // hold it until its torque comes (answerOnTorque) or it times out (answerOnTimeout)
    };
    Action action = Action::kAnswer;
    double torque = 0.0;  // [N.m], for kAnswer
    // Before acting on this state, answer the state held until now with 0 N.m (counted as a timeout).
    bool answer_pending_uncoupled = false;
  };

  // lockstep: pair by cycle and hold; timeout [s] > 0: how long a held state waits for its torque.
  // Throws std::invalid_argument naming a bad timeout.
  CouplingTorqueInput(bool lockstep, double timeout);

  StateDecision onState(std::uint64_t cycle, double now);

  // A coupling torque [N.m] for `cycle`. True if it releases the held state: answer it with this torque.
  bool onTorque(std::uint64_t cycle, double torque);

  // True if the held state has waited `timeout` or longer at `now`: answer it with 0 N.m.
  bool onTimer(double now);

  // The torque for a state of `cycle` if it can be answered now (lockstep: exactly cycle - 1 is in).
  bool torqueFor(std::uint64_t cycle, double& torque) const;

  bool pending() const { return pending_; }
  std::uint64_t pendingCycle() const { return pending_cycle_; }
  double pendingSince() const { return pending_since_; }
  std::uint64_t timeouts() const { return timeouts_; }  // states answered uncoupled for want of their torque
  bool lockstep() const { return lockstep_; }

 private:
  struct Sample {
    std::uint64_t cycle = 0;
    double torque = 0.0;
    bool valid = false;
  };

  void answered(std::uint64_t cycle);

  bool lockstep_;
  double timeout_;
  std::array<Sample, kRing> ring_{};
  Sample latest_;
  bool pending_ = false;
  std::uint64_t pending_cycle_ = 0;
  double pending_since_ = 0.0;
  bool have_answered_ = false;
  std::uint64_t answered_cycle_ = 0;
  std::uint64_t timeouts_ = 0;
};

}  // namespace active_yoke
