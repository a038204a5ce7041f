// A /<yoke>/controller reconfigure request: the .cfg defaults with the impedance and smoothing time set.
#pragma once

#include "active_yoke/ControllerReconfigureConfig.h"

namespace active_yoke {
namespace rostest {

inline ControllerReconfigureConfig request(double Ja, double Da, double Ka, double smoothing) {
  ControllerReconfigureConfig c = ControllerReconfigureConfig::__getDefault__();
  c.Ja = Ja;
  c.Da = Da;
  c.Ka = Ka;
  c.smoothing_time = smoothing;
  return c;
}

}  // namespace rostest
}  // namespace active_yoke
