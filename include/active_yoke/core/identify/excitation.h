// Excitation signals for plant identification (issue 19): a periodic multisine with random phases, so that
// averaging over periods removes noise and realizations with fresh phases reveal nonlinear distortion, and a
// slow triangle ramp for the static terms (Coulomb friction, torque-sensor offset, torque constant).
#pragma once

#include <cstdint>
#include <vector>

namespace active_yoke {

// Why the default band: with the shipped plant the free two-mass resonance sqrt(k (Jm + Jy)/(Jm Jy)) is
// ~180 rad/s (29 Hz) and the yoke's anti-resonance sqrt(k/Jy) ~163 rad/s; 1-200 Hz covers the rigid-body
// slope below them, both, and the mass-line roll-off to about seven times past the resonance (so Jm and Jy are
// seen from their asymptotes, not only from the peak), and stays below 0.2 rate_hz, where the one-sample delay
// and the zero-order hold still leave a measurable response. The period (1 s) sets the resolution: lines every
// 1 Hz, dense at the bottom (every line up to `dense_below_hz`), log-spaced above.
struct MultisineSpec {
  double rate_hz = 1000.0;        // sample rate of the loop [Hz]
  double period = 1.0;            // one period of the signal [s]; lines sit on multiples of 1/period
  double f_min_hz = 1.0;          // lowest excited line [Hz]
  double f_max_hz = 200.0;        // highest excited line [Hz], < 0.5 rate_hz
  double dense_below_hz = 30.0;   // every line up to here, log-spaced above [Hz]
  int log_lines = 30;             // log-spaced lines between dense_below_hz and f_max_hz [-]
  double peak = 6.0;              // peak |signal| [N.m]: the signal is scaled to exactly this peak
  double rms_max = 10.0;          // the RMS must not exceed this (the continuous-current torque n kt Ic) [N.m]
  std::uint64_t seed = 1;         // random phases; a new seed is a new realization
  int phase_trials = 16;          // random phase sets tried; the lowest crest factor is kept [-]
};

struct Multisine {
  double rate_hz = 0.0;                // [Hz]
  int samples_per_period = 0;          // N [-]
  std::vector<int> bins;               // excited DFT bins (line frequency = bin / period) [-]
  std::vector<double> amplitude;       // per line [N.m]
  std::vector<double> phase;           // per line [rad]
  std::vector<double> signal;          // one period, N samples [N.m]
  double peak = 0.0;                   // max |signal| [N.m]
  double rms = 0.0;                    // [N.m]
  double at(std::uint64_t k) const { return signal[static_cast<std::size_t>(k % signal.size())]; }
  double lineHz(std::size_t i) const { return bins[i] * rate_hz / samples_per_period; }
};

// Throws std::invalid_argument naming the field, the value and the allowed range; in particular when the RMS
// at the requested peak would exceed rms_max (lower `peak`).
Multisine designMultisine(const MultisineSpec& spec);

// A triangle from 0 up to +amplitude, down to -amplitude and back to 0, `cycles` times; a change of
// `amplitude` takes ramp_time seconds (a cycle lasts 4 ramp_time) [N.m per sample]; throws
// std::invalid_argument on amplitude <= 0, ramp_time < 2 samples, cycles outside [1, 1000].
std::vector<double> triangleRamp(double rate_hz, double amplitude, double ramp_time, int cycles);

}  // namespace active_yoke
