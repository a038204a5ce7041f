// Felt-admittance synthesis (felt_synth.h): Subplex on the scaled canonical parameters, every evaluation on the
// exact sampled loop (DiscreteYokeLoop), so the design model is the loop as run up to Nyquist.
#include "active_yoke/core/robust/felt_synth.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <nlopt.hpp>

#include "active_yoke/core/robust/synth_plant.h"

namespace active_yoke {
namespace {

using cd = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kParams = 11;  // log a0, log a1, D(3), B row 0 (3), B row 1 (3)
constexpr double kW = 1000.0;  // frequency scale of the parameters [rad/s]
const double kGain[3] = {150.0, 4800.0, 1.0};  // per-input gain scale [N.m/rad, N.m/rad, -]

StateSpace controllerOf(const double* x) {
  Eigen::Matrix<double, 2, 3> B;
  Eigen::RowVector3d D;
  for (int j = 0; j < 3; ++j) {
    D(j) = kGain[j] * x[2 + j];
    B(0, j) = kGain[j] * kW * x[5 + j];
    B(1, j) = kGain[j] * kW * kW * x[8 + j];
  }
  // No static feedback of theta_m (K_thm(0) = B(1, 1) / a0 + D(1) = 0), as the PD's rate feedback: a DC gain on
  // the motor angle moves a real loop eigenvalue through z = 1 for small changes of Ja or of the pilot (seen:
  // designs unstable at every Ja for some hand). x[9] is therefore not a free parameter.
  const double a0 = kW * kW * std::exp(x[0]);
  B(1, 1) = -a0 * D(1);
  return canonicalController(a0, kW * std::exp(x[1]), B, D);
}

std::vector<double> paramsOf(const StateSpace& K) {
  if (K.states() != 2 || K.inputs() != 3 || K.outputs() != 1 || K.isDiscrete())
    throw std::invalid_argument("synthesizeFelt: the start controller must be continuous, 2 states, 3 inputs, 1 output");
  const bool canonical = K.A(0, 1) == 1.0 && K.A(1, 1) == 0.0 && K.C(0, 0) == 1.0 && K.C(0, 1) == 0.0;
  const double a1 = -K.A(0, 0), a0 = -K.A(1, 0);
  if (!canonical || !(a0 > 0 && a1 > 0))
    throw std::invalid_argument("synthesizeFelt: the start controller must be in observable canonical form with "
                                "a0 > 0, a1 > 0 (see canonicalController(), pdCanonicalController())");
  std::vector<double> x(kParams);
  x[0] = std::log(a0 / (kW * kW));
  x[1] = std::log(a1 / kW);
  for (int j = 0; j < 3; ++j) {
    x[2 + j] = K.D(0, j) / kGain[j];
    x[5 + j] = K.B(0, j) / (kGain[j] * kW);
    x[8 + j] = K.B(1, j) / (kGain[j] * kW * kW);
  }
  return x;
}

YokeLoopSpec withController(YokeLoopSpec s, const StateSpace& K) {
  s.controller.type = InnerControllerModel::Type::kStateSpace;
  s.controller.state_space = StateSpaceControllerSpec{};
  s.controller.state_space.name = "felt_synth";
  s.controller.state_space.system = K;
  s.pilot_Kp = 0.0;
  s.pilot_Dp = 0.0;
  s.use_admittance = true;
  // The compensation lead follows the controller (its servo lag), as the runtime derives it from the loaded one.
  return s.compensation_Jy > 0 ? withYokeCompensation(s, true) : s;
}

double controllerPoleRadius(const StateSpace& K) {
  const Eigen::VectorXcd ev = K.A.eigenvalues();
  double r = 0.0;
  for (int i = 0; i < ev.size(); ++i) {
    if (ev(i).real() >= 0.0) return kInf;  // an unstable (or integrating) controller is refused
    r = std::max(r, std::abs(ev(i)));
  }
  return r;
}

// The envelope grid (vertices included) of the Ja-limit constraint.
std::vector<PilotImpedance> envelopeGrid(const PilotEnvelopeBox& e, int n) {
  auto axis = [n](double lo, double hi) {
    std::vector<double> v;
    if (!(hi > lo)) return std::vector<double>{lo};
    for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / (n - 1));
    return v;
  };
  std::vector<PilotImpedance> g;
  for (double Jp : axis(0.0, e.Jp_max))
    for (double Kp : axis(0.0, e.Kp_max))
      for (double Dp : axis(e.Dp_min, e.Dp_max)) g.push_back(PilotImpedance{Jp, Dp, Kp});
  return g;
}

// Points of the boundary of the box [-r, r]^2: vertices and edge_points per edge, plus the half-radius vertices
// (a cheap guard against an island inside the box).
std::vector<std::pair<double, double>> boxPoints(double r, int edge_points) {
  std::vector<std::pair<double, double>> p;
  for (int i = 0; i < edge_points; ++i) {
    const double t = -r + 2.0 * r * i / (edge_points - 1);
    p.emplace_back(t, r);
    p.emplace_back(t, -r);
    if (i > 0 && i + 1 < edge_points) {
      p.emplace_back(r, t);
      p.emplace_back(-r, t);
    }
  }
  for (double a : {0.5 * r, -0.5 * r})
    for (double b : {0.5 * r, -0.5 * r}) p.emplace_back(a, b);
  return p;
}

struct Problem {
  YokeLoopSpec spec;
  FeltSynthOptions o;
  std::vector<double> omega;
  std::vector<cd> reference;
  std::vector<PilotImpedance> pilots;
  std::vector<std::pair<double, double>> box;
  std::vector<std::vector<std::pair<double, double>>> box_witnesses;  // per margin_Ja0
  int evals = 0;
};

Problem makeProblem(const YokeLoopSpec& spec, const FeltSynthOptions& o) {
  Problem p;
  p.spec = spec;
  p.o = o;
  for (int k = 0; k < o.band_points; ++k) {
    const double w = o.omega_min * std::pow(o.omega_max / o.omega_min, k / double(o.band_points - 1));
    const cd s(0.0, w);
    p.omega.push_back(w);
    p.reference.push_back(1.0 / (o.target.Ja * s * s + o.target.Da * s + o.target.Ka));
  }
  p.pilots = envelopeGrid(o.envelope, o.envelope_points);
  p.box = boxPoints(o.margin_target, o.edge_points);
  p.box_witnesses.resize(o.margin_Ja0.size());
  return p;
}

// Felt error and the constraint values (each <= 0 when met), all on the sampled loop.
FeltDesignScore score(Problem& p, const StateSpace& K, std::vector<double>* constraints) {
  ++p.evals;
  FeltDesignScore sc;
  std::vector<double> g;
  // Stability as a decay rate: ln(rho) / T + guard <= 0, in units of 10 1/s.
  auto rate = [&](double rho) { return (std::log(rho) / p.spec.sample_time + p.o.stability_guard) / 10.0; };
  const double pole_limit = p.o.pole_fraction * M_PI / p.spec.sample_time;
  g.push_back(controllerPoleRadius(K) / pole_limit - 1.0);
  for (int j = 0; j < 3; ++j) g.push_back(std::abs(K.D(0, j)) / p.o.hf_gain_max[j] - 1.0);
  try {
    YokeLoopSpec s = withController(p.spec, K);
    s.admittance = p.o.target;
    DiscreteYokeLoop loop(s);
    const double rho = loop.spectralRadius(0.0, 0.0);
    g.push_back(rate(rho));
    if (rho < 1.0) {
      const StateSpace felt = loop.pilotToYoke(0.0, 0.0);
      double e = 0.0;
      for (std::size_t k = 0; k < p.omega.size(); ++k)
        e = std::max(e, std::abs(felt.frequencyResponse(p.omega[k])(0, 0) / p.reference[k] - 1.0));
      sc.error = e;
    } else {
      sc.error = kInf;
    }
    for (std::size_t i = 0; i < p.o.margin_Ja0.size(); ++i) {
      const double Ja0 = p.o.margin_Ja0[i];
      YokeLoopSpec m = s;
      m.admittance.Ja = Ja0;
      DiscreteYokeLoop ml(m);
      // The box stops where the internal Ja would reach 0 (compensated loops).
      const double cap = m.compensation_Jy > 0 ? 0.999 * (1.0 - m.compensation_Jy / Ja0) : 0.999;
      double worst = ml.spectralRadius(0.0, 0.0);
      for (const auto& d : p.box) worst = std::max(worst, ml.spectralRadius(d.first, std::max(d.second, -cap)));
      for (const auto& d : p.box_witnesses[i])
        worst = std::max(worst, ml.spectralRadius(d.first, std::max(d.second, -cap)));
      g.push_back(rate(worst));
    }
    {
      YokeLoopSpec j = s;
      j.admittance.Ja = p.o.ja_limit_target;
      DiscreteYokeLoop jl(j);
      double worst = 0.0;
      for (const PilotImpedance& h : p.pilots) {
        jl.setPilot(h.Kp, h.Dp);
        worst = std::max(worst, jl.spectralRadius(h.Jp / j.plant.Jy, 0.0));
      }
      g.push_back(rate(worst));
    }
  } catch (const std::exception&) {
    sc.error = kInf;
    g.push_back(kInf);
  }
  sc.violation = *std::max_element(g.begin(), g.end());
  if (!std::isfinite(sc.error)) sc.violation = std::max(sc.violation, 1.0);
  if (constraints) *constraints = g;
  return sc;
}

// Penalized objective; remembers the best feasible point (and, while none is, the least infeasible one).
struct Callback {
  Problem* p;
  std::vector<double> best_x;
  double best_error = kInf, best_violation = kInf;
};

double objective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* cb = static_cast<Callback*>(data);
  const FeltDesignScore s = score(*cb->p, controllerOf(x), nullptr);
  const bool feasible = s.violation <= 0.0 && std::isfinite(s.error);
  const bool better = feasible ? (cb->best_violation > 0.0 || s.error < cb->best_error)
                               : (cb->best_violation > 0.0 && s.violation < cb->best_violation);
  if (better) {
    cb->best_x.assign(x, x + n);
    cb->best_error = s.error;
    cb->best_violation = s.violation;
  }
  const double e = std::isfinite(s.error) ? s.error : 1e3;
  const double v = std::isfinite(s.violation) ? s.violation : 1e3;
  return e + cb->p->o.penalty * std::max(0.0, v);
}

void require(bool ok, const char* field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << "FeltSynthOptions." << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

void validate(const FeltSynthOptions& o) {
  require(o.starts >= 0, "starts", o.starts, "an integer >= 0");
  require(o.max_evals >= 20, "max_evals", o.max_evals, "an integer >= 20");
  require(std::isfinite(o.start_spread) && o.start_spread > 0, "start_spread", o.start_spread, "a finite number > 0");
  if (auto why = checkAdmittance(o.target)) throw std::invalid_argument("FeltSynthOptions.target: " + *why);
  require(std::isfinite(o.omega_min) && o.omega_min > 0, "omega_min", o.omega_min, "a finite number > 0 [rad/s]");
  require(std::isfinite(o.omega_max) && o.omega_max > o.omega_min, "omega_max", o.omega_max,
          "a finite number > omega_min [rad/s]");
  require(o.band_points >= 4, "band_points", o.band_points, "an integer >= 4");
  require(!o.margin_Ja0.empty(), "margin_Ja0.size()", 0, "at least one Ja0");
  for (double J : o.margin_Ja0) require(std::isfinite(J) && J > 0, "margin_Ja0[i]", J, "a finite number > 0 [kg.m^2]");
  require(std::isfinite(o.margin_target) && o.margin_target > 0 && o.margin_target < 0.999, "margin_target",
          o.margin_target, "in (0, 0.999) [-]");
  require(o.edge_points >= 2, "edge_points", o.edge_points, "an integer >= 2");
  require(std::isfinite(o.ja_limit_target) && o.ja_limit_target > 0, "ja_limit_target", o.ja_limit_target,
          "a finite number > 0 [kg.m^2]");
  require(o.verify_rounds >= 0, "verify_rounds", o.verify_rounds, "an integer >= 0");
  require(o.envelope_points >= 2, "envelope_points", o.envelope_points, "an integer >= 2");
  require(std::isfinite(o.pole_fraction) && o.pole_fraction > 0 && o.pole_fraction <= 1, "pole_fraction",
          o.pole_fraction, "in (0, 1] [-]");
  for (double h : o.hf_gain_max) require(std::isfinite(h) && h > 0, "hf_gain_max[i]", h, "a finite number > 0");
  require(std::isfinite(o.stability_guard) && o.stability_guard >= 0, "stability_guard", o.stability_guard,
          "a finite number >= 0 [1/s]");
  require(std::isfinite(o.penalty) && o.penalty > 0, "penalty", o.penalty, "a finite number > 0 [-]");
}

FeltDesignScore scoreFeltDesign(const YokeLoopSpec& spec, const StateSpace& K, const FeltSynthOptions& o) {
  validate(o);
  validate(spec);
  Problem p = makeProblem(spec, o);
  std::vector<double> g;
  FeltDesignScore sc = score(p, K, &g);
  sc.constraints = g;
  return sc;
}

FeltSynthResult synthesizeFelt(const YokeLoopSpec& spec, const StateSpace& start, const FeltSynthOptions& o) {
  validate(o);
  validate(spec);
  Problem p = makeProblem(spec, o);
  const std::vector<double> x0 = paramsOf(start);
  FeltSynthResult res;
  res.error_start = score(p, start, nullptr).error;

  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<double>> starts{x0};
  for (int s = 0; s < o.starts; ++s) {
    std::vector<double> x = x0;
    for (int j = 0; j < kParams; ++j) {
      if (j < 2)
        x[j] += o.start_spread * normal(rng);
      else
        x[j] = x[j] * std::exp(o.start_spread * normal(rng)) + 0.1 * o.start_spread * normal(rng);
    }
    starts.push_back(x);
  }
  // Bounds: controller poles below the limit and D within the roll-off bounds are also constraints; the box
  // keeps Subplex's simplices in a sane region.
  const double pole_limit = o.pole_fraction * M_PI / spec.sample_time;
  std::vector<double> lb(kParams, -50.0), ub(kParams, 50.0);
  lb[0] = std::log(1e-8);
  ub[0] = 2.0 * std::log(pole_limit / kW) - 1e-9;
  lb[1] = std::log(1e-5);
  ub[1] = std::log(2.0 * pole_limit / kW);
  for (int j = 0; j < 3; ++j) {
    lb[2 + j] = -o.hf_gain_max[j] / kGain[j];
    ub[2 + j] = o.hf_gain_max[j] / kGain[j];
  }
  double best_err = kInf, best_viol = kInf;
  std::vector<double> x_best = x0;
  auto localRun = [&](std::vector<double> x) {
    for (int j = 0; j < kParams; ++j) x[j] = std::min(std::max(x[j], lb[j]), ub[j]);
    Callback cb{&p, x};
    nlopt::opt opt(nlopt::LN_SBPLX, kParams);
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(objective, &cb);
    opt.set_maxeval(o.max_evals);
    opt.set_xtol_rel(1e-6);
    opt.set_initial_step(std::vector<double>(kParams, 0.05));
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
    }
    return cb.best_x;
  };
  for (std::size_t s = 0; s < starts.size(); ++s) {
    const std::vector<double> x = localRun(starts[s]);
    const FeltDesignScore sc = score(p, controllerOf(x.data()), nullptr);
    const bool feasible = sc.violation <= 0.0 && std::isfinite(sc.error);
    res.start_errors.push_back(feasible ? sc.error : kInf);
    // Feasible beats infeasible; among feasible the smaller error; among infeasible the smaller violation.
    const bool better = feasible ? (best_viol > 0.0 || sc.error < best_err) : (best_viol > 0.0 && sc.violation < best_viol);
    if (better) {
      best_err = sc.error;
      best_viol = sc.violation;
      x_best = x;
      res.best_start = static_cast<int>(s);
    }
  }
  // Verification rounds: the full discrete tools judge; what they find unstable becomes a witness.
  auto verify = [&](const std::vector<double>& x, bool add) {
    const YokeLoopSpec s = withController(p.spec, controllerOf(x.data()));
    bool ok = true;
    res.discrete_margins.clear();
    for (std::size_t i = 0; i < o.margin_Ja0.size(); ++i) {
      YokeLoopSpec m = s;
      m.admittance.Ja = o.margin_Ja0[i];
      MarginResult mr;
      try {
        mr = discreteMargin(m);
      } catch (const std::exception&) {
        mr.nominal_stable = false;
      }
      res.discrete_margins.push_back(mr.nominal_stable ? mr.margin : 0.0);
      if (mr.nominal_stable && !(mr.margin < o.margin_target)) continue;
      ok = false;
      const double norm = std::max(std::abs(mr.worst_dJp), std::abs(mr.worst_dJa));
      if (add && mr.nominal_stable && std::isfinite(norm) && norm > 1e-9) {
        p.box_witnesses[i].emplace_back(mr.worst_dJp, mr.worst_dJa);
        const double sc = o.margin_target / norm;  // the same direction at the required radius
        p.box_witnesses[i].emplace_back(mr.worst_dJp * sc, mr.worst_dJa * sc);
        res.witnesses += 2;
      }
    }
    JaLimitResult jl;
    try {
      YokeLoopSpec j = s;
      j.admittance.Ja = std::max(o.ja_limit_target, 1.0);
      JaLimitOptions jo;
      jo.rel_tol = 1e-2;
      jl = jaLimit(j, o.envelope, jo);
    } catch (const std::exception&) {
      jl.Ja_min = kInf;
    }
    res.ja_limit = jl.Ja_min;
    if (!(jl.Ja_min <= o.ja_limit_target)) {
      ok = false;
      if (add && std::isfinite(jl.worst_Jp) && std::isfinite(jl.worst_Dp) && std::isfinite(jl.worst_Kp)) {
        p.pilots.push_back(PilotImpedance{jl.worst_Jp, jl.worst_Dp, jl.worst_Kp});
        ++res.witnesses;
      }
    }
    return ok;
  };
  for (int round = 0; round < o.verify_rounds; ++round) {
    if (best_viol <= 0.0 && verify(x_best, true)) break;
    if (best_viol > 0.0) break;  // not even the sampled problem is feasible: nothing to sharpen
    // Re-optimize the best design and the start against the sharpened constraints.
    best_err = kInf;
    best_viol = kInf;
    for (const std::vector<double>& x : {x_best, x0}) {
      const std::vector<double> xr = localRun(x);
      const FeltDesignScore sc = score(p, controllerOf(xr.data()), nullptr);
      const bool feasible = sc.violation <= 0.0 && std::isfinite(sc.error);
      const bool better =
          feasible ? (best_viol > 0.0 || sc.error < best_err) : (best_viol > 0.0 && sc.violation < best_viol);
      if (better) {
        best_err = sc.error;
        best_viol = sc.violation;
        x_best = xr;
      }
    }
  }
  res.verified = best_viol <= 0.0 && verify(x_best, false);
  res.controller = controllerOf(x_best.data());
  const FeltDesignScore sc = score(p, res.controller, nullptr);
  res.error = sc.error;
  res.constraint_violation = sc.violation;
  res.feasible = sc.violation <= 0.0 && std::isfinite(sc.error);
  res.evaluations = p.evals;
  return res;
}

}  // namespace active_yoke
