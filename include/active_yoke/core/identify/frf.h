// Nonparametric frequency responses from periodic excitation (issue 19): the robust local method of Pintelon
// and Schoukens (System Identification, 2nd ed., sec. 3.7/4.3). Each realization (one random-phase multisine) is
// run for several periods; the first `skip_periods` (transient) are dropped, the spectra of the rest are averaged
// per realization (a Welch estimate with a rectangular window and one period per segment, which is leakage-free
// on periodic steady-state data). Closed-loop data: the input u is not the excitation (a hold loop and noise feed
// back into it), so each realization's response is G_r = Y_r / U_r with the averaged spectra, i.e. the
// cross-spectral estimate S_yr / S_ur with the known excitation r as the reference (indirect / "H_v"-type
// estimate, consistent under feedback, unlike S_yu / S_uu). Over R realizations G = mean G_r, and its variance
// var(G_r) / R holds the noise AND the nonlinear distortions (Coulomb friction, quantization): these are periodic
// within one realization, so they do not average out over its periods, but they change with the phases.
#pragma once

#include <complex>
#include <vector>

namespace active_yoke {

// One realization's record: excitation r, plant input u and the output channels, `periods` whole periods.
struct PeriodicRecord {
  std::vector<double> r;                 // reference excitation [N.m]
  std::vector<double> u;                 // plant input (commanded torque) [N.m]
  std::vector<std::vector<double>> y;    // outputs (e.g. theta_y, theta_m, C_mes) [their units]
};

struct ChannelFrf {
  std::vector<std::complex<double>> G;   // y / u at each line [output unit / N.m]
  std::vector<double> sigma;             // standard deviation of G (sqrt E|G - G0|^2): total (noise + nonlinear)
  std::vector<double> noise_sigma;       // the noise part alone, from the period-to-period scatter
  std::vector<double> coherence;         // squared coherence between r and y over all periods [0, 1]
  // 95 % radius of G around the truth for a circular complex Gaussian error: sigma sqrt(-ln 0.05).
  double bound95(std::size_t i) const;
};

struct FrfEstimate {
  std::vector<int> bins;                 // DFT bins of the lines
  std::vector<double> omega;             // line frequencies [rad/s]
  std::vector<ChannelFrf> channels;      // one per output
  int realizations = 0;
  int periods_used = 0;                  // per realization, after the transient
};

// `records` share the same N (samples_per_period), bins and channel count. Throws std::invalid_argument naming
// what is wrong (record length not a whole number of periods, no period left after skip_periods, a channel
// count mismatch, a bin outside (0, N/2), an input with no power at a line). With one realization the total
// variance falls back to the noise variance (nonlinear distortion is then not seen).
FrfEstimate estimatePeriodicFrf(const std::vector<PeriodicRecord>& records, const std::vector<int>& bins,
                                int samples_per_period, double rate_hz, int skip_periods);

// DFT of one real period of length N at the given bins (FFTW r2c), X_k = sum x_n exp(-j 2 pi k n / N).
std::vector<std::complex<double>> dftAtBins(const double* x, int n, const std::vector<int>& bins);

}  // namespace active_yoke
