// Detector of the pilot-device coupling instability (paper Fig. 7: a growing oscillation near 120 rad/s,
// 10-20 Hz, when the pilot clenches the yoke with a low Ja). A band-energy detector on the yoke rate:
// band-pass (4th-order Butterworth high-pass at band_low_hz cascaded with a 2nd-order Butterworth low-pass
// at band_high_hz, Tustin with pre-warping), mean square over a sliding window, compared with a threshold.
// A second criterion catches a sustained growth of the band energy before it reaches the threshold.
// See docs/safety.md for why this and not a passivity observer. Real-time safe: fixed-size storage.
#pragma once

#include <array>
#include <cstddef>

namespace active_yoke {

struct OscillationDetectorConfig {
  double sample_time = 0.001;        // update period [s], > 0
  double band_low_hz = 5.0;          // high-pass corner [Hz], > 0 and < band_high_hz
  double band_high_hz = 40.0;        // low-pass corner [Hz], < 0.45 / sample_time
  double window = 0.1;               // mean-square window [s], 2..kMaxWindowSamples samples
  double rms_threshold = 2.0;        // band-passed signal RMS at the trip level [signal unit, rad/s], > 0
  // Growth criterion on consecutive, non-overlapping blocks of one window: it trips when the block mean
  // square grew by >= growth_ratio for growth_blocks blocks in a row, every block at or above growth_min_level.
  // The onset of one decaying transient spans at most two blocks, so growth_blocks >= 3 ignores it.
  double growth_ratio = 1.5;         // block energy / previous block energy counted as growth [-]; 0 = off, else > 1
  double growth_min_level = 0.05;    // growth only counts for blocks at or above this level [-], in (0, 1)
  int growth_blocks = 3;             // consecutive growing blocks to trip [-], >= 1
};

class OscillationDetector {
 public:
  static constexpr std::size_t kMaxWindowSamples = 4096;

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  explicit OscillationDetector(const OscillationDetectorConfig& config);

  // One sample of the monitored signal (the yoke rate omega_y [rad/s]). Returns tripped() after it.
  // A non-finite sample is ignored (it would poison the filter state; the caller flags it).
  bool update(double x);
  void clear();

  // Window mean square / rms_threshold^2: 1.0 = trip level [-].
  double level() const { return level_; }
  // level() >= 1 or the growth criterion holds (since the last completed block). Not latched (SafetyMonitor
  // latches).
  bool tripped() const { return level_ >= 1.0 || growth_tripped_; }
  bool levelTripped() const { return level_ >= 1.0; }
  bool growthTripped() const { return growth_tripped_; }
  double bandRms() const;             // RMS of the band-passed signal over the window [signal unit]
  double growthRatio() const { return growth_; }  // last block energy / the block before [-], 0 if undefined
  int growingBlocks() const { return growing_blocks_; }
  double lastFiltered() const { return y_last_; }
  const OscillationDetectorConfig& config() const { return config_; }

 private:
  struct Biquad {
    double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  // y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    double step(double x);
    void clear() { x1 = x2 = y1 = y2 = 0.0; }
  };

  OscillationDetectorConfig config_;
  std::array<Biquad, 3> sections_{};  // high-pass, high-pass, low-pass
  std::array<double, kMaxWindowSamples> sq_{};     // y^2 ring buffer
  std::size_t window_ = 2;
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
  double sum_sq_ = 0.0;
  double mean_sq_ = 0.0;
  double level_ = 0.0;
  double y_last_ = 0.0;
  std::size_t blocks_ = 0;           // completed blocks since clear(), saturating at 2
  double previous_block_ = 0.0;      // mean square of the last completed block
  double growth_ = 0.0;
  int growing_blocks_ = 0;
  bool growth_tripped_ = false;
};

}  // namespace active_yoke
