#include "active_yoke/core/robust/ja_limit.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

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
  return L.A(Jp / s.plant.Jy, 0.0).eigenvalues().real().maxCoeff();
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

JaLimitResult jaLimit(const YokeLoopSpec& spec, const PilotEnvelopeBox& env, const JaLimitOptions& o) {
  validate(spec);
  if (!(std::isfinite(env.Jp_max) && env.Jp_max >= 0)) bad("envelope.Jp_max", env.Jp_max, "a finite number >= 0 [kg.m^2]");
  if (!(std::isfinite(env.Kp_max) && env.Kp_max >= 0)) bad("envelope.Kp_max", env.Kp_max, "a finite number >= 0 [N.m/rad]");
  if (!(std::isfinite(env.Dp_min) && env.Dp_min >= 0)) bad("envelope.Dp_min", env.Dp_min, "a finite number >= 0 [N.m.s/rad]");
  if (!(std::isfinite(env.Dp_max) && env.Dp_max >= env.Dp_min))
    bad("envelope.Dp_max", env.Dp_max, "a finite number >= Dp_min [N.m.s/rad]");
  if (!(o.Ja_lo > 0 && o.Ja_hi > o.Ja_lo)) bad("Ja_lo", o.Ja_lo, "> 0 and < Ja_hi [kg.m^2]");
  if (!(o.rel_tol > 0)) bad("rel_tol", o.rel_tol, "> 0 [-]");

  // Envelope box in normalized coordinates: value = center + half * delta, only for non-degenerate ranges.
  struct Axis {
    int which;  // 0 Jp, 1 Kp, 2 Dp
    double center, half;
  };
  std::vector<Axis> axes;
  const double c[3] = {0.5 * env.Jp_max, 0.5 * env.Kp_max, 0.5 * (env.Dp_min + env.Dp_max)};
  const double h[3] = {0.5 * env.Jp_max, 0.5 * env.Kp_max, 0.5 * (env.Dp_max - env.Dp_min)};
  for (int i = 0; i < 3; ++i)
    if (h[i] > 0) axes.push_back({i, c[i], h[i]});

  JaLimitResult res;
  YokeLoopSpec s = spec;
  std::unique_ptr<DiscreteYokeLoop> dloop;
  if (o.domain == LoopDomain::kDiscrete) dloop = std::make_unique<DiscreteYokeLoop>(s);
  double Ja_now = spec.admittance.Ja;
  auto pilotAt = [&](const Eigen::VectorXd& d, double* v) {
    for (int i = 0; i < 3; ++i) v[i] = c[i];
    for (std::size_t i = 0; i < axes.size(); ++i) v[axes[i].which] = axes[i].center + axes[i].half * d(i);
  };
  auto growth = [&](const Eigen::VectorXd& d) {
    ++res.evaluations;
    double v[3];
    pilotAt(d, v);
    if (dloop) {
      dloop->setPilot(v[1], v[2]);
      return dloop->spectralRadius(v[0] / s.plant.Jy, 0.0) - 1.0;
    }
    return continuousGrowth(s, Ja_now, v[0], v[1], v[2]);
  };
  double worst[3] = {0, 0, 0};
  // Robustly stable over the envelope: center stable and no crossing within the unit box.
  auto robust = [&](double Ja) {
    Ja_now = Ja;
    AdmittanceParams a = spec.admittance;
    a.Ja = Ja;
    if (dloop) dloop->setAdmittance(a);
    if (axes.empty()) {
      double v[3];
      pilotAt(Eigen::VectorXd(), v);
      const bool ok = growth(Eigen::VectorXd()) < 0.0;
      if (!ok) std::copy(v, v + 3, worst);
      return ok;
    }
    BoxSearchOptions bo;
    bo.r_max = 1.0;
    bo.stop_below = 1.0;
    bo.directions_per_side = o.directions_per_side;
    bo.scan_step = 0.02;
    bo.tol = 1e-3;
    bo.refine_candidates = 0;
    const BoxMarginResult b = boxStabilityMargin(growth, static_cast<int>(axes.size()), bo);
    if (!b.nominal_stable) {
      pilotAt(Eigen::VectorXd::Zero(axes.size()), worst);
      return false;
    }
    if (std::isfinite(b.margin)) {
      pilotAt(b.worst, worst);
      return false;
    }
    return true;
  };
  if (!robust(o.Ja_hi)) {
    res.Ja_min = o.Ja_hi;
    res.worst_Jp = worst[0];
    res.worst_Kp = worst[1];
    res.worst_Dp = worst[2];
    return res;
  }
  if (robust(o.Ja_lo)) {
    res.Ja_min = o.Ja_lo;
    return res;
  }
  double found_worst[3] = {worst[0], worst[1], worst[2]};
  double lo = o.Ja_lo, hi = o.Ja_hi;  // lo unstable, hi stable (stability assumed monotone in Ja)
  while (hi / lo - 1.0 > o.rel_tol) {
    const double mid = std::sqrt(lo * hi);
    if (robust(mid)) {
      hi = mid;
    } else {
      lo = mid;
      std::copy(worst, worst + 3, found_worst);
    }
  }
  res.found = true;
  res.Ja_min = hi;
  res.worst_Jp = found_worst[0];
  res.worst_Kp = found_worst[1];
  res.worst_Dp = found_worst[2];
  return res;
}

}  // namespace active_yoke
