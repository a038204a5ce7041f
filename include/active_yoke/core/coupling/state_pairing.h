// When the coupling law runs, on which yokes' states, and which coupling torques it answers with.
// Lockstep: the law runs once both yokes' states of the same cycle k are in, and answers both with cycle k. A
// cycle seen again (the clock re-sends t_0, or the late half of a timed-out pair) is answered with the torque
// already computed, never stepped twice; a state older than the last computed cycle is ignored. If one half of
// a pair has not come within lockstep_timeout (wall), the law runs with that yoke stale; cycle 0 waits however
// long it takes, as the clock does. Realtime: the pilot's states clock the law, the copilot's while the pilot is
// stale; a state is fresh while its stamp is at most stale_timeout old and its values are finite; with no state
// clocking the law, the watchdog runs it every stale_timeout to keep reporting the link loss.
// Time is passed in: `now` is the clock of the states' stamps (sim time in lockstep, wall in realtime), `wall`
// any monotonic wall clock [s]. Allocation-free.
#pragma once

#include <array>
#include <cstdint>

#include "active_yoke/core/coupling/coupling_law.h"

namespace active_yoke {

class StatePairing {
 public:
  static constexpr int kPilot = 0, kCopilot = 1;

  struct Slot {
    bool have = false;
    std::uint64_t cycle = 0;
    double stamp = 0.0;  // [s]
    CouplingYokeInput input;
  };

  struct Decision {
    enum class Action {
      kNone,     // nothing to do (waiting for the pair, or an old state)
      kResend,   // re-send the torque already computed for this yoke (answer(yoke))
      kCompute,  // run the law with these freshness flags, then call computed()
    };
    Action action = Action::kNone;
    std::array<bool, 2> fresh{{false, false}};  // per yoke, for kCompute
  };

  // What to publish for one yoke after a law update.
  struct Answer {
    bool have = false;     // a state of this yoke was ever seen (else nothing to answer)
    bool publish = false;  // publish now; false in lockstep for a yoke whose state of this cycle has not come
    std::uint64_t cycle = 0;
    double stamp = 0.0;  // [s] the yoke's state stamp
  };

  // stale_timeout [s] > 0, lockstep_timeout [s] > 0; throws std::invalid_argument naming a bad value.
  StatePairing(bool lockstep, double stale_timeout, double lockstep_timeout);

  Decision onState(int yoke, std::uint64_t cycle, double stamp, const CouplingYokeInput& input, double now,
                   double wall);
  Decision onWatchdog(double now, double wall);

  // The law ran (for a kCompute decision with `fresh`) at wall time `wall`: fills the answers per yoke and
  // returns the stamp of the latest state answered (0 if none).
  double computed(const std::array<bool, 2>& fresh, double wall, std::array<Answer, 2>& answers);

  const Slot& slot(int yoke) const { return slots_[yoke]; }
  const Answer& answer(int yoke) const { return answers_[yoke]; }
  std::uint64_t lockstepTimeouts() const { return lockstep_timeouts_; }
  bool lockstep() const { return lockstep_; }

 private:
  bool fresh(const Slot& s, double now) const;
  Decision compute(bool pilot_fresh, bool copilot_fresh) const;

  bool lockstep_;
  double stale_timeout_, lockstep_timeout_;
  std::array<Slot, 2> slots_{};
  std::array<Answer, 2> answers_{};
  bool computed_any_ = false;
  std::uint64_t last_computed_cycle_ = 0;
  bool waiting_for_pair_ = false;
  double pair_since_ = 0.0;    // wall [s]
  double last_compute_ = 0.0;  // wall [s]
  bool have_compute_time_ = false;
  std::uint64_t lockstep_timeouts_ = 0;
};

bool finiteCouplingInput(const CouplingYokeInput& in);

}  // namespace active_yoke
