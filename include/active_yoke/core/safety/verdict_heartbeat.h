// Which monitor verdicts keep the hardware's heartbeat fresh (issue 18 item 10). A verdict is judged against the
// hardware's own cycle and run: one for a cycle this run has not produced yet (a verdict of an earlier, longer
// run of the hardware, a forged or corrupted cycle) or for another run (a verdict left latched from before a
// hardware restart) proves nothing about this run's states, so it must not keep the drive enabled; and because
// the newest judged cycle only moves forward, a single verdict with a future cycle would otherwise keep every
// later one from counting. A trip is taken from every verdict of the monitor whatever its run or cycle: it can
// only take torque away. Pure functions, real-time safe.
#pragma once

#include <cstdint>

namespace active_yoke {

enum class VerdictTake : std::uint8_t {
  kHeartbeat = 0,   // judged a state of this run that exists: counts for freshness
  kNoSample = 1,    // the monitor has not judged a sample yet
  kForeignRun = 2,  // judged a state of another run of the hardware (run_id differs)
  kFutureCycle = 3, // judged a cycle this run has not produced yet
};

// run_id: YokeState.run_id of the state the verdict judged; our_run: this hardware run's id; produced: the newest
// cycle this run has published.
inline VerdictTake takeVerdict(std::uint64_t samples_judged, std::uint32_t run_id, std::uint64_t cycle,
                               std::uint32_t our_run, std::uint64_t produced) {
  if (samples_judged == 0) return VerdictTake::kNoSample;
  if (run_id != our_run) return VerdictTake::kForeignRun;
  if (cycle > produced) return VerdictTake::kFutureCycle;
  return VerdictTake::kHeartbeat;
}

// Fresh at hardware cycle `cycle` when the newest heartbeat verdict judged a cycle at most max_age before it
// (judged < 0: none yet). A judged cycle after `cycle` is not fresh either.
inline bool verdictFresh(std::int64_t judged, std::uint64_t cycle, std::uint64_t max_age) {
  if (judged < 0) return false;
  const auto j = static_cast<std::uint64_t>(judged);
  return j <= cycle && cycle - j <= max_age;
}

// A per-start id of a hardware run, never 0 (0 is what an old peer that does not set the field sends).
std::uint32_t makeRunId();

}  // namespace active_yoke
