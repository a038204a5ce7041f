#include "active_yoke/core/control/position_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

double servoVelocityLag(const LowFrequencyGains& g) {
  const double e0 = g.k0[0], e1 = g.k1[0], m0 = g.k0[1], m1 = g.k1[1];
  if (!(std::isfinite(e0) && std::isfinite(e1) && std::isfinite(m0) && std::isfinite(m1)) || e0 == 0.0 ||
      e0 - m0 == 0.0) {
    std::ostringstream os;
    os << "servoVelocityLag: error gain K_e(0) = " << e0 << " N.m/rad and theta_m gain K_m(0) = " << m0
       << " N.m/rad: must be finite with K_e(0) != 0 and K_e(0) != K_m(0) (a static position servo)";
    throw std::invalid_argument(os.str());
  }
  return (e1 - m1) / (e0 - m0) - e1 / e0;
}


TorqueLimit::TorqueLimit(double limit_nm) : limit_(limit_nm) {
  if (!(std::isfinite(limit_nm) && limit_nm > 0.0)) {
    std::ostringstream os;
    os << "torque_limit = " << limit_nm << ": must be a finite number > 0 [N.m]";
    throw std::invalid_argument(os.str());
  }
}

double TorqueLimit::apply(double torque, bool* saturated) const {
  bool sat = false;
  double out = torque;
  if (std::isnan(torque)) {
    out = 0.0;  // no meaningful direction to clamp to: the safe command is no torque
    sat = true;
  } else if (torque > limit_) {
    out = limit_;
    sat = true;
  } else if (torque < -limit_) {
    out = -limit_;
    sat = true;
  }
  if (saturated) *saturated = sat;
  return out;
}

}  // namespace active_yoke
