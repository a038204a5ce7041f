// The frequencies at which the yoke loop goes unstable: what the monitor's instability detector must cover
// (docs/safety.md sec. 2). Two sources, as the paper has them:
//   - the clench: a stiff pilot (Kp of a clenched arm) on the yoke, with the arm inertia and damping of the
//     pilot envelope, at the low apparent inertias where the coupling is unstable (Fig. 7);
//   - the mu peak: the frequency at which the (dJp, dJa) uncertainty first destabilizes the loop (Figs. 9, 13,
//     14: margin.h's crossing frequency).
#pragma once

#include <vector>

#include "active_yoke/core/robust/yoke_loop.h"

namespace active_yoke {

// The pilots and impedances whose unstable modes are wanted. Each range is gridded (vertices included).
struct ClenchEnvelope {
  double Ja_lo = 0.05, Ja_hi = 0.2;    // apparent inertia of Yref [kg.m^2] (spec.admittance.Ja's kind), log grid
  double Kp_lo = 100.0, Kp_hi = 400.0; // clenched arm stiffness [N.m/rad] (Fig. 7: 100; sec. 3.3: up to 400), log grid
  double Jp_lo = 0.0, Jp_hi = 0.06;    // arm inertia [kg.m^2] (pilot_envelope.Jp_max)
  double Dp_lo = 0.0, Dp_hi = 10.0;    // arm damping [N.m.s/rad] (pilot_envelope.Dp_min, Dp_max)
  int points = 5;                      // grid points per range (>= 2; 1 when lo == hi) [-]
};

struct UnstableMode {
  double hz = 0.0;       // |arg z| / (2 pi T) [Hz]
  double growth = 0.0;   // ln|z| / T [1/s], > 0
  double Ja = 0.0, Jp = 0.0, Kp = 0.0, Dp = 0.0;  // where [SI]
};

struct ClenchModes {
  int pilots = 0;                  // grid points evaluated [-]
  int unstable_pilots = 0;         // of them, with at least one unstable mode [-]
  bool any_oscillatory = false;    // some unstable mode has a frequency (complex pair)
  UnstableMode lowest, highest;    // the unstable oscillatory modes of lowest and highest frequency
  UnstableMode fastest;            // the unstable oscillatory mode of largest growth rate
  int non_oscillatory = 0;         // unstable real modes (z > 1 or z < -1 on the real axis) [-]: no band covers them
  std::vector<UnstableMode> modes; // every unstable oscillatory mode found (one per eigenvalue pair and pilot)
};

// Every grid pilot's exact sampled loop (DiscreteYokeLoop: plant ZOH, controller and Yref as the runtime
// discretizes them, the command delay), Ja replacing spec.admittance.Ja (Da, Ka kept); its eigenvalues
// outside the unit circle are the unstable modes. Throws std::invalid_argument naming the field on a bad
// envelope.
ClenchModes clenchModes(const YokeLoopSpec& spec, const ClenchEnvelope& envelope);

}  // namespace active_yoke
