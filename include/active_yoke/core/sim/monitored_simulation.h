// The simulated loop with the bench's safety monitor in it: each cycle the SafetyMonitor sees the sample as
// the monitor node sees the mock hardware's YokeState (t, cycle, measured theta_y, TRUE omega_y - the mock
// publishes the plant's rate, not a filtered difference -, measured C_mes, the current of the torque acting
// over the coming period, a command every cycle, no drive fault). On the first trip the drive is cut
// (Simulator::cutDrive: torque 0 from the next cycle on, control law stopped) and the run goes on, so the
// log shows what happened after the cut, unless stop_on_trip. Plus the run verdicts the summary prints:
// saturation statistics and an oscillation verdict that do not need the monitor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "active_yoke/core/safety/oscillation_detector.h"
#include "active_yoke/core/safety/safety_monitor.h"
#include "active_yoke/core/sim/simulator.h"

namespace active_yoke {

struct MonitoredSimConfig {
  bool monitor_enabled = true;  // false: exactly Simulator::run (the monitor is not even built)
  bool stop_on_trip = false;    // end the run with the trip sample instead of running on with the drive cut
  SafetyMonitorConfig monitor;  // e.g. makeSafetyMonitorConfig(yoke.safety, yoke.samplePeriod())
};

struct MonitorTrip {
  bool tripped = false;
  TripReason reason = TripReason::kNone;
  std::string detail;          // the monitor's text naming the measured value and the limit
  double time = 0.0;           // of the trip sample [s]
  std::uint64_t cycle = 0;     // of the trip sample
  std::size_t index = 0;       // of the trip sample in the run's samples (the first with tripped = 1)
};

struct MonitoredRun {
  std::vector<SimSample> samples;
  MonitorTrip trip;
  bool stopped_on_divergence = false;  // the last sample is diverged (Simulator::run's stop rule)
};

class MonitoredSimulation {
 public:
  // `sim` must outlive this object; configure it (external torque, admittance mode) before run().
  // Throws std::invalid_argument from SafetyMonitor on a bad monitor configuration, or when
  // config.monitor.sample_time differs from the simulator's sample period.
  MonitoredSimulation(Simulator& sim, const MonitoredSimConfig& config);

  // One monitored cycle. Returns the sample; tripped() tells whether the monitor has tripped so far.
  SimSample step();
  // Like Simulator::run (round(duration * rate) cycles, stops after the first diverged sample), plus the
  // monitor. Throws std::invalid_argument for a non-finite or negative duration [s].
  MonitoredRun run(double duration);

  bool tripped() const { return trip_.tripped; }
  const MonitorTrip& trip() const { return trip_; }
  // nullptr when the monitor is disabled.
  const SafetyMonitor* monitor() const { return monitor_ ? &*monitor_ : nullptr; }

 private:
  Simulator& sim_;
  MonitoredSimConfig config_;
  std::optional<SafetyMonitor> monitor_;
  MonitorTrip trip_;
  std::size_t cycles_run_ = 0;
};

// What the monitor sees of a simulated sample (see the file comment).
YokeSample monitorSampleOf(const SimSample& s);

struct SaturationStats {
  double fraction = 0.0;     // cycles with the torque clamp active / all cycles [-]
  double longest_run = 0.0;  // longest stretch of consecutive saturated cycles, as cycles * sample_time [s]
  double longest_run_start = 0.0;  // time of its first sample [s]; 0 when nothing saturated
  std::size_t cycles = 0;    // saturated cycles [-]
};
// Throws std::invalid_argument for sample_time <= 0 [s].
SaturationStats saturationStats(const std::vector<SimSample>& samples, double sample_time);

struct OscillationVerdictConfig {
  OscillationDetectorConfig detector;      // fed the samples' omega_y; the monitor's own settings by default
  double sustained_saturation_time = 0.1;  // a saturated run at least this long counts as oscillating [s], > 0
  // Growing swings of the torque command C_m, for slow coupling modes below the detector's band (the PD
  // Fig. 7 loop swings at about 3 Hz): a swing is an excursion beyond +-swing_min_torque of the opposite sign
  // to the previous one; oscillating when growing_swings swings in a row each have a peak >= swing_growth
  // times the previous swing's. A healthy loop's C_m stays well inside the clamp, so its swings are rare.
  double swing_min_torque = 5.0;   // [N.m], > 0 (a quarter of the bench's 20 N.m clamp)
  double swing_growth = 1.1;       // [-], > 1
  int growing_swings = 4;          // [-], >= 1
};

struct OscillationVerdict {
  bool oscillating = false;
  bool detector_tripped = false;   // band level >= 1 or the growth criterion, at some sample
  double detector_time = -1.0;     // first sample where it did [s]; -1 if never
  double peak_level = 0.0;         // highest band level (1 = the detector's trip level) [-]
  bool sustained_saturation = false;
  bool growing_swings = false;     // the C_m swing criterion held
  double swings_time = -1.0;       // at the sample where it first held [s]; -1 if never
  std::size_t samples_judged = 0;  // the verdict looks at samples [0, samples_judged)
};
// Judges the first `count` samples (all when count >= samples.size()); a monitored run passes
// trip.index + 1 so that the free yoke after the drive cut is not blamed on the control loop.
// Throws std::invalid_argument on a bad detector config or a sustained_saturation_time <= 0.
OscillationVerdict judgeOscillation(const std::vector<SimSample>& samples, std::size_t count,
                                    const OscillationVerdictConfig& config);

}  // namespace active_yoke
