#include "active_yoke/core/control/admittance_limits.h"

#include "active_yoke/core/util/bound.h"

namespace active_yoke {

namespace {
std::optional<std::string> checkOne(const char* name, double v, const Bound& b, const char* unit) {
  std::string why = boundViolation(name, v, b, unit);
  if (why.empty()) return std::nullopt;
  return why;
}
}  // namespace

std::optional<std::string> checkAdmittance(const AdmittanceParams& p, const AdmittanceLimits& l) {
  if (auto e = checkOne("Ja", p.Ja, positive(), "kg.m^2")) return e;
  if (auto e = checkOne("Da", p.Da, nonNegative(), "N.m.s/rad")) return e;
  if (auto e = checkOne("Ka", p.Ka, nonNegative(), "N.m/rad")) return e;
  if (auto e = checkOne("Ja", p.Ja, closed(l.Ja_min, l.Ja_max), "kg.m^2")) return e;
  if (auto e = checkOne("Da", p.Da, closed(l.Da_min, l.Da_max), "N.m.s/rad")) return e;
  if (auto e = checkOne("Ka", p.Ka, closed(l.Ka_min, l.Ka_max), "N.m/rad")) return e;
  return std::nullopt;
}

}  // namespace active_yoke
