#include "active_yoke/core/identify/excitation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

void require(bool ok, const char* field, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream os;
  os << "excitation." << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

Multisine designMultisine(const MultisineSpec& s) {
  require(std::isfinite(s.rate_hz) && s.rate_hz > 0.0, "rate_hz", s.rate_hz, "a finite rate > 0 [Hz]");
  require(std::isfinite(s.period) && s.period > 0.0 && s.period * s.rate_hz >= 8.0 && s.period <= 100.0, "period",
          s.period, "a finite time in [8 / rate_hz, 100] [s]");
  const int n = static_cast<int>(std::lround(s.period * s.rate_hz));
  const double df = s.rate_hz / n;
  require(std::isfinite(s.f_min_hz) && s.f_min_hz >= df * 0.999, "f_min_hz", s.f_min_hz,
          "a frequency >= 1 / period = " + std::to_string(df) + " [Hz]");
  require(std::isfinite(s.f_max_hz) && s.f_max_hz > s.f_min_hz && s.f_max_hz < 0.5 * s.rate_hz, "f_max_hz",
          s.f_max_hz, "a frequency in (f_min_hz, rate_hz / 2) [Hz]");
  require(std::isfinite(s.dense_below_hz) && s.dense_below_hz >= s.f_min_hz, "dense_below_hz", s.dense_below_hz,
          ">= f_min_hz [Hz]");
  require(s.log_lines >= 0 && s.log_lines <= 10000, "log_lines", s.log_lines, "an integer in [0, 10000] [-]");
  require(std::isfinite(s.peak) && s.peak > 0.0, "peak", s.peak, "a finite torque > 0 [N.m]");
  require(std::isfinite(s.rms_max) && s.rms_max > 0.0, "rms_max", s.rms_max, "a finite torque > 0 [N.m]");
  require(s.phase_trials >= 1 && s.phase_trials <= 10000, "phase_trials", s.phase_trials, "an integer in [1, 10000]");

  Multisine m;
  m.rate_hz = s.rate_hz;
  m.samples_per_period = n;
  const int b_min = static_cast<int>(std::ceil(s.f_min_hz / df - 1e-9));
  const int b_max = static_cast<int>(std::floor(s.f_max_hz / df + 1e-9));
  const int b_dense = std::min(b_max, static_cast<int>(std::floor(s.dense_below_hz / df + 1e-9)));
  for (int b = b_min; b <= b_dense; ++b) m.bins.push_back(b);
  if (s.log_lines > 0 && b_max > b_dense) {
    const double lo = std::log(std::max(b_dense, 1)), hi = std::log(b_max);
    for (int i = 1; i <= s.log_lines; ++i) {
      const int b = static_cast<int>(std::lround(std::exp(lo + (hi - lo) * i / s.log_lines)));
      if (b > m.bins.back()) m.bins.push_back(b);
    }
  }
  require(!m.bins.empty(), "f_min_hz", s.f_min_hz, "a band holding at least one line");

  // Flat amplitude spectrum (equal torque per line); phases uniformly random; the set with the lowest crest
  // factor among the trials is kept (a cheap crest-factor reduction that keeps the phases random).
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * M_PI);
  std::vector<double> best_signal, best_phase, signal(static_cast<std::size_t>(n)), phase(m.bins.size());
  double best_crest = INFINITY;
  for (int trial = 0; trial < s.phase_trials; ++trial) {
    for (double& p : phase) p = uniform(rng);
    double peak = 0.0, ss = 0.0;
    for (int k = 0; k < n; ++k) {
      double v = 0.0;
      for (std::size_t i = 0; i < m.bins.size(); ++i) v += std::cos(2.0 * M_PI * m.bins[i] * k / n + phase[i]);
      signal[static_cast<std::size_t>(k)] = v;
      peak = std::max(peak, std::abs(v));
      ss += v * v;
    }
    const double crest = peak / std::sqrt(ss / n);
    if (crest < best_crest) {
      best_crest = crest;
      best_signal = signal;
      best_phase = phase;
    }
  }
  double peak = 0.0;
  for (double v : best_signal) peak = std::max(peak, std::abs(v));
  const double scale = s.peak / peak;
  double ss = 0.0;
  for (double& v : best_signal) {
    v *= scale;
    ss += v * v;
  }
  m.signal = std::move(best_signal);
  m.phase = std::move(best_phase);
  m.amplitude.assign(m.bins.size(), scale);
  m.peak = s.peak;
  m.rms = std::sqrt(ss / n);
  if (!(m.rms <= s.rms_max)) {
    std::ostringstream os;
    os << "excitation.peak = " << s.peak << ": gives an RMS of " << m.rms << " N.m (crest factor " << best_crest
       << "), above excitation.rms_max = " << s.rms_max << " N.m (the continuous-current torque); lower the peak";
    throw std::invalid_argument(os.str());
  }
  return m;
}

std::vector<double> triangleRamp(double rate_hz, double amplitude, double ramp_time, int cycles) {
  require(std::isfinite(rate_hz) && rate_hz > 0.0, "rate_hz", rate_hz, "a finite rate > 0 [Hz]");
  require(std::isfinite(amplitude) && amplitude > 0.0, "ramp_amplitude", amplitude, "a finite torque > 0 [N.m]");
  require(std::isfinite(ramp_time) && ramp_time * rate_hz >= 2.0 && ramp_time <= 1000.0, "ramp_time", ramp_time,
          "a time in [2 / rate_hz, 1000] [s]");
  require(cycles >= 1 && cycles <= 1000, "ramp_cycles", cycles, "an integer in [1, 1000] [-]");
  const long leg = std::lround(ramp_time * rate_hz);
  std::vector<double> u;
  u.reserve(static_cast<std::size_t>(4 * leg * cycles + 1));
  for (int c = 0; c < cycles; ++c) {
    // 0 -> +A (half leg), +A -> -A (one leg... kept symmetric: 2 legs), -A -> 0 (half leg): 4 half-legs of A.
    for (long i = 0; i < leg; ++i) u.push_back(amplitude * i / leg);
    for (long i = 0; i < 2 * leg; ++i) u.push_back(amplitude * (1.0 - static_cast<double>(i) / leg));
    for (long i = 0; i < leg; ++i) u.push_back(-amplitude + amplitude * i / leg);
  }
  u.push_back(0.0);
  return u;
}

}  // namespace active_yoke
