#include "active_yoke/core/robust/coupled_pair_guard.h"

#include <sstream>
#include <stdexcept>

namespace active_yoke {

CoupledPairGuard::CoupledPairGuard(const CoupledPairSpec& spec, const PilotEnvelope& envelope,
                                   const CoupledPairOptions& options)
    : spec_(spec), envelope_(envelope), options_(options), stability_(spec, envelope, options) {}

std::optional<std::string> CoupledPairGuard::check(CouplingMode mode, const CouplingGains& g) {
  const auto& ranges = couplingGainRanges();
  switch (mode) {
    case CouplingMode::kIndependent:
      return std::nullopt;
    case CouplingMode::kRigid:
      return checkCoupledPair(stability_, "rigid", "sync_stiffness", "N.m/rad", g.sync_stiffness, ranges[0].max,
                              [&](double s) { return rigidLinearCoupling(s, g.sync_damping); });
    case CouplingMode::kSpring:
      return checkCoupledPair(stability_, "spring", "Kc", "N.m/rad", g.Kc, ranges[2].max,
                              [&](double s) { return springLinearCoupling(s, g.Dc); });
    case CouplingMode::kPriority:
      // Either yoke may become the follower (setPriority, takeover): both directions must hold.
      for (bool copilot_follows : {true, false}) {
        auto why = checkCoupledPair(stability_, "priority", "follow_stiffness", "N.m/rad", g.follow_stiffness,
                                    ranges[4].max,
                                    [&](double s) { return followerLinearCoupling(copilot_follows, s); });
        if (why) return why;
      }
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<std::string> CoupledPairGuard::onImpedance(int yoke, const AdmittanceParams& a, CouplingMode mode,
                                                         const CouplingGains& gains) {
  if (yoke != 0 && yoke != 1) throw std::invalid_argument("CoupledPairGuard::onImpedance: yoke must be 0 or 1");
  YokeLoopSpec& loop = yoke == 0 ? spec_.pilot : spec_.copilot;
  if (loop.admittance.Ja == a.Ja && loop.admittance.Da == a.Da && loop.admittance.Ka == a.Ka) return std::nullopt;
  loop.admittance = a;
  stability_ = CoupledPairStability(spec_, envelope_, options_);
  auto why = check(mode, gains);
  if (!why) return std::nullopt;
  std::ostringstream os;
  os << "the live impedance of the " << (yoke == 0 ? "pilot" : "copilot") << " yoke (Ja = " << a.Ja
     << " kg.m^2, Da = " << a.Da << " N.m.s/rad, Ka = " << a.Ka << " N.m/rad) makes " << couplingModeName(mode)
     << " coupling unsafe: " << *why << ": coupling dropped to independent";
  return os.str();
}

const AdmittanceParams& CoupledPairGuard::impedance(int yoke) const {
  return yoke == 0 ? spec_.pilot.admittance : spec_.copilot.admittance;
}

}  // namespace active_yoke
