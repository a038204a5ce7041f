// The two-mass spring model of the yoke, eq. (1) of the paper, optionally with the pilot's bio-impedance.
#pragma once

#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

// Defaults: identified values of sec. 2.
struct YokePlantParams {
  double k = 800.0;         // torque-sensor stiffness [N.m/rad]
  double f = 2.5;           // friction/damping between motor and yoke [N.m.s/rad]
  double Jm = 0.16;         // motor inertia seen at the gear output, Jm_i n^2 [kg.m^2]
  double Jy = 0.03;         // yoke inertia [kg.m^2]
  double gear_ratio = 100;  // n [-]
};

// Pilot arm attached to the yoke (sec. 3.3): Z_p = K_p/s + D_p + J_p s.
struct PilotImpedance {
  double Jp = 0.0;  // [kg.m^2]
  double Dp = 0.0;  // [N.m.s/rad]
  double Kp = 0.0;  // [N.m/rad], to the pilot's rest position theta = 0
};

// Indices into the plant's vectors.
namespace plant_index {
constexpr int kThetaY = 0, kThetaM = 1, kOmegaY = 2, kOmegaM = 3;  // states
constexpr int kPilotTorque = 0, kMotorTorque = 1;                  // inputs (C_p, C_m)
constexpr int kOutThetaY = 0, kOutThetaM = 1, kOutTorque = 2;      // outputs (theta_y, theta_m, C_mes)
}  // namespace plant_index

// Continuous model: states (theta_y, theta_m, omega_y, omega_m), inputs (C_p, C_m), outputs
// (theta_y, theta_m, C_mes = k (theta_y - theta_m)). With a pilot the yoke row becomes
// (Jy + Jp) theta_y'' = k (theta_m - theta_y) + f (omega_m - omega_y) - Dp omega_y - Kp theta_y + C_p.
StateSpace yokePlantModel(const YokePlantParams& plant, const PilotImpedance& pilot = {});

// Natural frequency of the free two-mass spring, sqrt(k (1/Jy + 1/Jm)) [rad/s].
double freeResonance(const YokePlantParams& plant);

// Throws std::invalid_argument naming the field, the value and the allowed range when a parameter is
// non-finite or non-physical (k, Jm, Jy, gear_ratio > 0; f >= 0; Jp, Dp, Kp >= 0).
void validate(const YokePlantParams& plant);
void validate(const PilotImpedance& pilot);

}  // namespace active_yoke
