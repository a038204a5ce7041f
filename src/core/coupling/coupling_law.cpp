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

const char* partnerHealthName(PartnerHealth h) {
  switch (h) {
    case PartnerHealth::kHealthy: return "healthy";
    case PartnerHealth::kTripped: return "tripped";
    case PartnerHealth::kDisabled: return "disabled";
    case PartnerHealth::kFaulted: return "faulted";
    case PartnerHealth::kSensorFault: return "sensor fault";
  }
  return "unknown";
}

PartnerHealth partnerHealthOf(const PartnerStatus& s) {
  constexpr std::uint32_t kSafetyTrip = 16, kSensor = 32, kDrive = 64, kVerdictStale = 128;  // YokeState.FAULT_*
  if (s.drive_fault || (s.fault_bits & kDrive)) return PartnerHealth::kFaulted;
  if (s.fault_bits & (kSafetyTrip | kVerdictStale)) return PartnerHealth::kTripped;
  if (s.fault_bits & kSensor) return PartnerHealth::kSensorFault;
  if (s.fault_bits != 0) return PartnerHealth::kFaulted;
  if (!s.drive_enabled) return PartnerHealth::kDisabled;
  return PartnerHealth::kHealthy;
}

// Upper bounds: what a person's hands can be asked to fight, and below what is known to go wrong. 50 N.m/rad of
// sync spring made the rigid pair's differential mode unstable at Ja = 0.2 kg.m^2 (coupling rostest), so 40 is
// the schema's ceiling and the coupled-pair stability check decides below it; a follow torque beyond 10 N.m
// would not be "bounded so a follower can always overpower it"; 500 N.m/rad of cross-shaft is far stiffer than
// the admittances it links (Ka <= 200 N.m/rad in admittance_limits).
const std::array<CouplingGainRange, 7>& couplingGainRanges() {
  static const std::array<CouplingGainRange, 7> ranges{{
      {"sync_stiffness", 0.0, 40.0, false, "N.m/rad"},
      {"sync_damping", 0.0, 5.0, false, "N.m.s/rad"},
      {"Kc", 0.0, 500.0, false, "N.m/rad"},
      {"Dc", 0.0, 20.0, false, "N.m.s/rad"},
      {"follow_stiffness", 0.0, 200.0, false, "N.m/rad"},
      {"follow_torque_max", 0.0, 10.0, false, "N.m"},
      {"dual_input_threshold", 0.0, 20.0, true, "N.m"},
  }};
  return ranges;
}

std::optional<std::string> checkCouplingGains(const CouplingGains& g) {
  const double values[7] = {g.sync_stiffness, g.sync_damping,      g.Kc, g.Dc, g.follow_stiffness,
                            g.follow_torque_max, g.dual_input_threshold};
  const auto& ranges = couplingGainRanges();
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const CouplingGainRange& r = ranges[i];
    const double v = values[i];
    const bool low_ok = r.min_open ? v > r.min : v >= r.min;
    if (std::isfinite(v) && low_ok && v <= r.max) continue;
    std::ostringstream range;
    range << (r.min_open ? "in (" : "in [") << r.min << ", " << r.max << "] " << r.unit;
    return "coupling gain " + describe(r.name, v, range.str().c_str());
  }
  return std::nullopt;
}

std::optional<std::string> checkCouplingRules(const CouplingGains& g, double takeover_threshold) {
  if (g.follow_torque_max < takeover_threshold) return std::nullopt;
  std::ostringstream os;
  os << "follow_torque_max = " << g.follow_torque_max << " N.m: must be below takeover_threshold = "
     << takeover_threshold << " N.m (a pilot resisting the follow spring would otherwise take over by accident)";
  return os.str();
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
  if (!std::isfinite(c.release_time) || c.release_time < 0.0 || c.release_time > 1.0)
    refuse("release_time", c.release_time, "in [0, 1] [s]");
  if (!std::isfinite(c.gain_smoothing_time) || c.gain_smoothing_time < 0.01 || c.gain_smoothing_time > 10.0)
    refuse("gain_smoothing_time", c.gain_smoothing_time, "in [0.01, 10] [s]");
  if (c.takeover_threshold > 30.0) refuse("takeover_threshold", c.takeover_threshold, "in (0, 30] [N.m]");
  if (!std::isfinite(c.torque_max) || c.torque_max <= 0.0 || c.torque_max > 40.0)
    refuse("torque_max", c.torque_max, "in (0, 40] [N.m]");
  if (auto why = checkCouplingRules(c.gains, c.takeover_threshold))
    throw std::invalid_argument("CouplingLawConfig: " + *why);
  in_force_gains_ = c.gains;
  gain_alpha_ = 1.0 - std::exp(-c.sample_time / c.gain_smoothing_time);
  release_needed_ = countFor(c.release_time, c.sample_time, 0);
  recovery_needed_ = countFor(c.link_recovery_time, c.sample_time, 1);
  dual_needed_ = countFor(c.dual_input_time, c.sample_time, 1);
  takeover_needed_ = countFor(c.takeover_time, c.sample_time, 1);
  engage_needed_ = countFor(c.engage_time, c.sample_time, 0);
}

void CouplingLaw::setMode(CouplingMode mode) { requested_ = mode; }

bool CouplingLaw::setGains(const CouplingGains& gains, std::string* why) {
  auto reason = checkCouplingGains(gains);
  if (!reason) reason = checkCouplingRules(gains, config_.takeover_threshold);
  if (reason) {
    if (why) *why = *reason;
    return false;
  }
  config_.gains = gains;
  // Thresholds are not impedance: they apply at once. The rest is filtered toward the target in update().
  in_force_gains_.dual_input_threshold = gains.dual_input_threshold;
  return true;
}

void CouplingLaw::smoothGains() {
  const CouplingGains& t = config_.gains;
  CouplingGains& g = in_force_gains_;
  const double a = gain_alpha_;
  g.sync_stiffness += a * (t.sync_stiffness - g.sync_stiffness);
  g.sync_damping += a * (t.sync_damping - g.sync_damping);
  g.Kc += a * (t.Kc - g.Kc);
  g.Dc += a * (t.Dc - g.Dc);
  g.follow_stiffness += a * (t.follow_stiffness - g.follow_stiffness);
  // The bound only ever tightens at once (the safe direction); it loosens through the filter.
  g.follow_torque_max = std::min(t.follow_torque_max, g.follow_torque_max + a * (t.follow_torque_max - g.follow_torque_max));
}

void CouplingLaw::beginTransition(CouplingMode to) {
  from_pilot_ = last_pilot_;
  from_copilot_ = last_copilot_;
  fade_count_ = 0;
  fade_needed_ = to == CouplingMode::kIndependent ? release_needed_ : engage_needed_;
}

void CouplingLaw::fade(double& t1, double& t2) {
  if (fade_count_ >= fade_needed_) return;
  const double r = static_cast<double>(fade_count_) / static_cast<double>(fade_needed_);
  t1 = (1.0 - r) * from_pilot_ + r * t1;
  t2 = (1.0 - r) * from_copilot_ + r * t2;
  ++fade_count_;
}

void CouplingLaw::bound(double& t1, double& t2) const {
  const double m = config_.torque_max;
  t1 = std::clamp(t1, -m, m);
  t2 = std::clamp(t2, -m, m);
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
  smoothGains();
  const bool pilot_fresh = pilot.fresh && finiteInput(pilot);
  const bool copilot_fresh = copilot.fresh && finiteInput(copilot);
  const bool pilot_ok = pilot_fresh && pilot.health == PartnerHealth::kHealthy;
  const bool copilot_ok = copilot_fresh && copilot.health == PartnerHealth::kHealthy;

  if (!pilot_ok || !copilot_ok) {
    link_healthy_ = false;
    fresh_count_ = 0;
    if (in_force_ != CouplingMode::kIndependent) beginTransition(CouplingMode::kIndependent);
    in_force_ = CouplingMode::kIndependent;
    dual_input_ = false;
    dual_count_ = takeover_pilot_ = takeover_copilot_ = 0;
    out.priority = priority_;
    // What is lost: a stale state, or a yoke that is no partner (tripped, disabled, faulted).
    const auto why = [](bool fresh, const CouplingYokeInput& y) {
      return !fresh                                    ? "state stale"
             : y.health == PartnerHealth::kTripped     ? "yoke tripped"
             : y.health == PartnerHealth::kDisabled    ? "yoke disabled"
             : y.health == PartnerHealth::kSensorFault ? "yoke sensor fault"
                                                       : "yoke faulted";
    };
    if (!pilot_ok && !copilot_ok)
      std::snprintf(out.alert.data(), out.alert.size(), "link lost: pilot %s, copilot %s", why(pilot_fresh, pilot),
                    why(copilot_fresh, copilot));
    else if (!pilot_ok)
      std::snprintf(out.alert.data(), out.alert.size(), "link lost: pilot %s", why(pilot_fresh, pilot));
    else
      std::snprintf(out.alert.data(), out.alert.size(), "link lost: copilot %s", why(copilot_fresh, copilot));
    // The torque in force fades out (release_time) rather than dropping within one cycle. It starts from the
    // torque of the last cycle with both yokes healthy (this cycle's readings are not used), which was bounded.
    double t1 = 0.0, t2 = 0.0;
    fade(t1, t2);
    bound(t1, t2);
    out.torque_pilot = last_pilot_ = t1;
    out.torque_copilot = last_copilot_ = t2;
    return out;
  }
  if (!link_healthy_) {
    if (++fresh_count_ >= recovery_needed_) link_healthy_ = true;
  }
  out.link_healthy = link_healthy_;
  if (!link_healthy_) {
    out.priority = priority_;
    setAlert(out, "link recovering: waiting for both yoke states to stay fresh");
    double t1 = 0.0, t2 = 0.0;
    fade(t1, t2);  // a release still in progress goes on
    bound(t1, t2);
    out.torque_pilot = last_pilot_ = t1;
    out.torque_copilot = last_copilot_ = t2;
    return out;
  }

  const CouplingMode mode = requested_;
  if (mode != in_force_) beginTransition(mode);
  in_force_ = mode;

  const double c1 = pilot.torque_measured, c2 = copilot.torque_measured;
  updateDualInput(c1, c2);
  if (mode == CouplingMode::kPriority) updateTakeover(c1, c2);
  else takeover_pilot_ = takeover_copilot_ = 0;

  const CouplingGains& g = in_force_gains_;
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
  // Cross-fade after a change of the mode in force, so a mode switch or link recovery with the yokes apart
  // gives no torque step.
  fade(t1, t2);
  bound(t1, t2);

  out.torque_pilot = last_pilot_ = t1;
  out.torque_copilot = last_copilot_ = t2;
  out.mode = mode;
  out.priority = priority_;
  out.dual_input = dual_input_;
  if (dual_input_)
    std::snprintf(out.alert.data(), out.alert.size(), "dual input: pilot %+.1f N.m, copilot %+.1f N.m", c1, c2);
  return out;
}

}  // namespace active_yoke
