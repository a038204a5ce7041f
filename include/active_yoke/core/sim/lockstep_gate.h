// When the lockstep clock may tick: cycle k + 1 follows once every participant (yoke) answered cycle k (its
// hw/command, and its coupling/torque when the coupling is gated), or after `timeout` of wall time. Cycle 0
// never times out forward: t_0 is re-sent (at most every 0.5 s) until every participant answered, keeping what
// already answered, so nodes that start late still catch the first cycle. With a recorder gate the clock runs
// at most `recorder_window` cycles ahead of the last cycle the recorder acknowledged; a recorder silent for
// `recorder_timeout` is given up (the gate opens for good). While held (waiting for the recorder to subscribe)
// the clock stays at cycle 0. At `duration` of simulated time the gate finishes instead of ticking.
// Time is passed in (wall seconds on any monotonic clock); the caller publishes the ticks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace active_yoke {

class LockstepGate {
 public:
  struct Config {
    std::size_t participants = 2;
    bool gate_coupling = false;
    double timeout = 2.0;         // [s] wall, > 0
    double duration = 0.0;        // [s] simulated, 0 = forever
    std::uint64_t period_ns = 1000000;  // [ns] > 0
    bool gate_recorder = false;
    std::uint64_t recorder_window = 200;  // [cycles] >= 1
    double recorder_timeout = 10.0;       // [s] wall, > 0
  };

  // What the caller does after an event.
  struct Step {
    bool tick = false;               // publish the clock for cycle() (clockNs())
    bool finished = false;           // duration reached (once): shut down
    bool timed_out = false;          // the cycle before the tick timed out (missingCommand/missingCoupling say who)
    bool resent_first = false;       // t_0 re-sent: somebody has not answered it yet (missing* say who)
    bool recorder_given_up = false;  // the recorder stayed silent: no longer waited for
  };

  // Throws std::invalid_argument naming a bad field. held: cycle 0 is held until release().
  LockstepGate(const Config& config, bool held);

  Step start(double now);    // the first tick, t_0
  Step release(double now);  // the hold ends: t_0 again
  Step onCommand(std::size_t participant, std::uint64_t cycle, double now);
  Step onCoupling(std::size_t participant, std::uint64_t cycle, double now);
  Step onRecorderAck(std::uint64_t cycle, double now);
  Step onTimer(double now);

  std::uint64_t cycle() const { return k_; }
  // t = 0 would read as "no time yet" under use_sim_time: t_0 is 1 ns.
  std::uint64_t clockNs() const { return k_ == 0 ? 1 : k_ * config_.period_ns; }
  std::uint64_t timeouts() const { return timeouts_; }
  bool held() const { return held_; }
  bool finished() const { return finished_; }
  bool gatingRecorder() const { return gate_recorder_; }
  std::uint64_t recorderAcked() const { return recorder_acked_; }
  // Who had not answered at the last timeout or t_0 re-send.
  bool missingCommand(std::size_t participant) const { return missing_command_[participant]; }
  bool missingCoupling(std::size_t participant) const { return missing_coupling_[participant]; }

 private:
  Step mark(std::vector<bool>& flags, std::size_t participant, std::uint64_t cycle, double now);
  bool complete() const;
  void advance(double now, Step& step);
  void tick(double now, Step& step);
  bool recorderAllows(std::uint64_t k) const;
  void noteMissing();

  Config config_;
  bool held_;
  std::uint64_t k_ = 0, timeouts_ = 0;
  bool finished_ = false;
  std::vector<bool> have_command_, have_coupling_, missing_command_, missing_coupling_;
  double deadline_ = 0.0;
  bool gate_recorder_, blocked_on_recorder_ = false, have_recorder_ack_ = false;
  std::uint64_t recorder_acked_ = 0;
  double last_recorder_ack_ = 0.0, blocked_since_ = 0.0;
};

}  // namespace active_yoke
