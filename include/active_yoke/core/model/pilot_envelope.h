// The set of pilots (arm inertia, stiffness, damping) the loop must stay stable with.
#pragma once

namespace active_yoke {

// Pilot envelope used by the safe-impedance check .
struct PilotEnvelope {
  double Jp_max = 0.06;       // [kg.m^2]
  double Kp_max = 0.0;        // [N.m/rad]
  double Dp_min = 0.0, Dp_max = 0.0;  // [N.m.s/rad]
  double margin_factor = 1.2;  // required robust margin safety factor [-], >= 1
};

}  // namespace active_yoke
