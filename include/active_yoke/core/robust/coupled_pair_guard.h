// The coupled pair checked against what is in force on both yokes (issue 18, minor): each controller's live
// impedance (Ja, Da, Ka), the coupling requested (mode and gains), and the coupling delay the path accepts
// (CoupledPairSpec::max_coupling_delay: 1 in lockstep, CouplingTorqueInput::kRealtimeMaxAge in real time).
//
// Who yields when a live impedance change makes the coupled pair unsafe: the coupling. The coupling node calls
// onImpedance() with the impedance a controller has accepted; if the coupling in force is unsafe with it, the
// answer is the reason and the node drops the coupling to independent (the law's cross-fade over release_time,
// as for a lost link) with that reason as the alert. Independent is always a safe state: each controller keeps
// its own impedance within its single-yoke safe-impedance check. The controller does not refuse instead: it
// knows neither the coupling in force nor the other yoke's impedance, and two controllers changing at once could
// each pass alone while the pair fails; the one owner of the pair model decides. A coupling request (start-up or
// live) is checked against the impedances in force and refused whole, naming the largest safe gain.
// Not for the real-time path (a few ms per check).
#pragma once

#include <optional>
#include <string>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/coupling/coupling_law.h"
#include "active_yoke/core/robust/coupled_pair_stability.h"

namespace active_yoke {

class CoupledPairGuard {
 public:
  // `spec` holds both yokes' start-up impedances. Throws std::invalid_argument naming a bad spec or envelope.
  CoupledPairGuard(const CoupledPairSpec& spec, const PilotEnvelope& envelope, const CoupledPairOptions& options = {});

  // A coupling request against the impedances in force: the refusal ("Kc = 200 N.m/rad is unsafe ...; the largest
  // safe Kc is 33 N.m/rad"), or std::nullopt when it is safe (independent always is).
  std::optional<std::string> check(CouplingMode mode, const CouplingGains& gains);

  // Yoke `yoke` (0 pilot, 1 copilot) has a new impedance in force. It is taken whatever the answer; the coupling
  // `mode` / `gains` in force is re-checked with it: std::nullopt when still safe (or unchanged), else why the
  // coupling must drop to independent ("the live impedance of the copilot yoke (Ja = ...) makes spring coupling
  // unsafe: Kc = ...; the largest safe Kc is ...: coupling dropped to independent").
  std::optional<std::string> onImpedance(int yoke, const AdmittanceParams& impedance, CouplingMode mode,
                                         const CouplingGains& gains);

  const AdmittanceParams& impedance(int yoke) const;
  const CoupledPairSpec& spec() const { return spec_; }

 private:
  CoupledPairSpec spec_;
  PilotEnvelope envelope_;
  CoupledPairOptions options_;
  CoupledPairStability stability_;
};

}  // namespace active_yoke
