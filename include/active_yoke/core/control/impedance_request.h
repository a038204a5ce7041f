// Deciding whether a live impedance request (dynamic_reconfigure on <yoke>/controller) may reach the loop.
// Pure logic, no ROS: the node hands it the values in force, the request as clamped by dynamic_reconfigure and
// the configured limits, and publishes whatever this returns (the old values when refused).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/control/admittance_limits.h"

namespace active_yoke {

// The live-tunable part of a yoke's controller.
struct ImpedanceSettings {
  AdmittanceParams impedance;   // requested target (Ja [kg.m^2], Da [N.m.s/rad], Ka [N.m/rad])
  double smoothing_time = 0.0;  // target -> in-force filter time constant [s], >= 0, 0 = immediate
};

// Extra veto on an impedance that already passed the physical and admittance_limits checks (e.g. the later
// "safe live impedance" robust-margin check). Returns the reason for a refusal, std::nullopt to accept.
// Runs in the reconfigure callback, off the real-time path, so it may be slow and allocate.
using AdditionalImpedanceCheck = std::function<std::optional<std::string>(const AdmittanceParams&)>;

struct ImpedanceDecision {
  ImpedanceSettings values;       // what the server must hold and the loop must aim for afterwards
  bool impedance_accepted = true;  // (Ja, Da, Ka) taken as a unit (the .cfg "apply" group)
  bool smoothing_accepted = true;
  std::string message;            // every refusal reason, '; '-separated; empty when all accepted
  bool accepted() const { return impedance_accepted && smoothing_accepted; }
};

// The shortest smoothing time a live request may ask for: a live impedance change is filtered, never a step [s].
constexpr double kMinLiveSmoothingTime = 0.05;

// Why a live smoothing time [s] is refused (non-finite or below kMinLiveSmoothingTime), std::nullopt when valid.
std::optional<std::string> checkSmoothingTime(double seconds);

// The impedance triple is refused as a whole if it is not physical (non-finite, Ja <= 0, Da < 0, Ka < 0),
// outside `limits`, or vetoed by `additional_check`; the smoothing time is judged on its own. A refused part
// keeps its `current` value. Does not throw.
ImpedanceDecision decideImpedanceRequest(const ImpedanceSettings& current, const ImpedanceSettings& requested,
                                         const AdmittanceLimits& limits,
                                         const AdditionalImpedanceCheck& additional_check = {});

}  // namespace active_yoke
