// The yoke rate the bench can know: a first-order low-pass filtered backward difference of theta_y, since the
// bench has no yoke tachometer. Every hardware backend publishes this estimate, so the controller, the coupling
// and the monitor see in simulation what they will see on the bench.
#pragma once

namespace active_yoke {

class YokeRateEstimator {
 public:
  // sample_time [s] > 0; cutoff_hz [Hz] in (0, 1 / (2 sample_time)] (0.5/T is Nyquist). Throws
  // std::invalid_argument naming the value otherwise.
  YokeRateEstimator(double sample_time, double cutoff_hz);

  // The estimate after sample theta_y [rad] [rad/s]. The first finite sample (and the first after a
  // non-finite one) only seeds the difference and returns 0; a non-finite sample returns NaN and forgets the
  // previous one, so the estimate never differentiates across a gap. Allocation-free.
  double update(double theta_y);
  void reset();

  double alpha() const { return alpha_; }  // filter coefficient: w += alpha (diff - w)

 private:
  double T_;
  double alpha_;
  bool have_previous_ = false;
  double previous_ = 0.0;
  double estimate_ = 0.0;
};

}  // namespace active_yoke
