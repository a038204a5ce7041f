#include "active_yoke/core/sim/monitored_simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

void requireDuration(double duration) {
  if (!(std::isfinite(duration) && duration >= 0.0)) {
    std::ostringstream os;
    os << "MonitoredSimulation::run: duration = " << duration << ": must be a finite time >= 0 [s]";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

YokeSample monitorSampleOf(const SimSample& s) {
  YokeSample y;
  y.t = s.t;
  y.cycle = s.cycle;
  y.theta_y = s.theta_y;
  y.theta_m = s.theta_m;
  y.omega_y = s.omega_y;
  y.torque_measured = s.torque_measured;
  y.motor_current = s.motor_current;
  y.command_received = true;  // the simulated control law answers every cycle
  y.drive_fault = false;
  return y;
}

MonitoredSimulation::MonitoredSimulation(Simulator& sim, const MonitoredSimConfig& config)
    : sim_(sim), config_(config) {
  if (!config_.monitor_enabled) return;
  const double T = sim_.plant().samplePeriod();
  if (!(std::abs(config_.monitor.sample_time - T) <= 1e-9 * T)) {
    std::ostringstream os;
    os << "monitor.sample_time = " << config_.monitor.sample_time << ": must equal the simulator period " << T
       << " [s]";
    throw std::invalid_argument(os.str());
  }
  monitor_.emplace(config_.monitor);
}

SimSample MonitoredSimulation::step() {
  const SimSample s = sim_.beginCycle();
  // The monitor judges the sample before the plant moves on, so a trip cuts the command that would act
  // next (the drive pipeline), as the disabled drive of the mock hardware does.
  if (monitor_ && monitor_->update(monitorSampleOf(s)) && !trip_.tripped) {
    trip_.tripped = true;
    trip_.reason = monitor_->reason();
    trip_.detail = monitor_->detail();  // the only allocation, once per run
    trip_.time = monitor_->tripTime();
    trip_.cycle = monitor_->tripCycle();
    trip_.index = cycles_run_;
    sim_.cutDrive();
  }
  sim_.endCycle();
  ++cycles_run_;
  return s;
}

MonitoredRun MonitoredSimulation::run(double duration) {
  requireDuration(duration);
  const double rate = sim_.plant().config().rate_hz;
  const auto cycles = static_cast<std::size_t>(std::llround(duration * rate));
  // Same stop rule as Simulator::run, with the bound taken from a diverged-check on each sample.
  MonitoredRun r;
  r.samples.reserve(cycles);
  const std::size_t first = cycles_run_;
  for (std::size_t i = 0; i < cycles; ++i) {
    const bool was_tripped = trip_.tripped;
    r.samples.push_back(step());
    if (isDiverged(r.samples.back(), sim_.divergenceBound())) {
      r.stopped_on_divergence = true;
      break;
    }
    if (config_.stop_on_trip && trip_.tripped && !was_tripped) break;
  }
  r.trip = trip_;
  if (r.trip.tripped) r.trip.index = trip_.index >= first ? trip_.index - first : 0;
  return r;
}

SaturationStats saturationStats(const std::vector<SimSample>& samples, double sample_time) {
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    std::ostringstream os;
    os << "saturationStats: sample_time = " << sample_time << ": must be a finite time > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  SaturationStats r;
  std::size_t run = 0, longest = 0, longest_start = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].saturated) {
      run = 0;
      continue;
    }
    ++r.cycles;
    if (++run > longest) {
      longest = run;
      longest_start = i + 1 - run;
    }
  }
  if (!samples.empty()) r.fraction = static_cast<double>(r.cycles) / static_cast<double>(samples.size());
  r.longest_run = static_cast<double>(longest) * sample_time;
  if (longest > 0) r.longest_run_start = samples[longest_start].t;
  return r;
}

OscillationVerdict judgeOscillation(const std::vector<SimSample>& samples, std::size_t count,
                                    const OscillationVerdictConfig& config) {
  if (!(std::isfinite(config.sustained_saturation_time) && config.sustained_saturation_time > 0.0)) {
    std::ostringstream os;
    os << "sustained_saturation_time = " << config.sustained_saturation_time << ": must be a finite time > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  if (!(std::isfinite(config.swing_min_torque) && config.swing_min_torque > 0.0) ||
      !(std::isfinite(config.swing_growth) && config.swing_growth > 1.0) || config.growing_swings < 1) {
    std::ostringstream os;
    os << "swing criterion: swing_min_torque = " << config.swing_min_torque << " (> 0 N.m), swing_growth = "
       << config.swing_growth << " (> 1), growing_swings = " << config.growing_swings << " (>= 1)";
    throw std::invalid_argument(os.str());
  }
  OscillationDetector detector(config.detector);
  OscillationVerdict v;
  v.samples_judged = std::min(count, samples.size());
  std::size_t run = 0;
  int swing_sign = 0;            // sign of the current (or last) swing, 0 before the first
  double swing_peak = 0.0;       // |C_m| peak of the current swing [N.m]
  double previous_peak = 0.0;    // of the swing before it [N.m]
  int growing = 0;               // consecutive swings that grew
  bool in_swing = false;
  const auto needed =
      static_cast<std::size_t>(std::ceil(config.sustained_saturation_time / config.detector.sample_time - 1e-9));
  for (std::size_t i = 0; i < v.samples_judged; ++i) {
    const SimSample& s = samples[i];
    if (detector.update(s.omega_y) && !v.detector_tripped) {
      v.detector_tripped = true;
      v.detector_time = s.t;
    }
    v.peak_level = std::max(v.peak_level, detector.level());
    run = s.saturated ? run + 1 : 0;
    if (run >= needed) v.sustained_saturation = true;

    const double u = s.torque_command;
    const int sign = u > config.swing_min_torque ? 1 : (u < -config.swing_min_torque ? -1 : 0);
    if (sign != 0 && sign != swing_sign) {  // a new swing: close the previous one
      if (swing_sign != 0) {
        growing = (previous_peak > 0.0 && swing_peak >= config.swing_growth * previous_peak) ? growing + 1 : 0;
        previous_peak = swing_peak;
      }
      swing_sign = sign;
      swing_peak = 0.0;
      in_swing = true;
    }
    if (in_swing && sign == swing_sign) swing_peak = std::max(swing_peak, std::abs(u));
    if (growing >= config.growing_swings && !v.growing_swings) {
      v.growing_swings = true;
      v.swings_time = s.t;
    }
  }
  v.oscillating = v.detector_tripped || v.sustained_saturation || v.growing_swings;
  return v;
}

}  // namespace active_yoke
