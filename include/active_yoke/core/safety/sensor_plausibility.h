// Plausibility of the three position/torque channels against each other (issue 18 item 4). The torque sensor
// IS the plant's spring (yoke_plant.h: C_mes = k (theta_y - theta_m), theta_m the motor angle at the gear
// output), so the residual r = C_mes - k (theta_y - theta_m) is a constant (the channels' offsets: an
// un-tared torque sensor, the potentiometer's zero against the encoder's) up to noise, quantization, the
// error of k and the skew between two devices' samples. Two criteria, both about a channel that stopped
// telling the truth while the values stay finite and in range (a frozen CAN module, the simulator's
// `stuck_sensor`), which no limit check sees:
// - consistency: |r - r0| > torque_tolerance + relative_tolerance |C_mes| + k |omega_y| sample_skew for
//   longer than `time`; r0 is the residual of the first finite sample (offsets are the bench's, not a fault);
// - frozen theta_y: the potentiometer reads bit-identical values for `frozen_time` while the motor travels
//   more than `frozen_travel` (a live ADC always moves by a count when the yoke moves that far).
// Real-time safe: update() does not allocate, throw or log.
#pragma once

#include <cstddef>

namespace active_yoke {

struct SensorPlausibilityConfig {
  bool enabled = true;
  double stiffness = 800.0;          // k, the torque sensor's stiffness (plant.k) [N.m/rad], > 0
  double sample_time = 0.001;        // loop period [s], > 0
  double torque_tolerance = 2.0;     // absolute residual allowance [N.m], > 0
  double relative_tolerance = 0.2;   // residual allowance per N.m of |C_mes| (the error of k) [-], in [0, 1]
  double sample_skew = 0.001;        // time between the devices' samples allowed for [s], in [0, 0.01]
  double time = 0.02;                // the residual must stay out this long to trip [s], > 0
  double frozen_time = 0.05;         // theta_y bit-identical this long ... [s], > 0
  double frozen_travel = 0.02;       // ... while theta_m travels more than this trips [rad], > 0
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const SensorPlausibilityConfig& c);

class SensorPlausibility {
 public:
  enum class Verdict { kPlausible, kInconsistent, kFrozenThetaY };

  explicit SensorPlausibility(const SensorPlausibilityConfig& config);

  // One sample after `periods` cycles (>= 1). Non-finite samples are skipped (the monitor judges those) and
  // restart the counts. Returns the verdict, latched by the caller.
  Verdict update(double theta_y, double theta_m, double torque_measured, double omega_y, unsigned long periods = 1);

  // The residual deviation |r - r0| and its allowance at the last sample [N.m].
  double deviation() const { return deviation_; }
  double allowance() const { return allowance_; }
  double outOfToleranceTime() const { return out_time_; }   // [s]
  double frozenTime() const { return frozen_time_; }        // [s]
  double frozenMotorTravel() const { return theta_m_max_ - theta_m_min_; }  // [rad]
  // True while the last sample's residual is within its allowance (what reset() requires).
  bool consistentNow() const { return !has_baseline_ || deviation_ <= allowance_; }
  const SensorPlausibilityConfig& config() const { return config_; }

 private:
  SensorPlausibilityConfig config_;
  bool has_baseline_ = false;
  double r0_ = 0.0;
  double deviation_ = 0.0;
  double allowance_ = 0.0;
  double out_time_ = 0.0;
  bool has_last_ = false;
  double last_theta_y_ = 0.0;
  double frozen_time_ = 0.0;
  double theta_m_min_ = 0.0;
  double theta_m_max_ = 0.0;
};

}  // namespace active_yoke
