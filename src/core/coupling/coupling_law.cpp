#include "active_yoke/core/coupling/coupling_law.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

std::string describe(const char* field, double value, const char* range) {
  std::ostringstream os;
  os << field << " = " << value << ": must be " << range;
  return os.str();
}

[[noreturn]] void refuse(const char* field, double value, const char* range) {
  throw std::invalid_argument("CouplingLawConfig." + describe(field, value, range));
}

void requireNonNegative(const char* field, double v, const char* range) {
  if (!std::isfinite(v) || v < 0.0) refuse(field, v, range);
}

// Samples needed to cover `duration` [s]; at least `min_count`.
std::size_t countFor(double duration, double dt, std::size_t min_count) {
  const auto n = static_cast<std::size_t>(std::floor(duration / dt + 1e-9));
  return std::max(n, min_count);
}

bool finiteInput(const CouplingYokeInput& y) {
  return std::isfinite(y.theta_y) && std::isfinite(y.omega_y) && std::isfinite(y.torque_measured);
}

void setAlert(CouplingOutput& out, const char* text) { std::snprintf(out.alert.data(), out.alert.size(), "%s", text); }

}  // namespace

const char* couplingModeName(CouplingMode mode) {
  switch (mode) {
    case CouplingMode::kIndependent: return "independent";
    case CouplingMode::kRigid: return "rigid";
    case CouplingMode::kSpring: return "spring";
    case CouplingMode::kPriority: return "priority";
  }
  return "unknown";
}

const char* priorityName(Priority p) {
  switch (p) {
    case Priority::kPilot: return "pilot";
    case Priority::kCopilot: return "copilot";
    case Priority::kNone: break;
  }
  return "";
}

std::optional<Priority> parsePriority(const std::string& name) {
  if (name == "pilot") return Priority::kPilot;
  if (name == "copilot") return Priority::kCopilot;
  if (name == "none") return Priority::kNone;
  return std::nullopt;
}

std::optional<CouplingMode> couplingModeFromInt(int value) {
  if (value < 0 || value > 3) return std::nullopt;
  return static_cast<CouplingMode>(value);
}

std::optional<std::string> checkCouplingGains(const CouplingGains& g) {
  const struct {
    const char* name;
    double value;
    const char* range;
  } fields[] = {
      {"sync_stiffness", g.sync_stiffness, "finite and >= 0 [N.m/rad]"},
      {"sync_damping", g.sync_damping, "finite and >= 0 [N.m.s/rad]"},
      {"Kc", g.Kc, "finite and >= 0 [N.m/rad]"},
      {"Dc", g.Dc, "finite and >= 0 [N.m.s/rad]"},
      {"follow_stiffness", g.follow_stiffness, "finite and >= 0 [N.m/rad]"},
      {"follow_torque_max", g.follow_torque_max, "finite and >= 0 [N.m]"},
  };
  for (const auto& f : fields)
    if (!std::isfinite(f.value) || f.value < 0.0) return "coupling gain " + describe(f.name, f.value, f.range);
  if (!std::isfinite(g.dual_input_threshold) || g.dual_input_threshold <= 0.0)
    return "coupling gain " + describe("dual_input_threshold", g.dual_input_threshold, "finite and > 0 [N.m]");
  return std::nullopt;
}

CouplingLaw::CouplingLaw(const CouplingLawConfig& c) : config_(c) {
  if (!std::isfinite(c.sample_time) || c.sample_time <= 0.0) refuse("sample_time", c.sample_time, "finite and > 0 [s]");
  if (auto why = checkCouplingGains(c.gains)) throw std::invalid_argument("CouplingLawConfig.gains: " + *why);
  requireNonNegative("dual_input_time", c.dual_input_time, "finite and >= 0 [s]");
  if (!std::isfinite(c.dual_input_release_ratio) || c.dual_input_release_ratio <= 0.0 ||
      c.dual_input_release_ratio > 1.0)
    refuse("dual_input_release_ratio", c.dual_input_release_ratio, "in (0, 1] [-]");
  if (!std::isfinite(c.takeover_threshold) || c.takeover_threshold <= 0.0)
    refuse("takeover_threshold", c.takeover_threshold, "finite and > 0 [N.m]");
  requireNonNegative("takeover_time", c.takeover_time, "finite and >= 0 [s]");
  requireNonNegative("link_recovery_time", c.link_recovery_time, "finite and >= 0 [s]");
  requireNonNegative("engage_time", c.engage_time, "finite and >= 0 [s]");
  recovery_needed_ = countFor(c.link_recovery_time, c.sample_time, 1);
  dual_needed_ = countFor(c.dual_input_time, c.sample_time, 1);
  takeover_needed_ = countFor(c.takeover_time, c.sample_time, 1);
  engage_needed_ = countFor(c.engage_time, c.sample_time, 0);
}

void CouplingLaw::setMode(CouplingMode mode) { requested_ = mode; }

bool CouplingLaw::setGains(const CouplingGains& gains, std::string* why) {
  if (auto reason = checkCouplingGains(gains)) {
    if (why) *why = *reason;
    return false;
  }
  config_.gains = gains;
  return true;
}

void CouplingLaw::setPriority(Priority p) {
  priority_ = p;
  takeover_pilot_ = takeover_copilot_ = 0;
}

void CouplingLaw::updateDualInput(double c1, double c2) {
  const double th = config_.gains.dual_input_threshold;
  const double release = config_.dual_input_release_ratio * th;
  const bool opposite = c1 * c2 < 0.0;
  // Set needs both beyond the threshold; once set, it holds while both stay beyond the lower release level.
  const bool condition = dual_input_ ? (opposite && std::fabs(c1) > release && std::fabs(c2) > release)
                                     : (opposite && std::fabs(c1) > th && std::fabs(c2) > th);
  // dual_count_ counts consecutive samples that argue for a change of the flag.
  const bool argues_change = dual_input_ ? !condition : condition;
  dual_count_ = argues_change ? dual_count_ + 1 : 0;
  if (dual_count_ >= dual_needed_) {
    dual_input_ = !dual_input_;
    dual_count_ = 0;
  }
}

void CouplingLaw::updateTakeover(double c1, double c2) {
  const double th = config_.takeover_threshold;
  const bool p = std::fabs(c1) > th, c = std::fabs(c2) > th;
  takeover_pilot_ = (p && !c) ? takeover_pilot_ + 1 : 0;
  takeover_copilot_ = (c && !p) ? takeover_copilot_ + 1 : 0;
  if (takeover_pilot_ >= takeover_needed_) priority_ = Priority::kPilot;
  if (takeover_copilot_ >= takeover_needed_) priority_ = Priority::kCopilot;
}

CouplingOutput CouplingLaw::update(const CouplingYokeInput& pilot, const CouplingYokeInput& copilot) {
  CouplingOutput out;
  out.requested_mode = requested_;
  const bool pilot_ok = pilot.fresh && finiteInput(pilot);
  const bool copilot_ok = copilot.fresh && finiteInput(copilot);

  if (!pilot_ok || !copilot_ok) {
    link_healthy_ = false;
    fresh_count_ = 0;
    in_force_ = CouplingMode::kIndependent;
    dual_input_ = false;
    dual_count_ = takeover_pilot_ = takeover_copilot_ = 0;
    out.priority = priority_;
    setAlert(out, !pilot_ok && !copilot_ok ? "link lost: pilot and copilot states stale"
                  : !pilot_ok              ? "link lost: pilot state stale"
                                           : "link lost: copilot state stale");
    return out;
  }
  if (!link_healthy_) {
    if (++fresh_count_ >= recovery_needed_) link_healthy_ = true;
  }
  out.link_healthy = link_healthy_;
  if (!link_healthy_) {
    out.priority = priority_;
    setAlert(out, "link recovering: waiting for both yoke states to stay fresh");
    return out;
  }

  const CouplingMode mode = requested_;
  if (mode != in_force_) engage_count_ = 0;
  in_force_ = mode;

  const double c1 = pilot.torque_measured, c2 = copilot.torque_measured;
  updateDualInput(c1, c2);
  if (mode == CouplingMode::kPriority) updateTakeover(c1, c2);
  else takeover_pilot_ = takeover_copilot_ = 0;

  const CouplingGains& g = config_.gains;
  const double dth = copilot.theta_y - pilot.theta_y, dw = copilot.omega_y - pilot.omega_y;
  double t1 = 0.0, t2 = 0.0;
  switch (mode) {
    case CouplingMode::kIndependent: break;
    case CouplingMode::kRigid: {
      const double sync = g.sync_stiffness * dth + g.sync_damping * dw;
      t1 = c2 + sync;
      t2 = c1 - sync;
      break;
    }
    case CouplingMode::kSpring:
      t1 = g.Kc * dth + g.Dc * dw;
      t2 = -t1;
      break;
    case CouplingMode::kPriority: {
      const double lim = g.follow_torque_max;
      if (priority_ == Priority::kPilot) t2 = std::clamp(-g.follow_stiffness * dth, -lim, lim);
      else if (priority_ == Priority::kCopilot) t1 = std::clamp(g.follow_stiffness * dth, -lim, lim);
      break;
    }
  }
  // Fade in after (re)engaging so a mode switch or link recovery with the yokes apart gives no torque step.
  if (engage_count_ < engage_needed_) {
    const double ramp = static_cast<double>(engage_count_) / static_cast<double>(engage_needed_);
    t1 *= ramp;
    t2 *= ramp;
    ++engage_count_;
  }

  out.torque_pilot = t1;
  out.torque_copilot = t2;
  out.mode = mode;
  out.priority = priority_;
  out.dual_input = dual_input_;
  if (dual_input_)
    std::snprintf(out.alert.data(), out.alert.size(), "dual input: pilot %+.1f N.m, copilot %+.1f N.m", c1, c2);
  return out;
}

}  // namespace active_yoke
