#include "active_yoke/core/control/impedance_request.h"

#include <cmath>
#include <exception>
#include <sstream>

namespace active_yoke {

std::optional<std::string> checkSmoothingTime(double seconds) {
  if (std::isfinite(seconds) && seconds >= kMinLiveSmoothingTime) return std::nullopt;
  std::ostringstream os;
  os << "smoothing_time = " << seconds << ": must be a finite number >= " << kMinLiveSmoothingTime << " [s]";
  return os.str();
}

namespace {

std::optional<std::string> impedanceRefusal(const AdmittanceParams& p, const AdmittanceLimits& limits,
                                            const AdditionalImpedanceCheck& additional_check) {
  // The physical check first: its message is the more useful one for NaN or Ja <= 0.
  if (auto why = checkAdmittance(p)) return why;
  if (auto why = checkAdmittance(p, limits)) return why;
  if (!additional_check) return std::nullopt;
  try {
    return additional_check(p);
  } catch (const std::exception& e) {
    // A failing check must not let a value through unexamined.
    return std::string("additional impedance check failed: ") + e.what();
  }
}

void appendReason(std::string& message, const std::string& reason) {
  if (!message.empty()) message += "; ";
  message += reason;
}

}  // namespace

ImpedanceDecision decideImpedanceRequest(const ImpedanceSettings& current, const ImpedanceSettings& requested,
                                         const AdmittanceLimits& limits,
                                         const AdditionalImpedanceCheck& additional_check) {
  ImpedanceDecision decision;
  decision.values = current;

  if (auto why = impedanceRefusal(requested.impedance, limits, additional_check)) {
    decision.impedance_accepted = false;
    appendReason(decision.message, "impedance refused (Ja, Da, Ka kept): " + *why);
  } else {
    decision.values.impedance = requested.impedance;
  }

  if (auto why = checkSmoothingTime(requested.smoothing_time)) {
    decision.smoothing_accepted = false;
    appendReason(decision.message, "smoothing_time refused (kept): " + *why);
  } else {
    decision.values.smoothing_time = requested.smoothing_time;
  }
  return decision;
}

}  // namespace active_yoke
