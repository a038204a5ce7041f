#include "active_yoke/core/robust/peak_gain.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <Eigen/SVD>

namespace active_yoke {

namespace {
using cd = std::complex<double>;
}  // namespace

PeakGain peakGain(const StateSpace& G, double omega_min, double omega_max, int points) {
  auto sig = [&](double w) {
    const Eigen::MatrixXcd F = G.evaluate(cd(0.0, w));
    if (F.cols() == 1 || F.rows() == 1) return F.norm();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(F);
    return svd.singularValues()(0);
  };
  PeakGain best{sig(0.0), 0.0};
  // omega -> infinity: sigma_max(D) (reported as omega = inf).
  if (!G.isDiscrete() && G.D.size() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(G.D);
    if (svd.singularValues()(0) > best.gamma) best = {svd.singularValues()(0), std::numeric_limits<double>::infinity()};
  }
  std::vector<double> w(points), s(points);
  for (int k = 0; k < points; ++k) {
    w[k] = omega_min * std::pow(omega_max / omega_min, k / double(points - 1));
    s[k] = sig(w[k]);
  }
  for (int k = 0; k < points; ++k) {
    const bool peak = (k == 0 || s[k] >= s[k - 1]) && (k == points - 1 || s[k] >= s[k + 1]);
    if (!peak) continue;
    // Golden section on log(omega) between the neighbours.
    double lo = std::log(w[std::max(k - 1, 0)]), hi = std::log(w[std::min(k + 1, points - 1)]);
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = hi - r * (hi - lo), d = lo + r * (hi - lo);
    double fc = sig(std::exp(c)), fd = sig(std::exp(d));
    for (int it = 0; it < 80 && hi - lo > 1e-12; ++it) {
      if (fc > fd) {
        hi = d; d = c; fd = fc; c = hi - r * (hi - lo); fc = sig(std::exp(c));
      } else {
        lo = c; c = d; fc = fd; d = lo + r * (hi - lo); fd = sig(std::exp(d));
      }
    }
    const double wm = std::exp(0.5 * (lo + hi));
    const double sm = std::max({sig(wm), s[k]});
    if (sm > best.gamma) best = {sm, sig(wm) >= s[k] ? wm : w[k]};
  }
  return best;
}

}  // namespace active_yoke
