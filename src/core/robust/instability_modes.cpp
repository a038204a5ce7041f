#include "active_yoke/core/robust/instability_modes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "active_yoke/core/robust/eigen_balance.h"

namespace active_yoke {
namespace {

void checkRange(const char* name, double lo, double hi, bool positive_lo, const char* unit) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi && (positive_lo ? lo > 0.0 : lo >= 0.0))) {
    std::ostringstream os;
    os << "ClenchEnvelope." << name << " = [" << lo << ", " << hi << "]: must be finite with "
       << (positive_lo ? "0 < lo" : "0 <= lo") << " <= hi [" << unit << "]";
    throw std::invalid_argument(os.str());
  }
}

std::vector<double> grid(double lo, double hi, int n, bool log) {
  if (lo == hi) return {lo};
  std::vector<double> g(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (n - 1);
    g[static_cast<std::size_t>(i)] = log ? lo * std::pow(hi / lo, u) : lo + (hi - lo) * u;
  }
  return g;
}

}  // namespace

ClenchModes clenchModes(const YokeLoopSpec& spec, const ClenchEnvelope& e) {
  checkRange("Ja", e.Ja_lo, e.Ja_hi, true, "kg.m^2");
  checkRange("Kp", e.Kp_lo, e.Kp_hi, true, "N.m/rad");
  checkRange("Jp", e.Jp_lo, e.Jp_hi, false, "kg.m^2");
  checkRange("Dp", e.Dp_lo, e.Dp_hi, false, "N.m.s/rad");
  if (e.points < 2 || e.points > 100) {
    throw std::invalid_argument("ClenchEnvelope.points = " + std::to_string(e.points) + ": must be in [2, 100] [-]");
  }
  validate(spec);
  DiscreteYokeLoop loop(spec);
  const double T = spec.sample_time, Jy = spec.plant.Jy;
  ClenchModes r;
  for (double Ja : grid(e.Ja_lo, e.Ja_hi, e.points, true)) {
    AdmittanceParams a = spec.admittance;
    a.Ja = Ja;
    loop.setAdmittance(a);
    for (double Kp : grid(e.Kp_lo, e.Kp_hi, e.points, true)) {
      for (double Dp : grid(e.Dp_lo, e.Dp_hi, e.points, false)) {
        loop.setPilot(Kp, Dp);
        for (double Jp : grid(e.Jp_lo, e.Jp_hi, e.points, false)) {
          ++r.pilots;
          // The hand's inertia adds to the yoke's: Jy + Jp = Jy (1 + dJp).
          const Eigen::VectorXcd ev = balancedEigenvalues(loop.transition(Jp / Jy, 0.0));
          bool unstable = false;
          for (Eigen::Index i = 0; i < ev.size(); ++i) {
            const double modulus = std::abs(ev(i));
            if (!(modulus > 1.0)) continue;
            unstable = true;
            // A real eigenvalue (and each pair counted once: the upper half plane) - Eigen returns exact
            // conjugates, so a pair's imaginary parts are opposite and a real one's is 0.
            if (ev(i).imag() == 0.0) {
              ++r.non_oscillatory;
              continue;
            }
            if (ev(i).imag() < 0.0) continue;
            UnstableMode m;
            m.hz = std::abs(std::arg(ev(i))) / (2.0 * M_PI * T);
            m.growth = std::log(modulus) / T;
            m.Ja = Ja;
            m.Jp = Jp;
            m.Kp = Kp;
            m.Dp = Dp;
            if (!r.any_oscillatory || m.hz < r.lowest.hz) r.lowest = m;
            if (!r.any_oscillatory || m.hz > r.highest.hz) r.highest = m;
            if (!r.any_oscillatory || m.growth > r.fastest.growth) r.fastest = m;
            r.any_oscillatory = true;
            r.modes.push_back(m);
          }
          if (unstable) ++r.unstable_pilots;
        }
      }
    }
  }
  return r;
}

}  // namespace active_yoke
