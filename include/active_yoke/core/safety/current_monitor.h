// Motor-current protection: a peak limit with a tolerance time and an I2t thermal model.
// Real-time safe: fixed-size storage, update() never allocates or throws.
#pragma once

#include <array>
#include <cstdint>
#include <cstddef>

namespace active_yoke {

struct CurrentMonitorConfig {
  double sample_time = 0.001;          // update period [s], > 0
  double peak_current = 12.0;          // peak limit [A], > 0
  double peak_tolerance_time = 0.02;   // time |i| may stay above peak_current [s], >= 0
  double continuous_current = 5.0;     // I2t threshold (rated continuous current) [A], >= 0 and < peak_current
  double i2t_time_constant = 2.0;      // [s], > 0: trips when E >= (I_peak^2 - I_c^2) * this
  double rms_window = 0.1;             // window of the published RMS current [s], 1..kMaxWindowSamples samples
};

// The conditions the current monitor sees at the latest sample (not latched: SafetyMonitor latches).
enum class CurrentCondition { kOk, kPeak, kI2t };

class CurrentMonitor {
 public:
  static constexpr std::size_t kMaxWindowSamples = 8192;

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  explicit CurrentMonitor(const CurrentMonitorConfig& config);

  // One sample of the motor current i [A]. Discrete-time semantics:
  //  - peak: the tolerance allows toleranceSamples() = floor(peak_tolerance_time / sample_time) consecutive
  //    samples with |i| > peak_current; the next one trips (|i| == peak_current does not count).
  //  - I2t: E[k] = max(0, E[k-1] + (i^2 - I_c^2) * sample_time); trips when E[k] >= i2tTripEnergy().
  //    A constant current i > I_c from E = 0 trips after ceil(E_trip / ((i^2 - I_c^2) T)) samples, i.e. at
  //    t = tau (I_peak^2 - I_c^2) / (i^2 - I_c^2) within one sample (t = tau for i = I_peak).
  // A non-finite i is ignored (the caller flags it) and the previous condition is returned.
  // Peak has precedence over I2t when both hold.
  // `samples` >= 1: how many periods this reading stands for (a state the monitor never received heats the motor
  // too: its period counts with the next reading's current).
  CurrentCondition update(double current, std::uint64_t samples = 1);

  // Back to a cold motor (E = 0, empty window). Not for re-arming a trip: the thermal state is physical.
  void clear();
  // A thermal state carried over from an earlier monitor (issue 18 item 11): E = energy [A^2.s] cooled at
  // I_c^2 per second over `elapsed` [s] (never heated back, never below 0). Non-finite or negative: the worst
  // case, just below the trip level. Allocation-free.
  void restoreI2tEnergy(double energy, double elapsed);

  CurrentCondition condition() const { return condition_; }
  bool peakExceeded() const { return over_peak_samples_ > tolerance_samples_; }
  bool i2tExceeded() const { return energy_ >= trip_energy_; }
  bool aboveLimit() const { return last_abs_ > config_.peak_current; }  // latest |i| above the peak limit
  double overPeakTime() const { return static_cast<double>(over_peak_samples_) * config_.sample_time; }  // [s]
  std::size_t overPeakSamples() const { return over_peak_samples_; }
  std::size_t toleranceSamples() const { return tolerance_samples_; }
  double i2tEnergy() const { return energy_; }          // [A^2.s]
  double i2tTripEnergy() const { return trip_energy_; }  // [A^2.s]
  double i2tFraction() const { return energy_ / trip_energy_; }  // 1.0 = trip [-]
  double rms() const;                                    // RMS over the last rms_window [A]
  double lastCurrent() const { return last_; }           // [A]
  const CurrentMonitorConfig& config() const { return config_; }

 private:
  CurrentMonitorConfig config_;
  std::size_t tolerance_samples_ = 0;
  double trip_energy_ = 0.0;
  double energy_ = 0.0;
  std::size_t over_peak_samples_ = 0;
  double last_ = 0.0;
  double last_abs_ = 0.0;
  CurrentCondition condition_ = CurrentCondition::kOk;
  // Ring buffer of i^2 for the RMS; the running sum is recomputed every wrap to stop round-off drift.
  std::array<double, kMaxWindowSamples> sq_{};
  std::size_t window_ = 1;
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
  double sum_sq_ = 0.0;
};

}  // namespace active_yoke
