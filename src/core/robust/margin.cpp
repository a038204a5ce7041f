#include "active_yoke/core/robust/margin.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "active_yoke/core/robust/eigen_balance.h"

namespace active_yoke {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGolden = 0.6180339887498949;

bool hasSolution(const RealMuResult& r) { return r.mu > 0.0; }

struct Tracker {
  const std::function<RealMuResult(double)>& f;
  MuPeak peak;
  RealMuResult at(double w) {
    ++peak.evaluations;
    const RealMuResult r = f(w);
    if (r.mu > peak.mu) {
      peak.mu = r.mu;
      peak.omega = w;
      peak.d1 = r.d1;
      peak.d2 = r.d2;
    }
    return r;
  }
};

// Golden section on log(omega) in [a, b]; sign = +1 maximizes mu, -1 minimizes the near-real indicator.
// Returns the best abscissa found. Every evaluation also feeds the global peak tracker.
double golden(Tracker& tr, double a, double b, bool maximize_mu, double tol, bool* hit_band = nullptr) {
  auto value = [&](double lw) {
    const RealMuResult r = tr.at(std::exp(lw));
    if (hit_band && hasSolution(r)) *hit_band = true;
    return maximize_mu ? r.mu : -r.near_real;
  };
  double lo = std::log(a), hi = std::log(b);
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = value(x1), f2 = value(x2);
  while (hi - lo > tol) {
    if (hit_band && *hit_band) break;
    if (f1 >= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = value(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = value(x2);
    }
  }
  return std::exp(f1 >= f2 ? x1 : x2);
}

// Bisection (in log omega) of the edge between `in` (solutions exist) and `out` (none); returns the inner end.
double bandEdge(Tracker& tr, double in, double out, double tol) {
  while (std::abs(std::log(in / out)) > tol) {
    const double mid = std::sqrt(in * out);
    (hasSolution(tr.at(mid)) ? in : out) = mid;
  }
  return in;
}

// Explore a band [lo, hi] known to contain solutions: edges are bisected by the caller; here a fine
// sampling plus golden-section maximization of the best sample.
void exploreBand(Tracker& tr, double lo, double hi, double tol) {
  const int k = 24;
  double bw = lo, bm = -1.0;
  for (int i = 0; i <= k; ++i) {
    const double w = lo * std::pow(hi / lo, static_cast<double>(i) / k);
    const double m = tr.at(w).mu;
    if (m > bm) {
      bm = m;
      bw = w;
    }
  }
  const double step = std::pow(hi / lo, 1.0 / k);
  golden(tr, std::max(lo, bw / step), std::min(hi, bw * step), true, tol);
}

}  // namespace

MuPeak sweepMu(const std::function<RealMuResult(double)>& mu_at, const MuSweepOptions& o, std::vector<MuPoint>* curve) {
  Tracker tr{mu_at, {}};
  const int N = std::max(2, o.points);
  std::vector<double> w(N);
  std::vector<RealMuResult> r(N);
  tr.at(0.0);  // the degenerate (real M) branch at DC
  for (int i = 0; i < N; ++i) {
    w[i] = o.omega_min * std::pow(o.omega_max / o.omega_min, static_cast<double>(i) / (N - 1));
    r[i] = tr.at(w[i]);
  }
  if (curve) {
    curve->clear();
    for (int i = 0; i < N; ++i) curve->push_back({w[i], r[i]});
  }
  if (!o.refine) return tr.peak;
  const double tol = std::max(o.tol, 1e-14);
  for (int i = 0; i < N; ++i) {
    const bool s = hasSolution(r[i]);
    // Band edges between grid points: bisect, the extreme inner point may carry the sup (mu jumps there).
    if (i + 1 < N && s != hasSolution(r[i + 1])) {
      if (s)
        bandEdge(tr, w[i], w[i + 1], tol);
      else
        bandEdge(tr, w[i + 1], w[i], tol);
    }
    if (i == 0 || i + 1 == N) continue;
    // Local peaks of mu.
    if (s && r[i].mu >= r[i - 1].mu && r[i].mu >= r[i + 1].mu) golden(tr, w[i - 1], w[i + 1], true, tol);
    // Bands hiding between grid points: complex quartic roots approach the real axis there.
    if (!s && !hasSolution(r[i - 1]) && !hasSolution(r[i + 1]) && r[i].near_real <= r[i - 1].near_real &&
        r[i].near_real <= r[i + 1].near_real && r[i].near_real < 0.5) {
      bool hit = false;
      const double wb = golden(tr, w[i - 1], w[i + 1], false, tol, &hit);
      if (hit) {
        const double win = tr.peak.omega > w[i - 1] && tr.peak.omega < w[i + 1] && hasSolution(mu_at(tr.peak.omega))
                               ? tr.peak.omega
                               : wb;
        double in = win;
        // `in` may be the last golden probe rather than wb; find a solution point by rescanning finely.
        if (!hasSolution(tr.at(in))) {
          for (int j = 0; j <= 200; ++j) {
            const double wj = w[i - 1] * std::pow(w[i + 1] / w[i - 1], j / 200.0);
            if (hasSolution(tr.at(wj))) {
              in = wj;
              break;
            }
          }
        }
        if (hasSolution(tr.at(in))) {
          const double lo = bandEdge(tr, in, w[i - 1], tol);
          const double hi = bandEdge(tr, in, w[i + 1], tol);
          exploreBand(tr, lo, hi, tol);
        }
      }
    }
  }
  return tr.peak;
}

MarginResult continuousMargin(const YokeLoopSpec& spec, const MuSweepOptions& o, std::vector<MuPoint>* curve) {
  const ContinuousYokeLoop L = buildContinuousLoop(spec);
  MarginResult res;
  const Eigen::VectorXcd ev = balancedEigenvalues(L.A_nom);
  res.nominal_stable = ev.real().maxCoeff() < 0.0;
  if (!res.nominal_stable) return res;
  auto mu_at = [&](double w) { return realMu2(L.M(std::complex<double>(0.0, w))); };
  const MuPeak p = sweepMu(mu_at, o, curve);
  res.evaluations = p.evaluations;
  res.peak_mu = p.mu;
  if (p.mu <= 0.0) {
    res.margin = kInf;
    return res;
  }
  res.margin = 1.0 / p.mu;
  res.worst_dJp = p.d1;
  res.worst_dJa = p.d2;
  res.crossing_frequency = p.omega;
  if (std::abs(1.0 + p.d1) > 1e-12 && std::abs(1.0 + p.d2) > 1e-12) {
    const Eigen::VectorXcd e = balancedEigenvalues(L.A(p.d1, p.d2));
    // Compare with +-j omega*: take the eigenvalue closest to j omega* in either half plane.
    double g2 = kInf;
    for (int i = 0; i < e.size(); ++i)
      g2 = std::min(g2, std::abs(std::complex<double>(e(i).real(), std::abs(e(i).imag())) -
                                 std::complex<double>(0.0, p.omega)));
    res.verify_gap = g2 / std::max(1.0, p.omega);
  } else {
    res.verify_gap = kInf;
  }
  return res;
}

MarginResult discreteMargin(const YokeLoopSpec& spec, const BoxSearchOptions& options) {
  DiscreteYokeLoop loop(spec);
  BoxSearchOptions o = options;
  // Beyond |d| = 1 an inertia would be zero or negative (eq. (3)): the search stops just before.
  o.r_max = std::min(o.r_max, 0.999);
  // With yoke compensation the internal Ja = Ja0 (1 + dJa) - Jc reaches 0 at dJa = Jc / Ja0 - 1.
  if (spec.use_admittance && spec.compensation_Jy > 0)
    o.r_max = std::min(o.r_max, 0.999 * (1.0 - spec.compensation_Jy / spec.admittance.Ja));
  const int n = spec.use_admittance ? 2 : 1;
  auto growth = [&](const Eigen::VectorXd& d) {
    return loop.spectralRadius(d(0), n == 2 ? d(1) : 0.0) - 1.0;
  };
  const BoxMarginResult b = boxStabilityMargin(growth, n, o);
  MarginResult res;
  res.nominal_stable = b.nominal_stable;
  res.margin = b.margin;
  res.evaluations = b.evaluations;
  if (!b.nominal_stable || !std::isfinite(b.margin)) return res;
  res.worst_dJp = b.worst(0);
  res.worst_dJa = n == 2 ? b.worst(1) : 0.0;
  const std::complex<double> z = loop.dominantEigenvalue(res.worst_dJp, res.worst_dJa);
  res.crossing_frequency = std::abs(std::arg(z)) / spec.sample_time;
  return res;
}

MarginResult yokeMargin(const YokeLoopSpec& spec, LoopDomain domain) {
  return domain == LoopDomain::kContinuous ? continuousMargin(spec) : discreteMargin(spec);
}

}  // namespace active_yoke
