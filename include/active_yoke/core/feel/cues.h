// Vibration cues: the stick shaker (a sine of set frequency and amplitude, gated by the stall warning) and
// band-limited vibrations (buffet, ground roll: seeded white noise through a band-pass, normalized to a set RMS),
// each gated by flight phase and faded in and out by a linear envelope (attack, release), never switched as a
// step. A cue whose gate closes (or whose input goes stale) always fades to exactly 0. Allocation-free.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace active_yoke {

enum class CuePhase { kAny, kAir, kGround };
const char* cuePhaseText(CuePhase p);
std::optional<CuePhase> cuePhaseFromString(const std::string& s);

struct CueEnvelope {
  double attack_time = 0.1;   // 0 -> full [s], > 0
  double release_time = 0.1;  // full -> 0 [s], > 0
  double level = 0.0;         // [-] 0..1
  void update(double dt, double target);  // target in [0, 1]
};

struct ShakerConfig {
  bool enabled = false;
  double frequency_hz = 15.0;  // [Hz], > 0
  double amplitude = 0.5;      // peak torque [N.m], >= 0
  double attack_time = 0.1;    // [s], > 0
  double release_time = 0.1;   // [s], > 0
  CuePhase phase = CuePhase::kAir;  // a shaker is an in-flight cue (TelemFFB's F-4E fired on the ground)
};

class StickShaker {
 public:
  explicit StickShaker(const ShakerConfig& c = {}) { configure(c); }
  void configure(const ShakerConfig& c);
  // gate: the stall warning is on and the phase matches. Returns the torque [N.m].
  double update(double dt, bool gate);
  double level() const { return env_.level; }
  const ShakerConfig& config() const { return c_; }

 private:
  ShakerConfig c_;
  CueEnvelope env_;
  double phase_ = 0.0;  // [rad], kept in [0, 2 pi)
};

struct VibrationConfig {
  bool enabled = false;
  double center_hz = 10.0;     // band centre [Hz], > 0
  double bandwidth_hz = 5.0;   // -3 dB width [Hz], > 0
  double rms = 0.2;            // torque RMS at intensity 1 [N.m], >= 0
  double attack_time = 0.2;    // [s], > 0
  double release_time = 0.2;   // [s], > 0
  CuePhase phase = CuePhase::kAny;
  std::uint64_t seed = 1;
};

class BandLimitedVibration {
 public:
  // sample_time [s]: the filter is designed for it (bilinear band-pass with pre-warped centre).
  BandLimitedVibration(const VibrationConfig& c = {}, double sample_time = 1e-3) { configure(c, sample_time); }
  void configure(const VibrationConfig& c, double sample_time);
  // intensity in [0, 1] (clamped; non-finite counts as 0), gate: phase matches. Returns the torque [N.m].
  double update(double dt, double intensity, bool gate);
  double level() const { return env_.level; }
  const VibrationConfig& config() const { return c_; }
  double noiseGain() const { return gain_; }  // input scale giving unit output RMS [-]
  // The band-pass H(z) = b0 (1 - z^-2) / (1 + a1 z^-1 + a2 z^-2).
  void coefficients(double* b0, double* a1, double* a2) const { *b0 = b0_; *a1 = a1_; *a2 = a2_; }

 private:
  double white();
  VibrationConfig c_;
  CueEnvelope env_;
  std::uint64_t state_ = 1;
  double b0_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;  // band-pass y = b0 x + b2 x2 - a1 y1 - a2 y2 (b1 = 0)
  double x1_ = 0, x2_ = 0, y1_ = 0, y2_ = 0;
  double gain_ = 1.0;
};

std::optional<std::string> checkShaker(const ShakerConfig& c, const char* key);
std::optional<std::string> checkVibration(const VibrationConfig& c, const char* key, double sample_time);

}  // namespace active_yoke
