#include "active_yoke/core/feel/cues.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace active_yoke {

const char* cuePhaseText(CuePhase p) {
  switch (p) {
    case CuePhase::kAny: return "any";
    case CuePhase::kAir: return "air";
    case CuePhase::kGround: return "ground";
  }
  return "?";
}

std::optional<CuePhase> cuePhaseFromString(const std::string& s) {
  if (s == "any") return CuePhase::kAny;
  if (s == "air") return CuePhase::kAir;
  if (s == "ground") return CuePhase::kGround;
  return std::nullopt;
}

void CueEnvelope::update(double dt, double target) {
  if (level < target) level = std::min(target, level + dt / attack_time);
  else if (level > target) level = std::max(target, level - dt / release_time);
}

void StickShaker::configure(const ShakerConfig& c) {
  c_ = c;
  env_.attack_time = c.attack_time;
  env_.release_time = c.release_time;
}

double StickShaker::update(double dt, bool gate) {
  env_.update(dt, c_.enabled && gate ? 1.0 : 0.0);
  phase_ += 2.0 * M_PI * c_.frequency_hz * dt;
  if (phase_ >= 2.0 * M_PI) phase_ = std::fmod(phase_, 2.0 * M_PI);
  return env_.level * c_.amplitude * std::sin(phase_);
}

void BandLimitedVibration::configure(const VibrationConfig& c, double T) {
  c_ = c;
  env_.attack_time = c.attack_time;
  env_.release_time = c.release_time;
  state_ = c.seed ? c.seed : 1;
  x1_ = x2_ = y1_ = y2_ = 0.0;
  // Band-pass (constant 0 dB peak), the bilinear transform of s B / (s^2 + B s + w0^2) with w0 pre-warped.
  const double w0 = 2.0 * M_PI * c.center_hz, B = 2.0 * M_PI * c.bandwidth_hz;
  const double K = w0 / std::tan(w0 * T / 2.0);  // pre-warping: the digital centre is exactly center_hz
  const double a0 = K * K + B * K + w0 * w0;
  b0_ = B * K / a0;
  b2_ = -b0_;
  a1_ = 2.0 * (w0 * w0 - K * K) / a0;
  a2_ = (K * K - B * K + w0 * w0) / a0;
  // Output variance for unit white input, in closed form: the all-pole part 1 / (1 + a1 z^-1 + a2 z^-2) has the
  // autocorrelation r0 = (1 + a2) / ((1 - a2)((1 + a2)^2 - a1^2)), r1 = -a1 r0 / (1 + a2), r2 = -a1 r1 - a2 r0;
  // the numerator b0 (1 - z^-2) gives var = 2 b0^2 (r0 - r2). The input is scaled by its inverse square root
  // so the cue has the configured RMS (test_feel checks it against the brute-force impulse-response sum).
  const double r0 = (1.0 + a2_) / ((1.0 - a2_) * ((1.0 + a2_) * (1.0 + a2_) - a1_ * a1_));
  const double r1 = -a1_ * r0 / (1.0 + a2_);
  const double r2 = -a1_ * r1 - a2_ * r0;
  const double s = 2.0 * b0_ * b0_ * (r0 - r2);
  gain_ = s > 0.0 ? 1.0 / std::sqrt(s) : 0.0;
}

double BandLimitedVibration::white() {
  // xorshift64* then a uniform in [-sqrt(3), sqrt(3)): unit variance, deterministic for a seed.
  state_ ^= state_ >> 12;
  state_ ^= state_ << 25;
  state_ ^= state_ >> 27;
  const std::uint64_t r = state_ * 2685821657736338717ULL;
  const double u = static_cast<double>(r >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
  return (2.0 * u - 1.0) * std::sqrt(3.0);
}

double BandLimitedVibration::update(double dt, double intensity, bool gate) {
  double i = std::isfinite(intensity) ? std::max(0.0, std::min(1.0, intensity)) : 0.0;
  env_.update(dt, c_.enabled && gate ? i : 0.0);
  const double x = gain_ * white();
  const double y = b0_ * x + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_; x1_ = x; y2_ = y1_; y1_ = y;
  return env_.level * c_.rms * y;
}

namespace {
std::optional<std::string> bad(const char* key, const char* field, double v, const char* allowed) {
  std::ostringstream os;
  os << key << "." << field << " = " << v << ": must be " << allowed;
  return os.str();
}
}  // namespace

std::optional<std::string> checkShaker(const ShakerConfig& c, const char* key) {
  if (!(std::isfinite(c.frequency_hz) && c.frequency_hz > 0.0))
    return bad(key, "frequency_hz", c.frequency_hz, "a finite number > 0 [Hz]");
  if (!(std::isfinite(c.amplitude) && c.amplitude >= 0.0))
    return bad(key, "amplitude", c.amplitude, "a finite number >= 0 [N.m]");
  if (!(std::isfinite(c.attack_time) && c.attack_time > 0.0))
    return bad(key, "attack_time", c.attack_time, "a finite number > 0 [s]");
  if (!(std::isfinite(c.release_time) && c.release_time > 0.0))
    return bad(key, "release_time", c.release_time, "a finite number > 0 [s]");
  return std::nullopt;
}

std::optional<std::string> checkVibration(const VibrationConfig& c, const char* key, double T) {
  const double nyquist = 0.5 / T;
  if (!(std::isfinite(c.center_hz) && c.center_hz > 0.0 && c.center_hz < 0.9 * nyquist))
    return bad(key, "center_hz", c.center_hz, "a finite number in (0, 0.45 / sample_time) [Hz]");
  if (!(std::isfinite(c.bandwidth_hz) && c.bandwidth_hz > 0.0))
    return bad(key, "bandwidth_hz", c.bandwidth_hz, "a finite number > 0 [Hz]");
  if (!(std::isfinite(c.rms) && c.rms >= 0.0)) return bad(key, "rms", c.rms, "a finite number >= 0 [N.m]");
  if (!(std::isfinite(c.attack_time) && c.attack_time > 0.0))
    return bad(key, "attack_time", c.attack_time, "a finite number > 0 [s]");
  if (!(std::isfinite(c.release_time) && c.release_time > 0.0))
    return bad(key, "release_time", c.release_time, "a finite number > 0 [s]");
  return std::nullopt;
}

}  // namespace active_yoke
