#include "active_yoke/core/safety/oscillation_detector.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void refuse(const char* field, double value, const std::string& range) {
  std::ostringstream os;
  os << "OscillationDetectorConfig." << field << " = " << value << ": must be " << range;
  throw std::invalid_argument(os.str());
}

// Tustin biquads of the analog 2nd-order sections wc^2/(s^2 + wc/Q s + wc^2) (low-pass) and
// s^2/(...) (high-pass), pre-warped so the corner lands exactly at f_hz.
void designSection(double f_hz, double q, double dt, bool highpass, double* b, double* a) {
  const double k = std::tan(kPi * f_hz * dt);
  const double norm = 1.0 / (1.0 + k / q + k * k);
  if (highpass) {
    b[0] = norm;
    b[1] = -2.0 * norm;
  } else {
    b[0] = k * k * norm;
    b[1] = 2.0 * b[0];
  }
  b[2] = b[0];
  a[0] = 2.0 * (k * k - 1.0) * norm;
  a[1] = (1.0 - k / q + k * k) * norm;
}

}  // namespace

double OscillationDetector::Biquad::step(double x) {
  const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
  x2 = x1;
  x1 = x;
  y2 = y1;
  y1 = y;
  return y;
}

OscillationDetector::OscillationDetector(const OscillationDetectorConfig& c) : config_(c) {
  if (!std::isfinite(c.sample_time) || c.sample_time <= 0.0) refuse("sample_time", c.sample_time, "finite and > 0 [s]");
  const double nyq_limit = 0.45 / c.sample_time;
  if (!std::isfinite(c.band_high_hz) || c.band_high_hz <= 0.0 || c.band_high_hz >= nyq_limit)
    refuse("band_high_hz", c.band_high_hz, "finite, > 0 and < 0.45 / sample_time = " + std::to_string(nyq_limit) + " [Hz]");
  if (!std::isfinite(c.band_low_hz) || c.band_low_hz <= 0.0 || c.band_low_hz >= c.band_high_hz)
    refuse("band_low_hz", c.band_low_hz,
           "finite, > 0 and < band_high_hz = " + std::to_string(c.band_high_hz) + " [Hz]");
  const double window = std::isfinite(c.window) ? std::round(c.window / c.sample_time) : -1.0;
  if (window < 2.0 || window > static_cast<double>(kMaxWindowSamples))
    refuse("window", c.window, "between 2 and " + std::to_string(kMaxWindowSamples) + " samples of sample_time [s]");
  if (!std::isfinite(c.rms_threshold) || c.rms_threshold <= 0.0)
    refuse("rms_threshold", c.rms_threshold, "finite and > 0 [signal unit, rad/s]");
  if (!std::isfinite(c.growth_ratio) || (c.growth_ratio != 0.0 && c.growth_ratio <= 1.0))
    refuse("growth_ratio", c.growth_ratio, "0 (off) or finite and > 1 [-]");
  if (!std::isfinite(c.growth_min_level) || c.growth_min_level <= 0.0 || c.growth_min_level >= 1.0)
    refuse("growth_min_level", c.growth_min_level, "in (0, 1) [-]");
  if (c.growth_blocks < 1) refuse("growth_blocks", c.growth_blocks, ">= 1 [-]");
  window_ = static_cast<std::size_t>(window);

  // 4th-order Butterworth high-pass = two sections with Q = 1 / (2 cos(pi/8)), 1 / (2 cos(3 pi/8)).
  const double q_hp[2] = {1.0 / (2.0 * std::cos(kPi / 8.0)), 1.0 / (2.0 * std::cos(3.0 * kPi / 8.0))};
  for (int i = 0; i < 3; ++i) {
    double b[3], a[2];
    if (i < 2) designSection(c.band_low_hz, q_hp[i], c.sample_time, true, b, a);
    else designSection(c.band_high_hz, 1.0 / std::sqrt(2.0), c.sample_time, false, b, a);
    sections_[i].b0 = b[0];
    sections_[i].b1 = b[1];
    sections_[i].b2 = b[2];
    sections_[i].a1 = a[0];
    sections_[i].a2 = a[1];
  }
}

void OscillationDetector::clear() {
  for (auto& s : sections_) s.clear();
  sq_.fill(0.0);
  head_ = filled_ = blocks_ = 0;
  growing_blocks_ = 0;
  sum_sq_ = mean_sq_ = level_ = growth_ = y_last_ = previous_block_ = 0.0;
  growth_tripped_ = false;
}

bool OscillationDetector::update(double x) {
  if (!std::isfinite(x)) return tripped();
  double y = x;
  for (auto& s : sections_) y = s.step(y);
  y_last_ = y;

  const double sq = y * y;
  if (filled_ == window_) sum_sq_ -= sq_[head_];
  else ++filled_;
  sq_[head_] = sq;
  sum_sq_ += sq;

  // Mean over a full window only: a partly filled window would understate the energy at start-up, which is
  // the safe direction only for the level, not for the growth ratio.
  mean_sq_ = sum_sq_ > 0.0 ? sum_sq_ / static_cast<double>(window_) : 0.0;
  level_ = mean_sq_ / (config_.rms_threshold * config_.rms_threshold);

  head_ = (head_ + 1) % window_;
  if (head_ != 0) return tripped();

  // A block (one whole window, non-overlapping with the previous one) is complete. Re-sum exactly: this
  // bounds the round-off drift of the running sum and gives the block energy.
  double s = 0.0;
  for (std::size_t i = 0; i < window_; ++i) s += sq_[i];
  sum_sq_ = s;
  const double block = s / static_cast<double>(window_);
  const double thr2 = config_.rms_threshold * config_.rms_threshold;
  growth_ = (blocks_ >= 1 && previous_block_ > 1e-12 * thr2) ? block / previous_block_ : 0.0;
  const bool growing = config_.growth_ratio > 0.0 && blocks_ >= 1 && growth_ >= config_.growth_ratio &&
                       block >= config_.growth_min_level * thr2 && previous_block_ >= config_.growth_min_level * thr2;
  growing_blocks_ = growing ? growing_blocks_ + 1 : 0;
  growth_tripped_ = growing_blocks_ >= config_.growth_blocks;
  previous_block_ = block;
  if (blocks_ < 2) ++blocks_;
  return tripped();
}

double OscillationDetector::bandRms() const { return mean_sq_ > 0.0 ? std::sqrt(mean_sq_) : 0.0; }

}  // namespace active_yoke
