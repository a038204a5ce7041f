#include "active_yoke/core/robust/feel_profile_check.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

namespace active_yoke {

std::string FeelSafetyReport::summary() const {
  if (safe) return "safe";
  std::string s;
  for (const std::string& r : reasons) s += (s.empty() ? "" : "; ") + r;
  return s;
}

double cueRateGain(double Ja, const ForceLawRange& r, double f_hz) {
  const double w = 2.0 * M_PI * f_hz;
  double g = 0.0;
  for (double D : {r.damping_min, r.damping_max})
    for (double K : {std::max(0.0, r.stiffness_min), r.stiffness_max}) {
      const std::complex<double> s(0.0, w);
      g = std::max(g, std::abs(s / (Ja * s * s + D * s + K)));
    }
  // The resonance may lie between the corners: also at the stiffness that puts it at f.
  const double K_res = Ja * w * w;
  if (K_res > std::max(0.0, r.stiffness_min) && K_res < r.stiffness_max)
    g = std::max(g, 1.0 / std::max(r.damping_min, 1e-9));
  return g;
}

FeelSafetyReport checkFeelProfileSafety(const FeelProfile& p, const SafeImpedanceCheck& impedance,
                                        const AdmittanceLimits& limits, const OscillationDetectorConfig& detector,
                                        const FeelSafetyOptions& o) {
  FeelSafetyReport rep;
  std::ostringstream os;
  const QScales lo = scheduleMin(p.schedule), hi = scheduleMax(p.schedule);
  rep.range = forceLawRange(p.force, lo.gradient, hi.gradient, lo.damping, hi.damping, p.autopilot.servo_stiffness,
                            p.autopilot.servo_damping);
  const ForceLawRange& r = rep.range;
  const double Ja = p.inertia;

  if (Ja < limits.Ja_min || Ja > limits.Ja_max) {
    os.str("");
    os << "inertia = " << Ja << " kg.m^2 is outside admittance_limits [" << limits.Ja_min << ", " << limits.Ja_max
       << "] kg.m^2; nearest allowed value " << std::min(std::max(Ja, limits.Ja_min), limits.Ja_max) << " kg.m^2";
    rep.reasons.push_back(os.str());
  }
  // A negative local stiffness (a detent's outer half) beyond the gradient's: a statically unstable spot.
  if (r.stiffness_min < 0.0) {
    double detent_k = 0.0;
    for (std::size_t i = 0; i < p.force.detent_count; ++i) detent_k += p.force.detents[i].maxStiffness();
    const double hold = lo.gradient * minGradientSlope(p.force.gradient);
    os.str("");
    os << "the detents' negative stiffness (down to " << -detent_k << " N.m/rad) exceeds the weakest gradient "
       << hold << " N.m/rad (local stiffness down to " << r.stiffness_min
       << " N.m/rad): the yoke would run away inside a detent; nearest safe value: total detent force x pi / width <= "
       << hold << " N.m/rad";
    if (p.force.detent_count > 0)
      os << " (e.g. force.detents[0].force <= " << hold * p.force.detents[0].width / M_PI / p.force.detent_count
         << " N.m)";
    rep.reasons.push_back(os.str());
  }
  // The linear analysis at every (D, K) of a grid over the range.
  const int n = std::max(2, o.grid);
  double worst = 0.0, worst_D = 0.0, worst_K = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double D = r.damping_min + (r.damping_max - r.damping_min) * i / (n - 1);
      const double K = std::max(1e-3, std::max(0.0, r.stiffness_min) +
                                          (r.stiffness_max - std::max(0.0, r.stiffness_min)) * j / (n - 1));
      const double ja = impedance.smallestSafeJa(D, K);
      if (ja > worst) {
        worst = ja;
        worst_D = D;
        worst_K = K;
      }
    }
  rep.smallest_safe_inertia = worst;
  if (!(Ja >= worst)) {
    os.str("");
    os << "inertia = " << Ja << " kg.m^2 is below the smallest safe Ja = " << worst
       << " kg.m^2 over the force law's range (local stiffness " << r.stiffness_min << ".." << r.stiffness_max
       << " N.m/rad, damping " << r.damping_min << ".." << r.damping_max << " N.m.s/rad; worst at Da = " << worst_D
       << " N.m.s/rad, Ka = " << worst_K << " N.m/rad); nearest safe value: inertia >= " << worst << " kg.m^2";
    if (!std::isfinite(worst)) os << " (none: lower the stiffest part, e.g. breakout force / width or soft_stops.stiffness)";
    rep.reasons.push_back(os.str());
  }
  // Cues against the detector.
  rep.cue_rate_limit = o.cue_fraction * detector.rms_threshold;
  auto cue = [&](const char* key, bool enabled, double f, double bw, double rms_torque, double* out) {
    if (!enabled || rms_torque <= 0.0) return;
    double g = cueRateGain(Ja, r, f);
    if (bw > 0.0) g = std::max({g, cueRateGain(Ja, r, std::max(0.1, f - bw / 2)), cueRateGain(Ja, r, f + bw / 2)});
    *out = rms_torque * g;
    if (*out > rep.cue_rate_limit) {
      std::ostringstream m;
      m << key << " at " << f << " Hz gives a yoke-rate RMS of " << *out << " rad/s, above " << o.cue_fraction
        << " x the oscillation detector's threshold (" << detector.rms_threshold
        << " rad/s): it could be mistaken for an instability or mask one; nearest safe value: " << key
        << (bw > 0.0 ? ".rms <= " : ".amplitude <= ") << (bw > 0.0 ? 1.0 : std::sqrt(2.0)) * rep.cue_rate_limit / g
        << " N.m";
      rep.reasons.push_back(m.str());
    }
  };
  cue("shaker", p.shaker.enabled, p.shaker.frequency_hz, 0.0, p.shaker.amplitude / std::sqrt(2.0), &rep.shaker_rate_rms);
  cue("buffet", p.buffet.enabled, p.buffet.center_hz, p.buffet.bandwidth_hz, p.buffet.rms, &rep.buffet_rate_rms);
  cue("ground_roll", p.ground_roll.enabled, p.ground_roll.center_hz, p.ground_roll.bandwidth_hz, p.ground_roll.rms,
      &rep.ground_roll_rate_rms);
  rep.safe = rep.reasons.empty();
  return rep;
}

}  // namespace active_yoke
