// The static force the pilot feels through the coupling (see coupled_feel_reference.h for the derivation).
#include "active_yoke/core/feel/coupled_feel_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_yoke/core/feel/force_law.h"
#include "active_yoke/core/feel/q_schedule.h"

namespace active_yoke {

namespace {

// The root of the increasing function g on [lo, hi] (widened until it brackets one), to 1e-13 rad.
template <class G>
double increasingRoot(const G& g, double lo, double hi) {
  for (int i = 0; i < 60 && g(lo) > 0.0; ++i) lo -= (hi - lo);
  for (int i = 0; i < 60 && g(hi) < 0.0; ++i) hi += (hi - lo);
  if (!(g(lo) <= 0.0 && g(hi) >= 0.0)) throw std::invalid_argument("coupled feel reference: no equilibrium found");
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double feelStaticForce(const FeelProfile& p, double q, double theta, double direction, double* stiffness) {
  FeelModulation m;
  const QScales s = scheduleAt(p.schedule, q);
  m.gradient_scale = s.gradient;
  m.damping_scale = s.damping;
  const AdmittanceForceValue v = evaluateForceLaw(p.force, m, theta, 0.0);
  if (stiffness) *stiffness = v.stiffness;
  const double dir = direction > 0.0 ? 1.0 : direction < 0.0 ? -1.0 : 0.0;
  return v.force + dir * p.force.friction.force;
}

CoupledStaticForce springCoupledStatic(const FeelProfile& pilot, const FeelProfile& copilot, double q, double Kc,
                                       double theta1, double direction) {
  if (!(std::isfinite(Kc) && Kc > 0.0))
    throw std::invalid_argument("springCoupledStatic: Kc = " + std::to_string(Kc) + ": must be > 0 [N.m/rad]");
  if (!std::isfinite(theta1)) throw std::invalid_argument("springCoupledStatic: theta1 must be finite [rad]");
  // Both yokes move the same way (dtheta2/dtheta1 = Kc / (k2 + Kc) > 0): the copilot's friction has the pilot's sign.
  const auto g = [&](double th2) { return feelStaticForce(copilot, q, th2, direction) + Kc * (th2 - theta1); };
  CoupledStaticForce r;
  r.theta_copilot = increasingRoot(g, std::min(0.0, theta1) - 0.1, std::max(0.0, theta1) + 0.1);
  double k1 = 0.0, k2 = 0.0;
  r.force = feelStaticForce(pilot, q, theta1, direction, &k1) + Kc * (theta1 - r.theta_copilot);
  feelStaticForce(copilot, q, r.theta_copilot, direction, &k2);
  r.stiffness = k1 + k2 * Kc / (k2 + Kc);
  return r;
}

CoupledStaticForce priorityFollowerStatic(const FeelProfile& pilot, const FeelProfile& master, double q, double Kf,
                                          double tau_max, double theta1, double direction) {
  if (!(std::isfinite(Kf) && Kf >= 0.0 && std::isfinite(tau_max) && tau_max >= 0.0))
    throw std::invalid_argument("priorityFollowerStatic: Kf = " + std::to_string(Kf) + " [N.m/rad], tau_max = " +
                                std::to_string(tau_max) + " [N.m]: must be >= 0");
  CoupledStaticForce r;
  // The master's yoke, hands off and uncoupled (tau2 = 0), rests where its own force law is zero.
  r.theta_copilot = increasingRoot([&](double th2) { return feelStaticForce(master, q, th2, 0.0); }, -0.1, 0.1);
  double k1 = 0.0;
  const double pull = Kf * (theta1 - r.theta_copilot);
  r.force = feelStaticForce(pilot, q, theta1, direction, &k1) + std::clamp(pull, -tau_max, tau_max);
  r.stiffness = k1 + (std::abs(pull) < tau_max ? Kf : 0.0);
  return r;
}

}  // namespace active_yoke
