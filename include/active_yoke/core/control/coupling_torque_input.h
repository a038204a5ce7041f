// Which coupling torque the controller adds to a state of cycle k, and when it may answer that state.
// Lockstep: state k uses exactly the torque of cycle k - 1 (cycle 0 uses 0), so a state whose torque has not
// come yet is held (pending) until the torque arrives, ~coupling_timeout of wall time passes, or the next state
// arrives (the hardware moved on). Realtime: the latest torque if it is at most kRealtimeMaxAge cycles old; a
// state is never held.
// A late torque (realtime: none newer than kRealtimeMaxAge cycles; lockstep: a held state answered without its
// torque) is never a step: the last torque received is held and faded linearly to 0 over fade_cycles cycles
// (a weight w falling by 1/fade_cycles per late state), and when torques come again w rises back at the same
// rate, so up to 40 N.m of rigid coupling never switches in or out of the admittance input within one cycle.
// Late answers are counted (lateAnswers(), reported in the controller's diagnostics).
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
    // Before acting on this state, answer the state held until now with `pending_torque` (its torque never
    // came: the held, fading one; counted as a timeout).
    bool answer_pending_uncoupled = false;
    double pending_torque = 0.0;  // [N.m]
  };

  // lockstep: pair by cycle and hold; timeout [s] > 0: how long a held state waits for its torque;
  // fade_cycles >= 1: the cycles a late torque takes to fade from the last one received to 0.
  // Throws std::invalid_argument naming a bad value.
  CouplingTorqueInput(bool lockstep, double timeout, std::uint64_t fade_cycles = kDefaultFadeCycles);
  static constexpr std::uint64_t kDefaultFadeCycles = 100;

  StateDecision onState(std::uint64_t cycle, double now);

  // A coupling torque [N.m] for `cycle`. True if it releases the held state: answer it with `answer` [N.m]
  // (the torque, weighted by the fade-in after late ones).
  bool onTorque(std::uint64_t cycle, double torque, double& answer);

  // True if the held state has waited `timeout` or longer at `now`: answer it with `answer` [N.m] (the held,
  // fading torque).
  bool onTimer(double now, double& answer);

  // The raw torque for a state of `cycle` if it can be answered now (lockstep: exactly cycle - 1 is in;
  // realtime: false when the latest is too old or none came). No fade applied, no state changed.
  bool torqueFor(std::uint64_t cycle, double& torque) const;

  bool pending() const { return pending_; }
  std::uint64_t pendingCycle() const { return pending_cycle_; }
  double pendingSince() const { return pending_since_; }
  std::uint64_t timeouts() const { return timeouts_; }  // lockstep: held states answered without their torque
  std::uint64_t lateAnswers() const { return late_answers_; }  // states answered with the held, fading torque
  double weight() const { return weight_; }  // the fade weight in force [-], 1 = the torque as received
  std::uint64_t fadeCycles() const { return fade_cycles_; }
  bool lockstep() const { return lockstep_; }

 private:
  struct Sample {
    std::uint64_t cycle = 0;
    double torque = 0.0;
    bool valid = false;
  };

  void answered(std::uint64_t cycle);
  double onTime(double torque);  // a torque received in time: remembered, weight rises toward 1
  double late();                 // no torque in time: the held one, weight falls toward 0 (counted)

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
  std::uint64_t fade_cycles_ = kDefaultFadeCycles;
  double held_ = 0.0;    // the last torque received in time [N.m]
  std::uint64_t weight_steps_ = kDefaultFadeCycles;  // the weight in steps of 1 / fade_cycles (exact)
  double weight_ = 1.0;  // [-]
  bool have_held_ = false;
  std::uint64_t late_answers_ = 0;
};

}  // namespace active_yoke
