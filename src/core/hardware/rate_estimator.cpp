#include "active_yoke/core/hardware/rate_estimator.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

YokeRateEstimator::YokeRateEstimator(double sample_time, double cutoff_hz) : T_(sample_time) {
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    std::ostringstream os;
    os << "YokeRateEstimator: sample_time = " << sample_time << ": must be a finite number > 0 [s]";
    throw std::invalid_argument(os.str());
  }
  const double nyquist = 0.5 / sample_time;
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz <= nyquist)) {
    std::ostringstream os;
    os << "rate_filter_hz = " << cutoff_hz << ": must be a finite number in (0, " << nyquist << "] [Hz]";
    throw std::invalid_argument(os.str());
  }
  // Exact discretization of a first-order low pass with time constant 1 / (2 pi fc) under a held input.
  alpha_ = 1.0 - std::exp(-2.0 * M_PI * cutoff_hz * sample_time);
}

double YokeRateEstimator::update(double theta_y) {
  if (!std::isfinite(theta_y)) {
    reset();
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (!have_previous_) {
    have_previous_ = true;
    previous_ = theta_y;
    estimate_ = 0.0;
    return estimate_;
  }
  const double difference = (theta_y - previous_) / T_;
  previous_ = theta_y;
  estimate_ += alpha_ * (difference - estimate_);
  return estimate_;
}

void YokeRateEstimator::reset() {
  have_previous_ = false;
  estimate_ = 0.0;
}

}  // namespace active_yoke
