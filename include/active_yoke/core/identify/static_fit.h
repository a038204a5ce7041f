// The static terms from a slow triangle ramp of the commanded torque on the blocked yoke (issue 19): at
// quasi-standstill the motor's balance Jm theta_m'' = k (theta_y - theta_m) + f (w_y - w_m) + gain u - Fc sgn(w_m)
// reduces to what the torque sensor reads,
//     C_mes = -gain u + Fc sgn(w_m) + f w_m + offset,
// so a linear regression of C_mes - f w_m on (u, sgn(w_m), 1) gives the torque-constant ratio gain =
// kt_true / kt_configured, the Coulomb friction Fc and the sensor offset. sgn(w_m) is the ramp's direction
// (w_m = gain u' / k while ramping); samples within `settle_time` of a reversal (the motor's transient and the
// stick) are left out; f w_m uses the viscous f from the dynamic fit and w_m from the theta_m slope.
#pragma once

#include <array>
#include <vector>

namespace active_yoke {

struct StaticFitInput {
  std::vector<double> u;        // commanded torque, as sent (the ramp) [N.m]
  std::vector<double> c_mes;    // torque sensor [N.m]
  std::vector<double> theta_m;  // motor angle at the gear output [rad]
  double rate_hz = 1000.0;      // [Hz]
  int delay = 1;                // command delay: u[k] acts from sample k + delay [samples]
  double f = 0.0;               // viscous damping from the dynamic fit [N.m.s/rad]
  double f_std = 0.0;           // its standard deviation, carried into Fc's interval [N.m.s/rad]
  double settle_time = 0.3;     // dropped after each ramp reversal [s]
  int batches = 1;              // ramp cycles (equal lengths): >= 2 gives intervals from their scatter [-]
};

struct StaticFit {
  double gain = 0.0;            // kt_true / kt_configured [-]
  double coulomb = 0.0;         // Fc [N.m]
  double offset = 0.0;          // torque-sensor offset [N.m]
  std::array<double, 3> std_dev{};                 // gain, coulomb, offset
  std::array<std::array<double, 2>, 3> interval95{};  // Student's t over the cycles when batches >= 2
  double residual_rms = 0.0;    // [N.m]
  int samples_used = 0;
};

// Throws std::invalid_argument when lengths differ, fewer than 10 samples remain, or the ramp has only one
// direction (Fc and the offset are then indistinguishable).
StaticFit fitStaticTerms(const StaticFitInput& in);

}  // namespace active_yoke
