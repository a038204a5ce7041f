#include "active_yoke/core/identify/validation.h"

#include <cmath>
#include <stdexcept>

#include <fftw3.h>

namespace active_yoke {
namespace {

void sameLength(const std::vector<double>& y, const std::vector<double>& yhat) {
  if (y.size() != yhat.size() || y.size() < 2) throw std::invalid_argument("validation: y and yhat must have the same length >= 2");
}

}  // namespace

double fitPercent(const std::vector<double>& y, const std::vector<double>& yhat) {
  sameLength(y, yhat);
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double e = 0.0, s = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    e += (y[i] - yhat[i]) * (y[i] - yhat[i]);
    s += (y[i] - mean) * (y[i] - mean);
  }
  return s > 0.0 ? 100.0 * (1.0 - std::sqrt(e / s)) : (e == 0.0 ? 100.0 : -INFINITY);
}

double varianceAccountedFor(const std::vector<double>& y, const std::vector<double>& yhat) {
  sameLength(y, yhat);
  const double n = static_cast<double>(y.size());
  double my = 0.0, me = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    my += y[i];
    me += y[i] - yhat[i];
  }
  my /= n;
  me /= n;
  double vy = 0.0, ve = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    vy += (y[i] - my) * (y[i] - my);
    ve += (y[i] - yhat[i] - me) * (y[i] - yhat[i] - me);
  }
  return vy > 0.0 ? 100.0 * (1.0 - ve / vy) : (ve == 0.0 ? 100.0 : -INFINITY);
}

std::vector<double> periodicResponse(const std::function<std::complex<double>(double)>& G, const std::vector<double>& u,
                                     double rate_hz, double mean_output) {
  const int n = static_cast<int>(u.size());
  if (n < 4) throw std::invalid_argument("periodicResponse: one period needs >= 4 samples");
  std::vector<double> in(u), out(static_cast<std::size_t>(n));
  std::vector<std::complex<double>> spec(static_cast<std::size_t>(n / 2 + 1));
  auto* cspec = reinterpret_cast<fftw_complex*>(spec.data());
  fftw_plan fwd = fftw_plan_dft_r2c_1d(n, in.data(), cspec, FFTW_ESTIMATE);
  fftw_execute(fwd);
  fftw_destroy_plan(fwd);
  spec[0] = mean_output * n;
  for (int k = 1; k <= n / 2; ++k) {
    spec[static_cast<std::size_t>(k)] *= G(2.0 * M_PI * k * rate_hz / n);
  }
  if (n % 2 == 0) spec[static_cast<std::size_t>(n / 2)].imag(0.0);  // Nyquist bin of a real signal
  fftw_plan inv = fftw_plan_dft_c2r_1d(n, cspec, out.data(), FFTW_ESTIMATE);
  fftw_execute(inv);
  fftw_destroy_plan(inv);
  for (double& v : out) v /= n;
  return out;
}

std::vector<double> periodAverage(const std::vector<double>& x, int n, int skip) {
  if (n < 1 || skip < 0) throw std::invalid_argument("periodAverage: N >= 1 and skip >= 0 needed");
  const std::size_t periods = x.size() / static_cast<std::size_t>(n);
  if (periods <= static_cast<std::size_t>(skip)) throw std::invalid_argument("periodAverage: no whole period after skip");
  std::vector<double> avg(static_cast<std::size_t>(n), 0.0);
  for (std::size_t p = static_cast<std::size_t>(skip); p < periods; ++p) {
    for (int i = 0; i < n; ++i) avg[static_cast<std::size_t>(i)] += x[p * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)];
  }
  for (double& v : avg) v /= static_cast<double>(periods - static_cast<std::size_t>(skip));
  return avg;
}

}  // namespace active_yoke
