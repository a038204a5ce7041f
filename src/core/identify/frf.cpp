#include "active_yoke/core/identify/frf.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fftw3.h>

namespace active_yoke {
namespace {

using cd = std::complex<double>;

// One FFTW plan per call of estimatePeriodicFrf (FFTW_ESTIMATE: no timing runs, deterministic).
class RealDft {
 public:
  explicit RealDft(int n) : n_(n) {
    in_ = fftw_alloc_real(static_cast<std::size_t>(n));
    out_ = fftw_alloc_complex(static_cast<std::size_t>(n / 2 + 1));
    plan_ = fftw_plan_dft_r2c_1d(n, in_, out_, FFTW_ESTIMATE);
  }
  ~RealDft() {
    fftw_destroy_plan(plan_);
    fftw_free(in_);
    fftw_free(out_);
  }
  RealDft(const RealDft&) = delete;
  RealDft& operator=(const RealDft&) = delete;

  void run(const double* x, const std::vector<int>& bins, std::vector<cd>& out) {
    for (int i = 0; i < n_; ++i) in_[i] = x[i];
    fftw_execute(plan_);
    out.resize(bins.size());
    for (std::size_t i = 0; i < bins.size(); ++i) out[i] = cd(out_[bins[i]][0], out_[bins[i]][1]);
  }

 private:
  int n_;
  double* in_;
  fftw_complex* out_;
  fftw_plan plan_;
};

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("estimatePeriodicFrf: " + what); }

}  // namespace

double ChannelFrf::bound95(std::size_t i) const { return sigma[i] * std::sqrt(-std::log(0.05)); }

std::vector<std::complex<double>> dftAtBins(const double* x, int n, const std::vector<int>& bins) {
  RealDft dft(n);
  std::vector<cd> out;
  dft.run(x, bins, out);
  return out;
}

FrfEstimate estimatePeriodicFrf(const std::vector<PeriodicRecord>& records, const std::vector<int>& bins, int n,
                                double rate_hz, int skip) {
  if (records.empty()) fail("no record");
  if (n < 4) fail("samples_per_period = " + std::to_string(n) + ": must be >= 4");
  if (!(rate_hz > 0.0)) fail("rate_hz must be > 0 [Hz]");
  if (skip < 0) fail("skip_periods = " + std::to_string(skip) + ": must be >= 0");
  for (int b : bins) {
    if (b <= 0 || 2 * b >= n) fail("bin " + std::to_string(b) + ": must lie in (0, N/2) = (0, " + std::to_string(n / 2) + ")");
  }
  const std::size_t channels = records.front().y.size();
  const std::size_t L = bins.size();
  FrfEstimate est;
  est.bins = bins;
  for (int b : bins) est.omega.push_back(2.0 * M_PI * b * rate_hz / n);
  est.realizations = static_cast<int>(records.size());
  est.channels.resize(channels);

  RealDft dft(n);
  // Per channel and line: realization estimates G_r, the period-to-period noise variance, and coherence sums.
  std::vector<std::vector<std::vector<cd>>> G_r(channels, std::vector<std::vector<cd>>(records.size()));
  std::vector<std::vector<double>> noise_var(channels, std::vector<double>(L, 0.0));
  std::vector<std::vector<cd>> s_yr(channels, std::vector<cd>(L, 0.0));
  std::vector<std::vector<double>> s_yy(channels, std::vector<double>(L, 0.0)), s_rr_c(channels, std::vector<double>(L, 0.0));
  int used = -1;
  std::vector<cd> R, U, Y;
  for (std::size_t ri = 0; ri < records.size(); ++ri) {
    const PeriodicRecord& rec = records[ri];
    if (rec.y.size() != channels) fail("record " + std::to_string(ri) + " has " + std::to_string(rec.y.size()) +
                                       " channels, the first has " + std::to_string(channels));
    const std::size_t len = rec.r.size();
    if (len % static_cast<std::size_t>(n) != 0 || rec.u.size() != len) {
      fail("record " + std::to_string(ri) + ": r and u must hold the same whole number of periods of " + std::to_string(n));
    }
    for (const auto& y : rec.y) {
      if (y.size() != len) fail("record " + std::to_string(ri) + ": an output has a different length from r");
    }
    const int periods = static_cast<int>(len / static_cast<std::size_t>(n)) - skip;
    if (periods < 1) fail("record " + std::to_string(ri) + ": no period left after skip_periods = " + std::to_string(skip));
    if (used >= 0 && periods != used) fail("records hold different numbers of periods");
    used = periods;

    // Averaged spectra over the periods, and per-period values for the noise variance of G_r.
    std::vector<cd> R_sum(L, 0.0), U_sum(L, 0.0);
    std::vector<std::vector<cd>> Y_sum(channels, std::vector<cd>(L, 0.0));
    std::vector<std::vector<cd>> U_p(static_cast<std::size_t>(periods));
    std::vector<std::vector<std::vector<cd>>> Y_p(channels, std::vector<std::vector<cd>>(static_cast<std::size_t>(periods)));
    std::vector<std::vector<cd>> R_p(static_cast<std::size_t>(periods));
    for (int p = 0; p < periods; ++p) {
      const std::size_t off = static_cast<std::size_t>(p + skip) * static_cast<std::size_t>(n);
      dft.run(rec.r.data() + off, bins, R);
      dft.run(rec.u.data() + off, bins, U);
      R_p[static_cast<std::size_t>(p)] = R;
      U_p[static_cast<std::size_t>(p)] = U;
      for (std::size_t l = 0; l < L; ++l) {
        R_sum[l] += R[l];
        U_sum[l] += U[l];
      }
      for (std::size_t c = 0; c < channels; ++c) {
        dft.run(rec.y[c].data() + off, bins, Y);
        Y_p[c][static_cast<std::size_t>(p)] = Y;
        for (std::size_t l = 0; l < L; ++l) {
          Y_sum[c][l] += Y[l];
          s_yr[c][l] += Y[l] * std::conj(R[l]);
          s_yy[c][l] += std::norm(Y[l]);
          s_rr_c[c][l] += std::norm(R[l]);
        }
      }
    }
    for (std::size_t l = 0; l < L; ++l) {
      if (!(std::abs(U_sum[l]) > 0.0)) fail("the input has no power at bin " + std::to_string(bins[l]));
    }
    for (std::size_t c = 0; c < channels; ++c) {
      G_r[c][ri].resize(L);
      for (std::size_t l = 0; l < L; ++l) {
        const cd Ubar = U_sum[l] / static_cast<double>(periods);
        const cd G = Y_sum[c][l] / U_sum[l];
        G_r[c][ri][l] = G;
        // First-order variance of Ybar / Ubar from the period scatter: E|dY - G dU|^2 / (P (P-1)) / |Ubar|^2.
        if (periods > 1) {
          double ss = 0.0;
          const cd Ybar = Y_sum[c][l] / static_cast<double>(periods);
          for (int p = 0; p < periods; ++p) {
            const cd e = (Y_p[c][static_cast<std::size_t>(p)][l] - Ybar) -
                         G * (U_p[static_cast<std::size_t>(p)][l] - Ubar);
            ss += std::norm(e);
          }
          noise_var[c][l] += ss / (periods * (periods - 1.0)) / std::norm(Ubar);
        }
      }
    }
  }
  est.periods_used = used;

  const double Rn = static_cast<double>(records.size());
  for (std::size_t c = 0; c < channels; ++c) {
    ChannelFrf& ch = est.channels[c];
    ch.G.assign(L, 0.0);
    ch.sigma.assign(L, 0.0);
    ch.noise_sigma.assign(L, 0.0);
    ch.coherence.assign(L, 0.0);
    for (std::size_t l = 0; l < L; ++l) {
      cd mean = 0.0;
      for (std::size_t ri = 0; ri < records.size(); ++ri) mean += G_r[c][ri][l];
      mean /= Rn;
      ch.G[l] = mean;
      // Noise variance of the mean over realizations: the average per-realization variance / R.
      const double nv = noise_var[c][l] / Rn / Rn;
      ch.noise_sigma[l] = std::sqrt(nv);
      if (records.size() > 1) {
        double ss = 0.0;
        for (std::size_t ri = 0; ri < records.size(); ++ri) ss += std::norm(G_r[c][ri][l] - mean);
        ch.sigma[l] = std::sqrt(ss / (Rn * (Rn - 1.0)));
      } else {
        ch.sigma[l] = ch.noise_sigma[l];
      }
      const double den = s_yy[c][l] * s_rr_c[c][l];
      ch.coherence[l] = den > 0.0 ? std::norm(s_yr[c][l]) / den : 0.0;
    }
  }
  return est;
}

}  // namespace active_yoke
