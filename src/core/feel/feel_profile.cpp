#include "active_yoke/core/feel/feel_profile.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace active_yoke {

void setProfileName(FeelProfile& p, const std::string& name) {
  p.name.fill('\0');
  std::memcpy(p.name.data(), name.data(), std::min(name.size(), p.name.size() - 1));
}

std::string profileName(const FeelProfile& p) { return std::string(p.name.data()); }

FeelProfile linearProfile(double Ja, double Da, double Ka, const std::string& name) {
  FeelProfile p;
  setProfileName(p, name);
  p.inertia = Ja;
  p.force = linearForceLaw(Da, Ka);
  return p;
}

std::optional<std::string> checkFeelProfile(const FeelProfile& p, double T) {
  std::ostringstream os;
  if (!(std::isfinite(p.inertia) && p.inertia > 0.0)) {
    os << "inertia = " << p.inertia << ": must be a finite number > 0 [kg.m^2]";
    return os.str();
  }
  if (!(std::isfinite(p.blend_time) && p.blend_time > 0.0)) {
    os << "blend_time = " << p.blend_time << ": must be a finite number > 0 [s]";
    return os.str();
  }
  if (!(std::isfinite(p.travel) && p.travel > 0.0)) {
    os << "travel = " << p.travel << ": must be a finite number > 0 [rad]";
    return os.str();
  }
  if (!(std::isfinite(p.lever_arm) && p.lever_arm > 0.0)) {
    os << "lever_arm = " << p.lever_arm << ": must be a finite number > 0 [m]";
    return os.str();
  }
  if (auto why = checkForceLaw(p.force)) return why;
  if (auto why = checkTrim(p.trim)) return why;
  if (auto why = checkAutopilot(p.autopilot)) return why;
  if (auto why = checkSchedule(p.schedule)) return why;
  if (auto why = checkShaker(p.shaker, "shaker")) return why;
  if (p.shaker.frequency_hz >= 0.45 / T) {
    os << "shaker.frequency_hz = " << p.shaker.frequency_hz << ": must be < " << 0.45 / T
       << " Hz (0.45 / sample_time)";
    return os.str();
  }
  if (auto why = checkVibration(p.buffet, "buffet", T)) return why;
  if (auto why = checkVibration(p.ground_roll, "ground_roll", T)) return why;
  return std::nullopt;
}

}  // namespace active_yoke
