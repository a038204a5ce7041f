#include "active_yoke/core/robust/hinf_norm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "active_yoke/core/robust/controller_model.h"

namespace active_yoke {
namespace {

double sigmaMax(const StateSpace& s, double w) {
  const Eigen::MatrixXcd g = s.evaluate(std::complex<double>(0.0, w));
  if (g.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0);
}

// AB13DD-style iteration on a continuous system without poles on the imaginary axis.
HinfNormResult continuousNorm(const StateSpace& s, const HinfNormOptions& opt) {
  HinfNormResult res;
  const int n = s.states(), m = s.inputs(), p = s.outputs();
  const double inf = std::numeric_limits<double>::infinity();
  double dnorm = 0.0;
  if (s.D.size() > 0) dnorm = Eigen::JacobiSVD<Eigen::MatrixXd>(s.D).singularValues()(0);
  if (n == 0) {
    res.norm = dnorm;
    res.stable = true;
    return res;
  }
  const Eigen::VectorXcd poles = s.A.eigenvalues();
  res.stable = true;
  for (int i = 0; i < n; ++i) {
    const double scale = std::max(1.0, std::abs(poles(i)));
    if (std::abs(poles(i).real()) <= 1e-13 * scale) {
      res.norm = inf;
      res.peak_frequency = std::abs(poles(i).imag());
      res.stable = false;
      return res;
    }
    if (poles(i).real() >= 0.0) res.stable = false;
  }
  // Initial lower bound: D (infinite frequency), DC and the pole magnitudes (where lightly damped peaks sit).
  double gamma_lb = dnorm, w_peak = inf;
  auto consider = [&](double w) {
    const double v = sigmaMax(s, w);
    if (v > gamma_lb) {
      gamma_lb = v;
      w_peak = w;
    }
  };
  consider(0.0);
  for (int i = 0; i < n; ++i) consider(std::abs(poles(i)));
  if (gamma_lb == 0.0) {  // G == 0
    res.norm = 0.0;
    return res;
  }
  const Eigen::MatrixXd DtD = s.D.transpose() * s.D;
  Eigen::MatrixXd H(2 * n, 2 * n);
  std::vector<double> ws;
  for (res.iterations = 1; res.iterations <= opt.max_iter; ++res.iterations) {
    const double gamma = (1.0 + 2.0 * opt.tol) * gamma_lb;
    const Eigen::MatrixXd R = gamma * gamma * Eigen::MatrixXd::Identity(m, m) - DtD;
    const Eigen::LDLT<Eigen::MatrixXd> Rf(R);
    const Eigen::MatrixXd RiDt = Rf.solve(s.D.transpose());  // m x p
    const Eigen::MatrixXd RiBt = Rf.solve(s.B.transpose());  // m x n
    const Eigen::MatrixXd F = s.A + s.B * RiDt * s.C;
    H.topLeftCorner(n, n) = F;
    H.topRightCorner(n, n) = s.B * RiBt;
    H.bottomLeftCorner(n, n) =
        -s.C.transpose() * (Eigen::MatrixXd::Identity(p, p) + s.D * RiDt) * s.C;
    H.bottomRightCorner(n, n) = -F.transpose();
    const Eigen::VectorXcd ev = H.eigenvalues();
    ws.clear();
    for (int i = 0; i < 2 * n; ++i) {
      const double scale = std::max(1.0, std::abs(ev(i)));
      if (std::abs(ev(i).real()) < 1e-8 * scale && ev(i).imag() >= 0.0) ws.push_back(ev(i).imag());
    }
    if (ws.empty()) break;
    std::sort(ws.begin(), ws.end());
    const double before = gamma_lb;
    for (std::size_t i = 0; i < ws.size(); ++i) {
      consider(ws[i]);
      if (i + 1 < ws.size()) consider(0.5 * (ws[i] + ws[i + 1]));
    }
    // Pitfall of robust.md 2.3: a coalescing pair may keep passing the imaginary test at an exact gamma_lb.
    if (gamma_lb <= before * (1.0 + opt.tol)) break;
  }
  res.norm = gamma_lb;
  res.peak_frequency = w_peak;
  return res;
}

}  // namespace

HinfNormResult hinfNorm(const StateSpace& sys, const HinfNormOptions& options) {
  sys.validate("hinfNorm system");
  if (!sys.isDiscrete()) return continuousNorm(sys, options);
  const double T = sys.sample_time;
  const Eigen::VectorXcd poles = sys.A.size() ? Eigen::VectorXcd(sys.A.eigenvalues()) : Eigen::VectorXcd();
  bool stable = true;
  for (int i = 0; i < poles.size(); ++i) {
    const double r = std::abs(poles(i));
    if (std::abs(r - 1.0) <= 1e-13) {
      HinfNormResult res;
      res.norm = std::numeric_limits<double>::infinity();
      res.peak_frequency = std::abs(std::arg(poles(i))) / T;
      return res;
    }
    if (r >= 1.0) stable = false;
  }
  // s = (z - 1)/(z + 1) maps the unit circle onto the imaginary axis: same norm, w_c = tan(theta / 2).
  StateSpace d = sys;
  d.sample_time = 2.0;  // inverse Tustin with beta = 2/T = 1
  const StateSpace c = inverseTustin(d);
  HinfNormResult res = continuousNorm(c, options);
  res.stable = stable;
  res.peak_frequency = std::isfinite(res.peak_frequency) ? 2.0 * std::atan(res.peak_frequency) / T : M_PI / T;
  return res;
}

}  // namespace active_yoke
