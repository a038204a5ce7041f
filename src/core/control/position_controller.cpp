#include "active_yoke/core/control/position_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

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
