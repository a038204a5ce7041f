#include "active_yoke/core/safety/current_monitor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace {

[[noreturn]] void refuse(const char* field, double value, const std::string& range) {
  std::ostringstream os;
  os << "CurrentMonitorConfig." << field << " = " << value << ": must be " << range;
  throw std::invalid_argument(os.str());
}

// Samples in `duration` [s] at `dt` [s]; the small epsilon keeps 0.02 / 0.001 at 20, not 19.
double samplesIn(double duration, double dt) { return std::floor(duration / dt + 1e-9); }

}  // namespace

CurrentMonitor::CurrentMonitor(const CurrentMonitorConfig& c) : config_(c) {
  if (!std::isfinite(c.sample_time) || c.sample_time <= 0.0) refuse("sample_time", c.sample_time, "finite and > 0 [s]");
  if (!std::isfinite(c.peak_current) || c.peak_current <= 0.0)
    refuse("peak_current", c.peak_current, "finite and > 0 [A]");
  if (!std::isfinite(c.peak_tolerance_time) || c.peak_tolerance_time < 0.0)
    refuse("peak_tolerance_time", c.peak_tolerance_time, "finite and >= 0 [s]");
  if (!std::isfinite(c.continuous_current) || c.continuous_current < 0.0 || c.continuous_current >= c.peak_current)
    refuse("continuous_current", c.continuous_current,
           "finite, >= 0 and < peak_current = " + std::to_string(c.peak_current) + " [A]");
  if (!std::isfinite(c.i2t_time_constant) || c.i2t_time_constant <= 0.0)
    refuse("i2t_time_constant", c.i2t_time_constant, "finite and > 0 [s]");
  const double window = std::isfinite(c.rms_window) ? std::round(c.rms_window / c.sample_time) : -1.0;
  if (window < 1.0 || window > static_cast<double>(kMaxWindowSamples))
    refuse("rms_window", c.rms_window,
           "between 1 and " + std::to_string(kMaxWindowSamples) + " samples of sample_time [s]");
  window_ = static_cast<std::size_t>(window);
  tolerance_samples_ = static_cast<std::size_t>(samplesIn(c.peak_tolerance_time, c.sample_time));
  trip_energy_ = (c.peak_current * c.peak_current - c.continuous_current * c.continuous_current) * c.i2t_time_constant;
}

void CurrentMonitor::clear() {
  energy_ = 0.0;
  over_peak_samples_ = 0;
  last_ = last_abs_ = 0.0;
  condition_ = CurrentCondition::kOk;
  sq_.fill(0.0);
  head_ = filled_ = 0;
  sum_sq_ = 0.0;
}

CurrentCondition CurrentMonitor::update(double current, std::uint64_t samples) {
  if (!std::isfinite(current)) return condition_;
  if (samples < 1) samples = 1;
  last_ = current;
  last_abs_ = std::fabs(current);

  if (last_abs_ > config_.peak_current) {
    over_peak_samples_ += samples;
  } else {
    over_peak_samples_ = 0;
  }

  const double ic = config_.continuous_current;
  energy_ += (current * current - ic * ic) * config_.sample_time * static_cast<double>(samples);
  if (energy_ < 0.0) energy_ = 0.0;

  const double sq = current * current;
  if (filled_ == window_) sum_sq_ -= sq_[head_];
  else ++filled_;
  sq_[head_] = sq;
  sum_sq_ += sq;
  head_ = (head_ + 1) % window_;
  if (head_ == 0) {  // exact re-sum once per window: bounded round-off, O(1) amortised
    double s = 0.0;
    for (std::size_t i = 0; i < filled_; ++i) s += sq_[i];
    sum_sq_ = s;
  }

  if (peakExceeded()) condition_ = CurrentCondition::kPeak;
  else if (i2tExceeded()) condition_ = CurrentCondition::kI2t;
  else condition_ = CurrentCondition::kOk;
  return condition_;
}

double CurrentMonitor::rms() const {
  if (filled_ == 0) return 0.0;
  const double m = sum_sq_ / static_cast<double>(filled_);
  return m > 0.0 ? std::sqrt(m) : 0.0;
}

void CurrentMonitor::restoreI2tEnergy(double energy, double elapsed) {
  const double worst = trip_energy_ * (1.0 - 1e-9);
  if (!std::isfinite(energy) || energy < 0.0) {
    energy_ = worst;
    return;
  }
  const double ic = config_.continuous_current;
  const double cooled = energy - ic * ic * (std::isfinite(elapsed) && elapsed > 0.0 ? elapsed : 0.0);
  energy_ = cooled > 0.0 ? cooled : 0.0;
}

}  // namespace active_yoke
