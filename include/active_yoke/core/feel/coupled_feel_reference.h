// What the pilot feels through the coupling in a quasi-static sweep (the static test's reference with the
// coupling on; docs/force_feel.md, "With the coupling on"). The pilot's yoke is moved slowly (theta'' -> 0), the
// copilot's hands are off (Cp2 = 0). With yoke compensation each admittance renders its own profile,
// Ja_i theta_i'' = Cp_i + tau_i - F_i(theta_i, omega_i) (the sensor reads Cp_i - Jy theta_i'', the compensation
// adds Jy theta_i'' back), tau_i the coupling torque of core/coupling (coupling_law.h). At rest:
//  - spring, tau1 = Kc (theta2 - theta1) + Dc (omega2 - omega1) = -tau2: the copilot's yoke sits where its own
//    force law balances the spring, F2(theta2) = Kc (theta1 - theta2), and the pilot holds
//    Cp1 = F1(theta1) + Kc (theta1 - theta2) = F1(theta1) + F2(theta2): his own feel plus the copilot's in series
//    with the spring, dCp1/dtheta1 = k1 + k2 Kc / (k2 + Kc) (k the local stiffnesses). The linear feel K:
//    K (K + 2 Kc) / (K + Kc), from K (Kc -> 0, independent) to 2 K (Kc -> inf, two feel units linked).
//  - priority, the pilot the master: tau1 = 0, his own profile (the independent reference).
//  - priority, the copilot the master (the pilot follows): tau1 = clamp(Kf (theta2 - theta1), +-tau_max) with the
//    master's yoke at its own rest, F2(theta2) = 0 (tau2 = 0, hands off): Cp1 = F1(theta1) +
//    clamp(Kf (theta1 - theta2), +-tau_max), until the pilot takes over (core/coupling: |C1| above the takeover
//    threshold for the takeover time): then he is the master and feels his own profile.
//  - rigid: the profile's own force law (the pair is one feel system); statics as independent.
// The damping terms vanish at rest. The friction of a yoke moving in `direction` (+1, -1) is at its Coulomb level
// (as the single-yoke reference's staticForce); direction 0: no friction (the law at omega = 0). Offline code (the
// reference of a report), not for the loop.
#pragma once

#include "active_yoke/core/feel/feel_profile.h"

namespace active_yoke {

struct CoupledStaticForce {
  double force = 0.0;           // the pilot's static force Cp1 [N.m]
  double stiffness = 0.0;       // dCp1/dtheta1 [N.m/rad]
  double theta_copilot = 0.0;   // where the copilot's yoke is [rad]
};

// One yoke's static force F(theta) under the profile's schedule at q (neutral 0, no cue), friction at its
// Coulomb level in `direction` (0: none); and its local stiffness dF/dtheta.
double feelStaticForce(const FeelProfile& p, double q, double theta, double direction, double* stiffness = nullptr);

// Spring coupling Kc [N.m/rad] > 0: solves F2(theta2) + Kc (theta2 - theta1) = 0 for theta2 (bisection: the
// left side increases with theta2 wherever F2 does not fall faster than Kc; the safety check bounds a detent's
// negative stiffness by the weakest gradient). Throws std::invalid_argument for Kc <= 0 or a non-finite theta1.
CoupledStaticForce springCoupledStatic(const FeelProfile& pilot, const FeelProfile& copilot, double q, double Kc,
                                       double theta1, double direction);

// Priority coupling, the copilot the master: the pilot follows with stiffness Kf [N.m/rad] >= 0 bounded by
// tau_max [N.m] >= 0 toward the master's yoke at its own rest (F2(theta2) = 0, found by bisection).
CoupledStaticForce priorityFollowerStatic(const FeelProfile& pilot, const FeelProfile& master, double q, double Kf,
                                          double tau_max, double theta1, double direction);

}  // namespace active_yoke
