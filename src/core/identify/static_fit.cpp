#include "active_yoke/core/identify/static_fit.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace active_yoke {

StaticFit fitStaticTerms(const StaticFitInput& in) {
  const std::size_t n = in.u.size();
  if (in.c_mes.size() != n || in.theta_m.size() != n) throw std::invalid_argument("fitStaticTerms: u, c_mes and theta_m differ in length");
  if (!(in.rate_hz > 0.0) || in.delay < 0 || !(in.settle_time >= 0.0) || !(in.f >= 0.0)) {
    throw std::invalid_argument("fitStaticTerms: rate_hz > 0, delay >= 0, settle_time >= 0 and f >= 0 needed");
  }
  const std::size_t d = static_cast<std::size_t>(in.delay);
  const long settle = std::lround(in.settle_time * in.rate_hz);
  const std::size_t half = static_cast<std::size_t>(std::max(1L, std::lround(0.025 * in.rate_hz)));  // 50 ms slope

  // Direction of the applied ramp at each sample (u shifted by the delay) and the samples since it last changed.
  std::vector<int> dir(n, 0);
  for (std::size_t i = d + 1; i < n; ++i) {
    const double du = in.u[i - d] - in.u[i - d - 1];
    dir[i] = du > 0.0 ? 1 : (du < 0.0 ? -1 : 0);
  }
  // Samples to the next reversal: the theta_m slope window must not reach across one.
  std::vector<long> until(n, 0);
  for (std::size_t i = n - 1; i-- > 0;) until[i] = dir[i + 1] != dir[i] ? 1 : until[i + 1] + 1;
  std::vector<std::size_t> rows;
  double sum_abs_w = 0.0;
  long since = 0;
  int last = 0;
  bool up = false, down = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (dir[i] != last) {
      since = 0;
      last = dir[i];
    } else {
      ++since;
    }
    if (dir[i] != 0 && since >= settle && until[i] > static_cast<long>(half) && i >= half && i + half < n) {
      rows.push_back(i);
      (dir[i] > 0 ? up : down) = true;
    }
  }
  if (rows.size() < 10) throw std::invalid_argument("fitStaticTerms: fewer than 10 usable samples (ramp too short for settle_time)");
  if (!up || !down) throw std::invalid_argument("fitStaticTerms: the ramp must run both ways (Fc and the offset cannot be told apart)");

  Eigen::MatrixXd X(rows.size(), 3);
  Eigen::VectorXd y(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t i = rows[r];
    const double w_m = (in.theta_m[i + half] - in.theta_m[i - half]) * in.rate_hz / (2.0 * half);
    // u[k] acts over [k + d, k + d + 1): against the state sampled at i the staircase is centred on
    // (u[i - d] + u[i - d - 1]) / 2 (half a sample of a ramp is 4 mN.m at 8 N.m/s, Fc's size if ignored).
    X(static_cast<Eigen::Index>(r), 0) = -0.5 * (in.u[i - d] + in.u[i - d - 1]);
    X(static_cast<Eigen::Index>(r), 1) = dir[i];
    X(static_cast<Eigen::Index>(r), 2) = 1.0;
    y(static_cast<Eigen::Index>(r)) = in.c_mes[i] - in.f * w_m;
    sum_abs_w += std::abs(w_m);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  const Eigen::Vector3d beta = qr.solve(y);
  const Eigen::VectorXd res = y - X * beta;
  const double m = static_cast<double>(rows.size());
  const double s2 = res.squaredNorm() / (m - 3.0);
  const Eigen::Matrix3d cov = s2 * (X.transpose() * X).inverse();
  StaticFit fit;
  fit.gain = beta(0);
  fit.coulomb = beta(1);
  fit.offset = beta(2);
  fit.residual_rms = std::sqrt(res.squaredNorm() / m);
  fit.samples_used = static_cast<int>(rows.size());
  // The residuals of neighbouring samples are correlated (the motor's transient, quantization, friction's
  // smoothing are not white), so the textbook s^2 (X^T X)^-1 is too narrow. Batch means: the same regression on
  // each ramp cycle alone; the scatter of those estimates over the cycles, with Student's t for cycles - 1
  // degrees of freedom, gives the interval of their mean (the pooled estimate is kept as the value). With one
  // cycle the textbook covariance is used.
  std::array<double, 3> var{cov(0, 0), cov(1, 1), cov(2, 2)};
  double t_quantile = 1.959964;
  const int B = in.batches;
  if (B >= 2) {
    std::vector<Eigen::Vector3d> est;
    const std::size_t per = n / static_cast<std::size_t>(B);
    for (int b = 0; b < B; ++b) {
      std::vector<Eigen::Index> sel;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        if (rows[r] / per == static_cast<std::size_t>(b)) sel.push_back(static_cast<Eigen::Index>(r));
      }
      if (sel.size() < 10) continue;
      Eigen::MatrixXd Xb(sel.size(), 3);
      Eigen::VectorXd yb(sel.size());
      for (std::size_t j = 0; j < sel.size(); ++j) {
        Xb.row(static_cast<Eigen::Index>(j)) = X.row(sel[j]);
        yb(static_cast<Eigen::Index>(j)) = y(sel[j]);
      }
      est.push_back(Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(Xb).solve(yb));
    }
    if (est.size() >= 2) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& e : est) mean += e;
      mean /= static_cast<double>(est.size());
      Eigen::Vector3d ss = Eigen::Vector3d::Zero();
      for (const auto& e : est) ss += (e - mean).cwiseAbs2();
      const double nb = static_cast<double>(est.size());
      for (int i = 0; i < 3; ++i) var[static_cast<std::size_t>(i)] = std::max(var[static_cast<std::size_t>(i)], ss(i) / (nb * (nb - 1.0)));
      // Student's t, 97.5 %, for 1..9 degrees of freedom (then 1.96 + 2.4 / dof as an adequate tail).
      static const double t975[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262};
      const int dof = static_cast<int>(est.size()) - 1;
      t_quantile = dof <= 9 ? t975[dof - 1] : 1.959964 + 2.4 / dof;
    }
  }
  // The viscous term's error (f_std) moves Fc by f_std * |w_m| (the speed has the ramp's sign, as Fc's regressor).
  const double mean_w = sum_abs_w / m;
  var[1] += (in.f_std * mean_w) * (in.f_std * mean_w);
  for (int i = 0; i < 3; ++i) {
    fit.std_dev[static_cast<std::size_t>(i)] = std::sqrt(var[static_cast<std::size_t>(i)]);
    fit.interval95[static_cast<std::size_t>(i)] = {beta(i) - t_quantile * fit.std_dev[static_cast<std::size_t>(i)],
                                                   beta(i) + t_quantile * fit.std_dev[static_cast<std::size_t>(i)]};
  }
  return fit;
}

}  // namespace active_yoke
