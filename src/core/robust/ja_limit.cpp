#include "active_yoke/core/robust/ja_limit.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "active_yoke/core/robust/eigen_balance.h"
#include "active_yoke/core/robust/box_margin.h"

namespace active_yoke {
namespace {

void bad(const char* field, double v, const char* allowed) {
  std::ostringstream os;
  os << field << " = " << v << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

double continuousGrowth(YokeLoopSpec s, double Ja, double Jp, double Kp, double Dp) {
  s.admittance.Ja = Ja;
  s.pilot_Kp = Kp;
  s.pilot_Dp = Dp;
  const ContinuousYokeLoop L = buildContinuousLoop(s);
  return balancedEigenvalues(L.A(Jp / s.plant.Jy, 0.0)).real().maxCoeff();
}

// Envelope box in normalized coordinates: value = center + half * delta, only for non-degenerate ranges.
struct Envelope {
  struct Axis {
    int which;  // 0 Jp, 1 Kp, 2 Dp
    double center, half;
  };
  std::vector<Axis> axes;
  double c[3];

  explicit Envelope(const PilotEnvelopeBox& env) {
    c[0] = 0.5 * env.Jp_max;
    c[1] = 0.5 * env.Kp_max;
    c[2] = 0.5 * (env.Dp_min + env.Dp_max);
    const double h[3] = {0.5 * env.Jp_max, 0.5 * env.Kp_max, 0.5 * (env.Dp_max - env.Dp_min)};
    for (int i = 0; i < 3; ++i)
      if (h[i] > 0) axes.push_back({i, c[i], h[i]});
  }
  int dims() const { return static_cast<int>(axes.size()); }
  void pilot(const Eigen::VectorXd& d, double* v) const {
    for (int i = 0; i < 3; ++i) v[i] = c[i];
    for (std::size_t i = 0; i < axes.size(); ++i) v[axes[i].which] = axes[i].center + axes[i].half * d(i);
  }
};

// Growth of the loop at (Ja, pilot), reusing one discrete loop (only Yref / plant re-discretized).
class LoopEvaluator {
 public:
  LoopEvaluator(const YokeLoopSpec& spec, LoopDomain domain, const Envelope& env, int* counter)
      : spec_(spec), env_(env), counter_(counter) {
    if (domain == LoopDomain::kDiscrete) loop_ = std::make_unique<DiscreteYokeLoop>(spec_);
  }
  void setJa(double Ja) {
    if (Ja == Ja_) return;
    Ja_ = Ja;
    if (loop_) {
      AdmittanceParams a = spec_.admittance;
      a.Ja = Ja;
      loop_->setAdmittance(a);
    }
  }
  double growth(const Eigen::VectorXd& d) {
    ++*counter_;
    double v[3];
    env_.pilot(d, v);
    if (loop_) {
      loop_->setPilot(v[1], v[2]);
      return loop_->spectralRadius(v[0] / spec_.plant.Jy, 0.0) - 1.0;
    }
    return continuousGrowth(spec_, Ja_, v[0], v[1], v[2]);
  }
  bool unstable(const Eigen::VectorXd& d) {
    const double g = growth(d);
    return !(g < 0.0);  // NaN counts as unstable
  }

 private:
  const YokeLoopSpec& spec_;
  const Envelope& env_;
  int* counter_;
  std::unique_ptr<DiscreteYokeLoop> loop_;
  double Ja_ = -1.0;
};

// The full check at one Ja: center stable and no crossing within the unit box (ray search). Returns the
// destabilizing point found, if any.
bool boxUnstable(LoopEvaluator& ev, const Envelope& env, const JaLimitOptions& o, double Ja, Eigen::VectorXd* where) {
  ev.setJa(Ja);
  const int n = env.dims();
  if (n == 0) {
    *where = Eigen::VectorXd();
    return ev.unstable(*where);
  }
  BoxSearchOptions bo;
  bo.r_max = 1.0;
  bo.stop_below = 1.0;
  bo.directions_per_side = o.directions_per_side;
  bo.scan_step = 0.02;
  bo.tol = 1e-3;
  bo.refine_candidates = 0;
  const BoxMarginResult b = boxStabilityMargin([&](const Eigen::VectorXd& d) { return ev.growth(d); }, n, bo);
  if (!b.nominal_stable) {
    *where = Eigen::VectorXd::Zero(n);
    return true;
  }
  if (std::isfinite(b.margin)) {
    *where = b.worst;
    return true;
  }
  return false;
}

// Local pattern search (coordinate steps, halved on failure) for the most unstable pilot at the current Ja,
// starting from d: moves a witness from the edge of the unstable set toward the pilot that needs the largest Ja.
Eigen::VectorXd climb(LoopEvaluator& ev, Eigen::VectorXd d, double h0) {
  double g = ev.growth(d);
  for (double h = h0; h > 2e-3;) {
    bool improved = false;
    for (int i = 0; i < d.size() && !improved; ++i)
      for (double step : {h, -h}) {
        Eigen::VectorXd e = d;
        e(i) = std::max(-1.0, std::min(1.0, e(i) + step));
        if (e(i) == d(i)) continue;
        const double ge = ev.growth(e);
        if (ge > g) {
          d = e;
          g = ge;
          improved = true;
          break;
        }
      }
    if (!improved) h *= 0.5;
  }
  return d;
}

}  // namespace

double pilotGrowth(const YokeLoopSpec& spec, LoopDomain domain, double Ja, double Jp, double Kp, double Dp) {
  if (domain == LoopDomain::kContinuous) return continuousGrowth(spec, Ja, Jp, Kp, Dp);
  YokeLoopSpec s = spec;
  s.admittance.Ja = Ja;
  s.pilot_Kp = Kp;
  s.pilot_Dp = Dp;
  DiscreteYokeLoop loop(s);
  return loop.spectralRadius(Jp / s.plant.Jy, 0.0) - 1.0;
}

// Ja_min = max over pilots p of Ja*(p), the smallest stable Ja at that pilot. Bisecting Ja with a full box
// search at every step costs ~15 searches; instead the bisection runs on a finite witness set W (a grid, then
// the points the searches find), which is cheap, and one box search checks its answer: if the box is robustly
// stable there, max over W is max over the envelope (to the search's resolution); otherwise the destabilizing
// point joins W and the bisection is replayed. The replay uses the same geometric bisection lattice on
// [Ja_lo, Ja_hi] each time, so every answer is a bisection end point of the full-envelope problem.
JaLimitResult jaLimit(const YokeLoopSpec& spec, const PilotEnvelopeBox& box, const JaLimitOptions& o_in) {
  validate(spec);
  // With yoke compensation Ja is the felt inertia and the loop needs Ja > compensation_Jy (internal Ja > 0).
  JaLimitOptions o = o_in;
  if (spec.compensation_Jy > 0) {
    o.Ja_lo = std::max(o.Ja_lo, spec.compensation_Jy * (1.0 + 1e-3));
    o.Ja_hi = std::max(o.Ja_hi, 2.0 * o.Ja_lo);
  }
  if (!(std::isfinite(box.Jp_max) && box.Jp_max >= 0)) bad("envelope.Jp_max", box.Jp_max, "a finite number >= 0 [kg.m^2]");
  if (!(std::isfinite(box.Kp_max) && box.Kp_max >= 0)) bad("envelope.Kp_max", box.Kp_max, "a finite number >= 0 [N.m/rad]");
  if (!(std::isfinite(box.Dp_min) && box.Dp_min >= 0)) bad("envelope.Dp_min", box.Dp_min, "a finite number >= 0 [N.m.s/rad]");
  if (!(std::isfinite(box.Dp_max) && box.Dp_max >= box.Dp_min))
    bad("envelope.Dp_max", box.Dp_max, "a finite number >= Dp_min [N.m.s/rad]");
  if (!(o.Ja_lo > 0 && o.Ja_hi > o.Ja_lo)) bad("Ja_lo", o.Ja_lo, "> 0 and < Ja_hi [kg.m^2]");
  if (!(o.rel_tol > 0)) bad("rel_tol", o.rel_tol, "> 0 [-]");
  if (o.grid_points_per_axis < 2) bad("grid_points_per_axis", o.grid_points_per_axis, ">= 2 [-]");

  const Envelope env(box);
  const int n = env.dims();
  JaLimitResult res;
  LoopEvaluator ev(spec, o.domain, env, &res.evaluations);
  auto report = [&](const Eigen::VectorXd& d) {
    double v[3];
    env.pilot(d, v);
    res.worst_Jp = v[0];
    res.worst_Kp = v[1];
    res.worst_Dp = v[2];
  };

  // Witnesses: center first (the box search's own nominal point), then a grid including the vertices.
  std::vector<Eigen::VectorXd> W;
  W.push_back(Eigen::VectorXd::Zero(n));
  const int N = o.grid_points_per_axis;
  int cells = 1;
  for (int i = 0; i < n; ++i) cells *= N;
  for (int c = 0; c < cells && n > 0; ++c) {
    Eigen::VectorXd d(n);
    for (int i = 0, r = c; i < n; ++i, r /= N) d(i) = -1.0 + 2.0 * (r % N) / (N - 1);
    if (d.cwiseAbs().maxCoeff() > 0) W.push_back(d);
  }

  // Is some witness unstable at Ja? The last one found unstable is tried first (it usually is again).
  int last = 0;
  auto witnessUnstable = [&](double Ja) {
    ev.setJa(Ja);
    const int m = static_cast<int>(W.size());
    for (int k = 0; k < m; ++k) {
      const int i = (last + k) % m;
      if (ev.unstable(W[i])) {
        last = i;
        return true;
      }
    }
    return false;
  };

  Eigen::VectorXd where;
  if (witnessUnstable(o.Ja_hi)) {
    // Unstable at the top: report what the box search reports there (the center when it is unstable).
    if (boxUnstable(ev, env, o, o.Ja_hi, &where))
      report(where);
    else
      report(W[last]);
    res.Ja_min = o.Ja_hi;
    return res;
  }
  // Largest Ja at which a box search (or a climb) found an unstable pilot, and that pilot: everything up to it
  // counts as unstable in the bisection, so each failed check raises the answer even where stability is not
  // monotone in Ja.
  double floor_Ja = 0.0;
  int floor_w = -1;
  auto unstableAt = [&](double Ja) {
    if (Ja <= floor_Ja) return floor_w;
    return witnessUnstable(Ja) ? last : -1;
  };
  auto addWitness = [&](const Eigen::VectorXd& d, double Ja) {
    W.push_back(d);
    last = static_cast<int>(W.size()) - 1;
    if (Ja > floor_Ja) {
      floor_Ja = Ja;
      floor_w = last;
    }
  };
  for (;;) {
    // Bisection on the witnesses (stability assumed monotone in Ja): lo unstable for some witness, hi stable.
    double lo = o.Ja_lo, hi = o.Ja_hi;
    int worst = unstableAt(o.Ja_lo);
    if (worst >= 0) {
      while (hi / lo - 1.0 > o.rel_tol) {
        const double mid = std::sqrt(lo * hi);
        const int w = unstableAt(mid);
        if (w >= 0) {
          lo = mid;
          worst = w;
        } else {
          hi = mid;
        }
      }
    } else {
      hi = o.Ja_lo;
    }
    // Sharpen: climb from the worst witness toward the most unstable pilot at hi; if that pilot is unstable
    // there it is a better witness and the bisection is replayed.
    if (worst >= 0 && n > 0) {
      ev.setJa(hi);
      const Eigen::VectorXd top = climb(ev, W[worst], 1.0 / (N - 1));
      if (ev.unstable(top)) {
        addWitness(top, hi);
        continue;
      }
    }
    // Full checks of the envelope: at the candidate, then (small envelopes) on a ladder above it.
    std::vector<double> checks{hi};
    if (n <= o.ladder_max_params && hi < o.Ja_hi) {
      // Rungs close above the answer first (bands found there were narrow), then ever wider.
      for (double step = 8.0 * o.rel_tol; hi * (1.0 + step) < o.Ja_hi; step *= 4.0) checks.push_back(hi * (1.0 + step));
      checks.push_back(o.Ja_hi);
    }
    double failed = 0.0;
    for (double Ja : checks)
      if (boxUnstable(ev, env, o, Ja, &where)) {
        failed = Ja;
        break;
      }
    if (failed == 0.0) {
      res.Ja_min = hi;
      if (worst < 0) return res;  // stable down to Ja_lo: found stays false
      res.found = true;
      report(W[worst]);
      return res;
    }
    if (failed >= o.Ja_hi) {  // unstable at the top after all (stability not monotone in Ja)
      report(where);
      res.Ja_min = o.Ja_hi;
      return res;
    }
    ev.setJa(failed);
    addWitness(n > 0 ? climb(ev, where, 0.5 / (N - 1)) : where, failed);
  }
}

}  // namespace active_yoke
