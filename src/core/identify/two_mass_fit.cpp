#include "active_yoke/core/identify/two_mass_fit.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <ceres/ceres.h>

#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {
namespace {

using cd = std::complex<double>;
constexpr int kN = TwoMassParams::kCount;

void requireParams(const TwoMassParams& p) {
  auto bad = [](const char* name, double v, const char* allowed) {
    std::ostringstream os;
    os << "two-mass model: " << name << " = " << v << ": must be " << allowed;
    throw std::invalid_argument(os.str());
  };
  if (!(std::isfinite(p.k) && p.k > 0)) bad("k", p.k, "> 0 [N.m/rad]");
  if (!(std::isfinite(p.f) && p.f >= 0)) bad("f", p.f, ">= 0 [N.m.s/rad]");
  if (!(std::isfinite(p.Jm) && p.Jm > 0)) bad("Jm", p.Jm, "> 0 [kg.m^2]");
  if (!(std::isfinite(p.Jy) && p.Jy > 0)) bad("Jy", p.Jy, "> 0 [kg.m^2]");
  if (!(std::isfinite(p.gain) && p.gain > 0)) bad("gain", p.gain, "> 0 [-]");
  if (!(std::isfinite(p.b_free) && p.b_free >= 0)) bad("b_free", p.b_free, ">= 0 [N.m.s/rad]");
  if (!(std::isfinite(p.b_blocked) && p.b_blocked >= 0)) bad("b_blocked", p.b_blocked, ">= 0 [N.m.s/rad]");
}

// The sampled model of one set-up, from the commanded torque to its outputs (free: theta_y, theta_m, C_mes;
// blocked: theta_m, C_mes).
StateSpace sampledModel(const TwoMassParams& p, IdentSetup setup, double T) {
  if (setup == IdentSetup::kFree) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 1), C = Eigen::MatrixXd::Zero(3, 4);
    A(0, 2) = 1.0;
    A(1, 3) = 1.0;
    A(2, 0) = -p.k / p.Jy;
    A(2, 1) = p.k / p.Jy;
    A(2, 2) = -p.f / p.Jy;
    A(2, 3) = p.f / p.Jy;
    A(3, 0) = p.k / p.Jm;
    A(3, 1) = -p.k / p.Jm;
    A(3, 2) = p.f / p.Jm;
    A(3, 3) = -(p.f + p.b_free) / p.Jm;
    B(3, 0) = p.gain / p.Jm;
    C(0, 0) = 1.0;
    C(1, 1) = 1.0;
    C(2, 0) = p.k;
    C(2, 1) = -p.k;
    return discretizeZoh(StateSpace(A, B, C, Eigen::MatrixXd::Zero(3, 1)), T);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2), B = Eigen::MatrixXd::Zero(2, 1), C = Eigen::MatrixXd::Zero(2, 2);
  A(0, 1) = 1.0;
  A(1, 0) = -p.k / p.Jm;
  A(1, 1) = -(p.f + p.b_blocked) / p.Jm;
  B(1, 0) = p.gain / p.Jm;
  C(0, 0) = 1.0;
  C(1, 0) = -p.k;
  return discretizeZoh(StateSpace(A, B, C, Eigen::MatrixXd::Zero(2, 1)), T);
}

int rowOf(IdentSetup setup, IdentOutput out) {
  if (setup == IdentSetup::kFree) return static_cast<int>(out);
  if (out == IdentOutput::kThetaY) throw std::invalid_argument("two-mass model: the blocked yoke has no theta_y response (theta_y is held)");
  return out == IdentOutput::kThetaM ? 0 : 1;
}

cd responseOf(const StateSpace& d, int row, double omega, double T, int delay) {
  const cd z = std::exp(cd(0.0, omega * T));
  const int n = d.states();
  Eigen::MatrixXcd M = z * Eigen::MatrixXcd::Identity(n, n) - d.A.cast<cd>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(d.B.col(0).cast<cd>());
  const cd g = (d.C.row(row).cast<cd>() * x)(0);
  return g * std::pow(z, -delay);
}

// Residuals of all data sets for the parameters x (scaled: p_i = scale_i * x_i).
struct Residuals {
  const std::vector<FrfData>* data;
  std::array<double, kN> scale;
  double T;
  int delay;
  int count;

  bool operator()(const double* x0, const double* x1, const double* x2, const double* x3, const double* x4,
                  const double* x5, const double* x6, double* r) const {
    const double* x[kN] = {x0, x1, x2, x3, x4, x5, x6};
    std::array<double, kN> a;
    for (int i = 0; i < kN; ++i) a[static_cast<std::size_t>(i)] = scale[static_cast<std::size_t>(i)] * x[i][0];
    TwoMassParams p = TwoMassParams::fromArray(a);
    // A central difference at a bound may step just outside it: evaluate there with the value clamped.
    p.f = std::max(p.f, 0.0);
    p.b_free = std::max(p.b_free, 0.0);
    p.b_blocked = std::max(p.b_blocked, 0.0);
    if (!(p.k > 0 && p.Jm > 0 && p.Jy > 0 && p.gain > 0)) return false;
    StateSpace free_model, blocked_model;
    bool have_free = false, have_blocked = false;
    int j = 0;
    for (const FrfData& d : *data) {
      const bool is_free = d.setup == IdentSetup::kFree;
      if (is_free && !have_free) {
        free_model = sampledModel(p, IdentSetup::kFree, T);
        have_free = true;
      }
      if (!is_free && !have_blocked) {
        blocked_model = sampledModel(p, IdentSetup::kBlocked, T);
        have_blocked = true;
      }
      const StateSpace& m = is_free ? free_model : blocked_model;
      const int row = rowOf(d.setup, d.output);
      for (std::size_t l = 0; l < d.omega.size(); ++l) {
        // sigma^2 = E|dG|^2 is shared by Re and Im: each has sigma^2 / 2, so each residual is scaled by sqrt(2).
        const cd e = (responseOf(m, row, d.omega[l], T, delay) - d.G[l]) * (std::sqrt(2.0) / d.sigma[l]);
        r[j++] = e.real();
        r[j++] = e.imag();
      }
    }
    return j == count;
  }
};

}  // namespace

TwoMassParams TwoMassParams::fromArray(const std::array<double, kCount>& a) {
  TwoMassParams p;
  p.k = a[0];
  p.f = a[1];
  p.Jm = a[2];
  p.Jy = a[3];
  p.gain = a[4];
  p.b_free = a[5];
  p.b_blocked = a[6];
  return p;
}

const char* TwoMassParams::name(int i) {
  static const char* names[kCount] = {"k", "f", "Jm", "Jy", "gain", "b_free", "b_blocked"};
  return (i >= 0 && i < kCount) ? names[i] : "?";
}

cd twoMassResponse(const TwoMassParams& p, IdentSetup setup, IdentOutput output, double omega, double T, int delay) {
  requireParams(p);
  if (!(T > 0.0)) throw std::invalid_argument("two-mass model: sample_time must be > 0 [s]");
  if (delay < 0) throw std::invalid_argument("two-mass model: delay must be >= 0 [samples]");
  const int row = rowOf(setup, output);
  return responseOf(sampledModel(p, setup, T), row, omega, T, delay);
}

TwoMassFit fitTwoMass(const std::vector<FrfData>& data, const TwoMassParams& initial, const TwoMassFitOptions& o) {
  requireParams(initial);
  if (data.empty()) throw std::invalid_argument("fitTwoMass: no data");
  if (!(o.sample_time > 0.0) || o.delay < 0) throw std::invalid_argument("fitTwoMass: sample_time > 0 [s] and delay >= 0 needed");
  bool any_free = false, any_blocked = false;
  int count = 0;
  for (const FrfData& d : data) {
    rowOf(d.setup, d.output);
    if (d.G.size() != d.omega.size() || d.sigma.size() != d.omega.size()) {
      throw std::invalid_argument("fitTwoMass: omega, G and sigma of a data set differ in length");
    }
    for (double s : d.sigma) {
      if (!(std::isfinite(s) && s > 0.0)) throw std::invalid_argument("fitTwoMass: every sigma must be finite and > 0");
    }
    (d.setup == IdentSetup::kFree ? any_free : any_blocked) = true;
    count += 2 * static_cast<int>(d.omega.size());
  }

  TwoMassFit fit;
  std::array<bool, kN> free_param = {true, true, true, any_free, true, any_free, any_free && any_blocked};
  std::array<double, kN> scale = initial.array();
  // Nuisance dampings start at 0: scale them by f so the parameter is O(1).
  const double damping_scale = std::max(initial.f, 0.1);
  scale[1] = damping_scale;
  scale[5] = damping_scale;
  scale[6] = damping_scale;
  std::array<double, kN> x{};
  const std::array<double, kN> init = initial.array();
  for (int i = 0; i < kN; ++i) x[static_cast<std::size_t>(i)] = init[static_cast<std::size_t>(i)] / scale[static_cast<std::size_t>(i)];

  auto* functor = new Residuals{&data, scale, o.sample_time, o.delay, count};
  auto* cost = new ceres::NumericDiffCostFunction<Residuals, ceres::CENTRAL, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1, 1>(
      functor, ceres::TAKE_OWNERSHIP, count);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, &x[0], &x[1], &x[2], &x[3], &x[4], &x[5], &x[6]);
  for (int i = 0; i < kN; ++i) {
    double* xi = &x[static_cast<std::size_t>(i)];
    const bool nonneg = (i == 1 || i == 5 || i == 6);
    problem.SetParameterLowerBound(xi, 0, nonneg ? 0.0 : 1e-3);
    problem.SetParameterUpperBound(xi, 0, nonneg ? 1e3 : 1e3);
    if (!free_param[static_cast<std::size_t>(i)]) problem.SetParameterBlockConstant(xi);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  fit.converged = summary.IsSolutionUsable() && summary.termination_type == ceres::CONVERGENCE;
  fit.report = summary.BriefReport();
  fit.chi2 = 2.0 * summary.final_cost;
  fit.residuals = count;
  int n_free = 0;
  for (bool b : free_param) n_free += b ? 1 : 0;
  fit.dof = count - n_free;
  fit.reduced_chi2 = fit.dof > 0 ? fit.chi2 / fit.dof : 0.0;

  std::array<double, kN> p{};
  for (int i = 0; i < kN; ++i) p[static_cast<std::size_t>(i)] = scale[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
  fit.params = TwoMassParams::fromArray(p);
  fit.fitted = free_param;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // pseudo-inverse: an unidentifiable direction shows up as a huge variance
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int i = 0; i < kN; ++i) {
    if (free_param[static_cast<std::size_t>(i)]) blocks.emplace_back(&x[static_cast<std::size_t>(i)], &x[static_cast<std::size_t>(i)]);
  }
  fit.covariance_ok = covariance.Compute(blocks, &problem);
  const double s2 = o.scale_by_reduced_chi2 ? std::max(1.0, fit.reduced_chi2) : 1.0;
  for (int i = 0; i < kN; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    double var = 0.0;
    if (fit.covariance_ok && free_param[ui]) {
      covariance.GetCovarianceBlock(&x[ui], &x[ui], &var);
    }
    fit.std_dev[ui] = std::sqrt(std::max(var, 0.0) * s2) * scale[ui];
    fit.interval95[ui] = {p[ui] - 1.959964 * fit.std_dev[ui], p[ui] + 1.959964 * fit.std_dev[ui]};
  }
  return fit;
}

}  // namespace active_yoke
