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
    X(static_cast<Eigen::Index>(r), 0) = -in.u[i - d];
    X(static_cast<Eigen::Index>(r), 1) = dir[i];
    X(static_cast<Eigen::Index>(r), 2) = 1.0;
    y(static_cast<Eigen::Index>(r)) = in.c_mes[i] - in.f * w_m;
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
  // The residuals of neighbouring samples are correlated (sensor noise is white, but the motor's transient
  // and quantization are not): inflate the variance by the residuals' integrated autocorrelation over lags
  // (1 + 2 sum rho_j up to the first negative lag), the effective-sample-size correction.
  double var0 = res.squaredNorm() / m, tau = 1.0;
  for (Eigen::Index lag = 1; lag < std::min<Eigen::Index>(res.size() - 1, 2000); ++lag) {
    double c = 0.0;
    for (Eigen::Index i = lag; i < res.size(); ++i) c += res(i) * res(i - lag);
    const double rho = c / m / var0;
    if (rho <= 0.0) break;
    tau += 2.0 * rho;
  }
  for (int i = 0; i < 3; ++i) {
    fit.std_dev[static_cast<std::size_t>(i)] = std::sqrt(cov(i, i) * tau);
    fit.interval95[static_cast<std::size_t>(i)] = {beta(i) - 1.959964 * fit.std_dev[static_cast<std::size_t>(i)],
                                                   beta(i) + 1.959964 * fit.std_dev[static_cast<std::size_t>(i)]};
  }
  return fit;
}

}  // namespace active_yoke
