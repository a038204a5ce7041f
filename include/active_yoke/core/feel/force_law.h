// The force law F(theta, omega, t) of one feel profile: what the pilot pushes against, rendered by the
// admittance in place of Da omega + Ka theta (control/admittance_force.h):
//   F = s_g (breakout(x) + gradient(x)) + s_d D omega + friction(omega) + soft stops(theta) + detents(theta)
//       + K_ap (theta - neutral) - cue(t),     x = theta - neutral,
// s_g, s_d the q-schedule's scales, neutral the trim (or autopilot) position, K_ap the autopilot's extra servo
// stiffness. What varies in time (neutral, scales, cue) comes in a FeelModulation, updated once per cycle.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "active_yoke/core/control/admittance_force.h"
#include "active_yoke/core/feel/breakout.h"
#include "active_yoke/core/feel/detent.h"
#include "active_yoke/core/feel/force_gradient.h"
#include "active_yoke/core/feel/friction.h"
#include "active_yoke/core/feel/soft_stop.h"

namespace active_yoke {

constexpr std::size_t kMaxDetents = 4;

struct ForceLawParams {
  Breakout breakout;
  ForceGradientSpec gradient = linearGradient(1.0);
  double damping = 0.44;  // viscous damping D [N.m.s/rad], >= 0
  CoulombFriction friction;
  SoftStops soft_stops;
  std::array<Detent, kMaxDetents> detents{};
  std::size_t detent_count = 0;
};

// The paper's linear feel (F = Da omega + Ka theta) as a force law.
ForceLawParams linearForceLaw(double Da, double Ka);

// Why the parameters are unusable, naming the key (force.<...>), the value and the allowed range.
std::optional<std::string> checkForceLaw(const ForceLawParams& p);

struct FeelModulation {
  double neutral = 0.0;           // [rad]
  double gradient_scale = 1.0;    // [-]
  double damping_scale = 1.0;     // [-]
  double servo_stiffness = 0.0;   // autopilot's extra spring toward the neutral [N.m/rad]
  double servo_damping = 0.0;     // and damper [N.m.s/rad]
  double cue_torque = 0.0;        // vibration cues, acting on the yoke [N.m]
};

// Force, local stiffness and damping at (theta, omega) under the modulation. Allocation-free.
AdmittanceForceValue evaluateForceLaw(const ForceLawParams& p, const FeelModulation& m, double theta, double omega);

// The range of local stiffness dF/dtheta and damping dF/domega the law can present at gradient scales in
// [scale_lo, scale_hi] and damping scales in [dscale_lo, dscale_hi] (for the safety check).
struct ForceLawRange {
  double stiffness_min = 0.0, stiffness_max = 0.0;  // [N.m/rad]
  double damping_min = 0.0, damping_max = 0.0;      // [N.m.s/rad]
};
ForceLawRange forceLawRange(const ForceLawParams& p, double scale_lo, double scale_hi, double dscale_lo,
                            double dscale_hi, double servo_stiffness_max, double servo_damping_max);

}  // namespace active_yoke
