#include "active_yoke/core/feel/force_law.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace active_yoke {
namespace {
std::string complaint(const std::string& key, double v, const char* allowed) {
  std::ostringstream os;
  os << "force." << key << " = " << v << ": must be " << allowed;
  return os.str();
}
bool finiteAtLeast(double v, double lo) { return std::isfinite(v) && v >= lo; }
bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

ForceLawParams linearForceLaw(double Da, double Ka) {
  ForceLawParams p;
  p.gradient = linearGradient(Ka);
  p.damping = Da;
  return p;
}

std::optional<std::string> checkForceLaw(const ForceLawParams& p) {
  if (!finiteAtLeast(p.breakout.force_positive, 0.0))
    return complaint("breakout.force_positive", p.breakout.force_positive, "a finite number >= 0 [N.m]");
  if (!finiteAtLeast(p.breakout.force_negative, 0.0))
    return complaint("breakout.force_negative", p.breakout.force_negative, "a finite number >= 0 [N.m]");
  if (!finitePositive(p.breakout.width))
    return complaint("breakout.width", p.breakout.width, "a finite number > 0 [rad]");
  if (auto why = checkGradient(p.gradient)) return why;
  if (!finiteAtLeast(p.damping, 0.0)) return complaint("damping", p.damping, "a finite number >= 0 [N.m.s/rad]");
  if (!finiteAtLeast(p.friction.force, 0.0))
    return complaint("friction.force", p.friction.force, "a finite number >= 0 [N.m]");
  if (!finitePositive(p.friction.velocity))
    return complaint("friction.velocity", p.friction.velocity, "a finite number > 0 [rad/s]");
  const SoftStops& s = p.soft_stops;
  if (!std::isfinite(s.start_positive))
    return complaint("soft_stops.start_positive", s.start_positive, "a finite number [rad]");
  if (!(std::isfinite(s.start_negative) && s.start_negative < s.start_positive))
    return complaint("soft_stops.start_negative", s.start_negative, "a finite number < soft_stops.start_positive [rad]");
  if (!finiteAtLeast(s.stiffness, 0.0))
    return complaint("soft_stops.stiffness", s.stiffness, "a finite number >= 0 [N.m/rad]");
  if (!finitePositive(s.width)) return complaint("soft_stops.width", s.width, "a finite number > 0 [rad]");
  if (p.detent_count > kMaxDetents) {
    std::ostringstream os;
    os << "force.detents: " << p.detent_count << " detents: must be at most " << kMaxDetents;
    return os.str();
  }
  for (std::size_t i = 0; i < p.detent_count; ++i) {
    const Detent& d = p.detents[i];
    const std::string key = "detents[" + std::to_string(i) + "].";
    if (!std::isfinite(d.position)) return complaint(key + "position", d.position, "a finite number [rad]");
    if (!finiteAtLeast(d.force, 0.0)) return complaint(key + "force", d.force, "a finite number >= 0 [N.m]");
    if (!finitePositive(d.width)) return complaint(key + "width", d.width, "a finite number > 0 [rad]");
  }
  return std::nullopt;
}

AdmittanceForceValue evaluateForceLaw(const ForceLawParams& p, const FeelModulation& m, double theta, double omega) {
  const double x = theta - m.neutral;
  double fb = 0.0, kb = 0.0, fg = 0.0, kg = 0.0, ff = 0.0, df = 0.0, fs = 0.0, ks = 0.0;
  p.breakout.evaluate(x, &fb, &kb);
  evaluateGradient(p.gradient, x, &fg, &kg);
  p.friction.evaluate(omega, &ff, &df);
  p.soft_stops.evaluate(theta, &fs, &ks);
  AdmittanceForceValue v;
  const double D = m.damping_scale * p.damping + m.servo_damping;
  v.force = m.gradient_scale * (fb + fg) + D * omega + ff + fs + m.servo_stiffness * x - m.cue_torque;
  v.stiffness = m.gradient_scale * (kb + kg) + ks + m.servo_stiffness;
  v.damping = D + df;
  for (std::size_t i = 0; i < p.detent_count; ++i) {
    double fd = 0.0, kd = 0.0;
    p.detents[i].evaluate(theta, &fd, &kd);
    v.force += fd;
    v.stiffness += kd;
  }
  return v;
}

ForceLawRange forceLawRange(const ForceLawParams& p, double scale_lo, double scale_hi, double dscale_lo,
                            double dscale_hi, double servo_stiffness_max, double servo_damping_max) {
  ForceLawRange r;
  const double breakout_k = std::max(p.breakout.force_positive, p.breakout.force_negative) / p.breakout.width;
  double detent_k = 0.0;
  for (std::size_t i = 0; i < p.detent_count; ++i) detent_k += p.detents[i].maxStiffness();
  // Smallest: the flattest segment at the lowest scale, the breakout's tail (0), a detent's outer half (-A pi/w).
  r.stiffness_min = scale_lo * minGradientSlope(p.gradient) - detent_k;
  // Largest: the steepest segment with the breakout centre at the highest scale, a fully engaged stop, every
  // detent's centre and the autopilot's servo spring on top (a bound: they need not coincide).
  r.stiffness_max = scale_hi * (maxGradientSlope(p.gradient) + breakout_k) + p.soft_stops.stiffness + detent_k +
                    servo_stiffness_max;
  r.damping_min = dscale_lo * p.damping;
  r.damping_max = dscale_hi * p.damping + p.friction.maxDamping() + servo_damping_max;
  return r;
}

}  // namespace active_yoke
