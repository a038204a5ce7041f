// What a user may request of the impedance, on top of what is physical (checkAdmittance(p)).
#pragma once

#include <optional>
#include <string>

#include "active_yoke/core/control/admittance_model.h"

namespace active_yoke {

// Bounds on the impedance a user may request (live or at start-up).
struct AdmittanceLimits {
  double Ja_min = 0.02, Ja_max = 10.0;  // [kg.m^2]
  double Da_min = 0.0, Da_max = 50.0;   // [N.m.s/rad]
  double Ka_min = 0.0, Ka_max = 200.0;  // [N.m/rad]
};
// Why `p` is refused (non-physical or outside `limits`), naming the parameter, value and range.
std::optional<std::string> checkAdmittance(const AdmittanceParams& p, const AdmittanceLimits& limits);

}  // namespace active_yoke
