// Structured H-infinity by the NLopt epigraph form (robust.md sec. 2.2, option 2):
//   min t  s.t.  sigma_max(T_zw(x, j w_k)) <= t on a log grid,  alpha(A_loop(x)) <= -margin,
// solved by LD_SLSQP with analytic gradients. T_zw has one input, so sigma_max is the Euclidean norm of a
// 2-vector and is smooth wherever T != 0; the gradient w.r.t. the lifted controller Kt = [[D_K, C_K],
// [B_K, A_K]] is the rank-one Re(a b^H) of Apkarian-Noll. After each solve, the exact peak frequency is added
// to the grid and the problem re-solved, so the grid cannot hide a peak between points.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "active_yoke/core/robust/synth.h"

#include "active_yoke/core/robust/peak_gain.h"

namespace active_yoke {
namespace {

using cd = std::complex<double>;
constexpr int kParams = 11;  // la0, la1, D(3), B row 0 (3), B row 1 (3)

// Physical controller from scaled parameters: a0 = W^2 e^x0, a1 = W e^x1, D_j = g_j x, B0_j = g_j W x,
// B1_j = g_j W^2 x, so that every parameter of a sensible controller is O(1).
struct Scaling {
  double W = 1000.0;                             // frequency scale [rad/s]
  Eigen::Vector3d g = Eigen::Vector3d::Ones();   // per-input gain scale [N.m/rad, N.m/rad, -]
};

struct Problem {
  GeneralizedPlant gp;
  Eigen::MatrixXd B1, B2, C1, C2, D11, D12, D21;
  Eigen::MatrixXd Al, Bl, Cl;  // loop-only (delayed plant) A, B2, C2 for the stability constraint
  Scaling sc;
  std::vector<double> grid;
  double margin = 1.0;
  int evals = 0;
};

StateSpace controllerOf(const double* x, const Scaling& sc) {
  Eigen::Matrix<double, 2, 3> B;
  Eigen::RowVector3d D;
  for (int j = 0; j < 3; ++j) {
    D(j) = sc.g(j) * x[2 + j];
    B(0, j) = sc.g(j) * sc.W * x[5 + j];
    B(1, j) = sc.g(j) * sc.W * sc.W * x[8 + j];
  }
  return canonicalController(sc.W * sc.W * std::exp(x[0]), sc.W * std::exp(x[1]), B, D);
}

// d(.)/dx from d(.)/dKt (3 x 5: rows u, xk'; columns y, xk).
void chain(const Eigen::MatrixXd& G, const double* x, const Scaling& sc, double* out) {
  const double a0 = sc.W * sc.W * std::exp(x[0]), a1 = sc.W * std::exp(x[1]);
  out[0] = -G(2, 3) * a0;
  out[1] = -G(1, 3) * a1;
  for (int j = 0; j < 3; ++j) {
    out[2 + j] = G(0, j) * sc.g(j);
    out[5 + j] = G(1, j) * sc.g(j) * sc.W;
    out[8 + j] = G(2, j) * sc.g(j) * sc.W * sc.W;
  }
}

Problem makeProblem(const SynthWeights& w, const SynthOptions& o) {
  Problem p;
  const double T = 1.0 / o.rate_hz;
  p.gp = buildGeneralizedPlant(o.plant, w, T, o.delay_samples);
  const StateSpace& P = p.gp.P;
  const int nw = p.gp.nw, nu = p.gp.nu, nz = p.gp.nz, ny = p.gp.ny, nl = p.gp.n_loop;
  p.B1 = P.B.leftCols(nw);
  p.B2 = P.B.rightCols(nu);
  p.C1 = P.C.topRows(nz);
  p.C2 = P.C.bottomRows(ny);
  p.D11 = P.D.topLeftCorner(nz, nw);
  p.D12 = P.D.topRightCorner(nz, nu);
  p.D21 = P.D.bottomLeftCorner(ny, nw);
  p.Al = P.A.topLeftCorner(nl, nl);
  p.Bl = p.B2.topRows(nl);
  p.Cl = p.C2.leftCols(nl);
  p.sc.W = 1.0 / std::max(o.pd.tau_v, 1e-6);
  p.sc.g << std::max(o.pd.Kp, 1.0), std::max(o.pd.Kv / o.pd.tau_v, 1.0), 1.0;
  p.margin = o.stability_margin;
  p.grid.resize(o.grid_points);
  for (int k = 0; k < o.grid_points; ++k) {
    p.grid[k] = o.omega_min * std::pow(o.omega_max / o.omega_min, k / double(o.grid_points - 1));
  }
  return p;
}

struct ClosedLoop {
  Eigen::MatrixXd A, B, C, D;
};

ClosedLoop close(const Problem& p, const StateSpace& K) {
  const int n = p.gp.P.states(), nk = K.states();
  ClosedLoop c;
  c.A.resize(n + nk, n + nk);
  c.A << p.gp.P.A + p.B2 * K.D * p.C2, p.B2 * K.C, K.B * p.C2, K.A;
  c.B.resize(n + nk, 1);
  c.B << p.B1 + p.B2 * K.D * p.D21, K.B * p.D21;
  c.C.resize(p.gp.nz, n + nk);
  c.C << p.C1 + p.D12 * K.D * p.C2, p.D12 * K.C;
  c.D = p.D11 + p.D12 * K.D * p.D21;
  return c;
}

// sigma(w) = |T(jw)| and, if G != nullptr, d sigma / d Kt.
double sigmaAt(const Problem& p, const ClosedLoop& c, int nk, double w, Eigen::MatrixXd* G) {
  const int n = static_cast<int>(c.A.rows()), np = n - nk;
  Eigen::MatrixXcd Gam = -c.A.cast<cd>();
  Gam.diagonal().array() += cd(0.0, w);
  const Eigen::MatrixXcd Ginv = Gam.partialPivLu().inverse();
  const Eigen::VectorXcd H = Ginv * c.B.cast<cd>();
  const Eigen::VectorXcd T = c.C.cast<cd>() * H + c.D.cast<cd>();
  const double s = T.norm();
  if (G == nullptr) return s;
  if (s <= 0.0) {
    G->setZero(1 + nk, p.gp.ny + nk);
    return s;
  }
  const Eigen::VectorXcd u = T / s;
  const Eigen::VectorXcd FHu = Ginv.adjoint() * (c.C.transpose().cast<cd>() * u);  // Gam^-H C^H u
  Eigen::VectorXcd a(1 + nk), b(p.gp.ny + nk);
  a.head(1) = p.B2.transpose().cast<cd>() * FHu.head(np) + p.D12.transpose().cast<cd>() * u;
  a.tail(nk) = FHu.tail(nk);
  b.head(p.gp.ny) = p.C2.cast<cd>() * H.head(np) + p.D21.cast<cd>();
  b.tail(nk) = H.tail(nk);
  *G = (a * b.adjoint()).real();
  return s;
}

// Spectral abscissa of the loop (delayed plant + K) and its gradient w.r.t. Kt.
double abscissaAt(const Problem& p, const StateSpace& K, Eigen::MatrixXd* G) {
  const int nl = static_cast<int>(p.Al.rows()), nk = K.states();
  Eigen::MatrixXd A(nl + nk, nl + nk);
  A << p.Al + p.Bl * K.D * p.Cl, p.Bl * K.C, K.B * p.Cl, K.A;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, G != nullptr);
  const Eigen::VectorXcd lam = es.eigenvalues();
  int i = 0;
  lam.real().maxCoeff(&i);
  if (G != nullptr) {
    const Eigen::MatrixXcd V = es.eigenvectors();
    const Eigen::MatrixXcd Vinv = V.inverse();
    Eigen::VectorXcd wl(1 + nk), vr(p.gp.ny + nk);
    const Eigen::RowVectorXcd left = Vinv.row(i);
    wl.head(1) = (left.head(nl) * p.Bl.cast<cd>()).transpose();
    wl.tail(nk) = left.tail(nk).transpose();
    vr.head(p.gp.ny) = p.Cl.cast<cd>() * V.col(i).head(nl);
    vr.tail(nk) = V.col(i).tail(nk);
    *G = (wl * vr.transpose()).real();
  }
  return lam(i).real();
}

struct Callback {
  Problem* p;
};

void gridConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  Problem& p = *static_cast<Callback*>(data)->p;
  ++p.evals;
  const StateSpace K = controllerOf(x, p.sc);
  const ClosedLoop c = close(p, K);
  Eigen::MatrixXd G;
  double dx[kParams];
  for (unsigned k = 0; k < m; ++k) {
    const double s = sigmaAt(p, c, K.states(), p.grid[k], grad ? &G : nullptr);
    result[k] = s - x[kParams];
    if (grad) {
      chain(G, x, p.sc, dx);
      for (int j = 0; j < kParams; ++j) grad[k * n + j] = dx[j];
      grad[k * n + kParams] = -1.0;
    }
  }
}

double stabilityConstraint(unsigned n, const double* x, double* grad, void* data) {
  Problem& p = *static_cast<Callback*>(data)->p;
  const StateSpace K = controllerOf(x, p.sc);
  Eigen::MatrixXd G;
  // Scaled by the frequency scale so the constraint is O(1) like the grid constraints.
  const double alpha = abscissaAt(p, K, grad ? &G : nullptr);
  if (grad) {
    double dx[kParams];
    chain(G, x, p.sc, dx);
    for (int j = 0; j < kParams; ++j) grad[j] = dx[j] / p.sc.W * 100.0;
    grad[kParams] = 0.0;
    for (unsigned j = kParams + 1; j < n; ++j) grad[j] = 0.0;
  }
  return (alpha + p.margin) / p.sc.W * 100.0;
}

// Epigraph objective: t itself.
double objectiveT(unsigned n, const double* x, double* grad, void* /*data*/) {
  if (grad) {
    for (unsigned j = 0; j < n; ++j) grad[j] = 0.0;
    grad[kParams] = 1.0;
  }
  return x[kParams];
}

double gridMax(Problem& p, const std::vector<double>& x) {
  const StateSpace K = controllerOf(x.data(), p.sc);
  const ClosedLoop c = close(p, K);
  double m = 0.0;
  for (double w : p.grid) m = std::max(m, sigmaAt(p, c, K.states(), w, nullptr));
  return m;
}

bool loopStable(Problem& p, const std::vector<double>& x) {
  return abscissaAt(p, controllerOf(x.data(), p.sc), nullptr) <= -p.margin;
}

// One local solve (with peak-refinement rounds) from x; returns the exact gamma, +inf if unstable.
double localSolve(Problem base, std::vector<double>& x, const SynthOptions& o, int* evals) {
  Problem p = std::move(base);
  p.evals = 0;
  Callback cb{&p};
  double gamma = std::numeric_limits<double>::infinity();
  double prev_gamma = gamma;
  for (int round = 0; round <= o.refine_rounds; ++round) {
    nlopt::opt opt(nlopt::LD_SLSQP, kParams + 1);
    std::vector<double> lb(kParams + 1, -1e3), ub(kParams + 1, 1e3);
    const double amax = o.pole_max / p.sc.W;
    lb[0] = std::log(1e-8);
    ub[0] = 2.0 * std::log(amax);
    lb[1] = std::log(1e-5);
    ub[1] = std::log(amax);
    lb[kParams] = 0.0;
    ub[kParams] = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 2; ++j) x[j] = std::min(std::max(x[j], lb[j]), ub[j]);
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(objectiveT, &cb);
    const std::vector<double> tol(p.grid.size(), 1e-9);
    opt.add_inequality_mconstraint(gridConstraints, &cb, tol);
    opt.add_inequality_constraint(stabilityConstraint, &cb, 1e-9);
    opt.set_xtol_rel(o.xtol_rel);
    opt.set_ftol_rel(1e-9);
    opt.set_maxeval(o.max_evals);
    std::vector<double> z(x);
    z.resize(kParams + 1);
    z[kParams] = gridMax(p, z) * 1.001;
    double fz = 0.0;
    try {
      opt.optimize(z, fz);
    } catch (const nlopt::roundoff_limited&) {
      // SLSQP reports roundoff once it cannot improve further; z holds the last iterate.
    } catch (const std::runtime_error&) {
      // NLopt's generic failure (e.g. a singular QP far from a solution): keep what we have.
    }
    std::vector<double> xn(z.begin(), z.begin() + kParams);
    if (!loopStable(p, xn)) break;  // keep the last stable iterate
    x = xn;
    const StateSpace K = controllerOf(x.data(), p.sc);
    const StateSpace T = closeLoop(p.gp, K);
    const PeakGain pk = peakGain(T, o.omega_min * 1e-2, o.omega_max * 10.0, 2000);
    gamma = pk.gamma;
    const double on_grid = gridMax(p, x);
    const bool grid_ok = pk.gamma <= on_grid * (1.0 + 1e-4);
    // SLSQP's quasi-Newton model can stall far from a minimum (seen from the PD start, where the W2 D_K(e)
    // term dominates by 3 orders of magnitude): a round that still gained > 1 % earns a fresh restart.
    if (grid_ok && !(gamma < 0.99 * prev_gamma)) break;
    prev_gamma = gamma;
    // Add the missed peak (and neighbours, so the next solve sees the slope).
    if (!grid_ok) {
      for (double f : {0.98, 1.0, 1.02}) p.grid.push_back(pk.omega * f);
    }
  }
  *evals += p.evals;
  return gamma;
}

std::vector<double> pdParams(const PdGains& pd, const Scaling& sc) {
  const StateSpace K = pdCanonicalController(pd);
  std::vector<double> x(kParams);
  x[0] = std::log(-K.A(1, 0) / (sc.W * sc.W));
  x[1] = std::log(-K.A(0, 0) / sc.W);
  for (int j = 0; j < 3; ++j) {
    x[2 + j] = K.D(0, j) / sc.g(j);
    x[5 + j] = K.B(0, j) / (sc.g(j) * sc.W);
    x[8 + j] = K.B(1, j) / (sc.g(j) * sc.W * sc.W);
  }
  return x;
}

void requireOpt(bool ok, const char* field, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream os;
  os << "SynthOptions." << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

void validate(const SynthOptions& o) {
  requireOpt(o.starts >= 0, "starts", o.starts, "an integer >= 0");
  requireOpt(o.max_evals >= 10, "max_evals", o.max_evals, "an integer >= 10");
  requireOpt(std::isfinite(o.rate_hz) && o.rate_hz > 0, "rate_hz", o.rate_hz, "a finite number > 0 [Hz]");
  requireOpt(o.delay_samples >= 0 && o.delay_samples <= 100, "delay_samples", o.delay_samples,
             "an integer in [0, 100] [samples]");
  requireOpt(std::isfinite(o.stability_margin) && o.stability_margin > 0, "stability_margin", o.stability_margin,
             "a finite number > 0 [1/s]");
  requireOpt(o.grid_points >= 20, "grid_points", o.grid_points, "an integer >= 20");
  requireOpt(std::isfinite(o.omega_min) && o.omega_min > 0, "omega_min", o.omega_min, "a finite number > 0 [rad/s]");
  requireOpt(std::isfinite(o.omega_max) && o.omega_max > o.omega_min, "omega_max", o.omega_max,
             "a finite number > omega_min [rad/s]");
  requireOpt(o.refine_rounds >= 0, "refine_rounds", o.refine_rounds, "an integer >= 0");
  requireOpt(std::isfinite(o.start_spread) && o.start_spread > 0, "start_spread", o.start_spread,
             "a finite number > 0 [-]");
  requireOpt(std::isfinite(o.pole_max) && o.pole_max > 0, "pole_max", o.pole_max, "a finite number > 0 [rad/s]");
  requireOpt(std::isfinite(o.xtol_rel) && o.xtol_rel > 0, "xtol_rel", o.xtol_rel, "a finite number > 0 [-]");
  requireOpt(std::isfinite(o.pd.tau_v) && o.pd.tau_v > 0, "pd.tau_v", o.pd.tau_v, "a finite number > 0 [s]");
  validate(o.plant);
}

StateSpace pdCanonicalController(const PdGains& pd) {
  // -Kv s/(tau s + 1) = -Kv/tau + (Kv/tau^2)/(s + 1/tau); times (s + 1/tau)/(s + 1/tau).
  const double p = 1.0 / pd.tau_v, r = pd.Kv / (pd.tau_v * pd.tau_v);
  Eigen::Matrix<double, 2, 3> B = Eigen::Matrix<double, 2, 3>::Zero();
  B(0, 1) = r;
  B(1, 1) = r * p;
  const Eigen::RowVector3d D(pd.Kp, -pd.Kv / pd.tau_v, 0.0);
  return canonicalController(p * p, 2.0 * p, B, D);
}

SynthResult evaluateController(const StateSpace& K, const SynthWeights& weights, const SynthOptions& o) {
  validate(weights);
  validate(o);
  SynthResult r;
  r.weights = weights;
  r.options = o;
  r.A = K.A;
  r.B = K.B;
  r.C = K.C;
  r.D = K.D;
  if (K.states() == 2 && K.C(0, 0) == 1.0 && K.C(0, 1) == 0.0 && K.A(0, 1) == 1.0 && K.A(1, 1) == 0.0) {
    r.a1 = -K.A(0, 0);
    r.a0 = -K.A(1, 0);
  }
  const double T = 1.0 / o.rate_hz;
  const GeneralizedPlant gp = buildGeneralizedPlant(o.plant, weights, T, o.delay_samples);
  const PeakGain pk = peakGain(closeLoop(gp, K), o.omega_min * 1e-2, o.omega_max * 10.0, 4000);
  r.gamma = pk.gamma;
  r.peak_frequency = pk.omega;
  r.spectral_abscissa = spectralAbscissa(loopMatrix(delayedPlant(o.plant, T, o.delay_samples), K));
  r.stable_continuous = r.spectral_abscissa < 0.0;
  r.spectral_radius = spectralRadius(sampledLoopMatrix(o.plant, K, T, o.delay_samples));
  r.stable_discrete = r.spectral_radius < 1.0;
  return r;
}

SynthResult synthesize(const SynthWeights& weights, const SynthOptions& o) {
  validate(weights);
  validate(o);
  const auto t0 = std::chrono::steady_clock::now();
  const Problem base = makeProblem(weights, o);
  const std::vector<double> x_pd = pdParams(o.pd, base.sc);

  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<double>> starts{x_pd};
  Problem probe = base;
  for (int s = 0; s < o.starts; ++s) {
    // Log-normal perturbation of the PD (magnitudes) plus an additive one (so zero entries move too);
    // unstable draws are rejected: the stability constraint is only a local guard.
    std::vector<double> x = x_pd;
    for (int tries = 0; tries < 200; ++tries) {
      x = x_pd;
      for (int j = 0; j < kParams; ++j) {
        if (j < 2) {
          x[j] += o.start_spread * 2.0 * normal(rng);
        } else {
          x[j] = x[j] * std::exp(o.start_spread * normal(rng)) + o.start_spread * normal(rng);
        }
      }
      if (loopStable(probe, x)) break;
    }
    starts.push_back(x);
  }

  SynthResult best;
  best.gamma = std::numeric_limits<double>::infinity();
  std::vector<double> gammas;
  int evals = 0;
  std::vector<double> x_best = x_pd;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    std::vector<double> x = starts[s];
    const double g = localSolve(base, x, o, &evals);
    gammas.push_back(g);
    if (g < best.gamma) {
      best.gamma = g;
      best.best_start = static_cast<int>(s);
      x_best = x;
    }
  }
  const StateSpace K = controllerOf(x_best.data(), base.sc);
  SynthResult r = evaluateController(K, weights, o);
  r.a0 = -K.A(1, 0);
  r.a1 = -K.A(0, 0);
  Problem p = base;
  r.gamma_grid = gridMax(p, x_best);
  r.gamma_pd = evaluateController(pdCanonicalController(o.pd), weights, o).gamma;
  r.iterations = evals;
  r.start_gammas = gammas;
  r.best_start = best.best_start;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace active_yoke
