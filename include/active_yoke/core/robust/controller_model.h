// The inner controllers as LTI systems with the runtime's 3 inputs (theta_ref - theta_y, theta_m, C_mes) and
// output C_m, so that the analysis uses exactly the law the runtime runs.
#pragma once

#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/lti/state_space.h"
#include "active_yoke/core/control/state_space_controller.h"

namespace active_yoke {

// Either law, as chosen by configuration (mirrors ControllerConfig of config.h without pulling it in).
struct InnerControllerModel {
  enum class Type { kPd, kStateSpace };
  Type type = Type::kPd;
  PdGains pd;
  StateSpaceControllerSpec state_space;
};

// PD: A = -1/tau, B = [0, 1/tau, 0], C = [Kv/tau], D = [Kp, -Kv/tau, 0] (continuous).
StateSpace pdControllerContinuous(const PdGains& gains);

// Continuous model. A discrete state-space spec is mapped back by the inverse Tustin at its own period
// (the exact inverse of what the runtime does). input_scale/output_scale are folded in.
StateSpace controllerContinuous(const InnerControllerModel& c);
// Discrete model at loop period T [s], as the runtime runs it: Tustin (with the spec's prewarp) of the
// continuous law; a discrete spec must have sample_time == T.
StateSpace controllerDiscrete(const InnerControllerModel& c, double sample_time);

// Inverse Tustin s = (2/T)(z - 1)/(z + 1) of a discrete system (throws if A_d has an eigenvalue at -1).
StateSpace inverseTustin(const StateSpace& discrete);

}  // namespace active_yoke
