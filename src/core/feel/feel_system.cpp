#include "active_yoke/core/feel/feel_system.h"

#include <cmath>
#include <stdexcept>

namespace active_yoke {
namespace {
bool phaseOpen(CuePhase p, bool on_ground) {
  switch (p) {
    case CuePhase::kAny: return true;
    case CuePhase::kAir: return !on_ground;
    case CuePhase::kGround: return on_ground;
  }
  return false;
}
}  // namespace

FeelSystem::FeelSystem(const FeelProfile& profile, const FeelProfile& safe, const FeelSystemConfig& config)
    : config_(config),
      flight_watch_(config.flight_max_age),
      autopilot_watch_(config.autopilot_max_age),
      trim_watch_(config.trim_max_age) {
  if (!(std::isfinite(config.sample_time) && config.sample_time > 0.0))
    throw std::invalid_argument("FeelSystem: sample_time must be a finite period > 0 [s]");
  if (auto why = checkFeelProfile(profile, config.sample_time))
    throw std::invalid_argument("feel profile '" + profileName(profile) + "': " + *why);
  if (auto why = checkFeelProfile(safe, config.sample_time))
    throw std::invalid_argument("safe feel profile '" + profileName(safe) + "': " + *why);
  load(safe_, safe);
  load(1, profile);
  selected_ = 1;
  from_ = to_ = config.fallback_on_stale_link ? safe_ : selected_;
  const FeelProfile& p = entries_[to_].profile;
  trim_.configure(p.trim);
  autopilot_.configure(p.autopilot);
  schedule_.configure(p.schedule);
  to_mod_ = from_mod_ = modulation(entries_[to_], 0.0);
}

void FeelSystem::load(int i, const FeelProfile& p) {
  Entry& e = entries_[i];
  e.profile = p;
  e.shaker.configure(p.shaker);
  e.buffet.configure(p.buffet, config_.sample_time);
  e.ground_roll.configure(p.ground_roll, config_.sample_time);
}

std::optional<std::string> FeelSystem::select(const FeelProfile& profile) {
  if (auto why = checkFeelProfile(profile, config_.sample_time)) return why;
  int slot = 1;
  while (slot == from_ || slot == to_) ++slot;  // 3 slots, at most 2 in use: one is free
  load(slot, profile);
  selected_ = slot;
  return std::nullopt;
}

void FeelSystem::switchTo(int index) {
  from_ = to_;
  to_ = index;
  Entry& e = entries_[to_];
  e.shaker.configure(e.profile.shaker);  // envelopes from 0: a cue of the new profile fades in
  e.buffet.configure(e.profile.buffet, config_.sample_time);
  e.ground_roll.configure(e.profile.ground_roll, config_.sample_time);
  trim_.configure(e.profile.trim);
  autopilot_.configure(e.profile.autopilot);
  schedule_.retarget(e.profile.schedule);
  blend_.start(e.profile.blend_time);
}

double FeelSystem::cues(Entry& e, double dt, bool fresh, const FeelInputs& in) {
  const FeelProfile& p = e.profile;
  const double shaker = e.shaker.update(dt, fresh && in.stall_warning && phaseOpen(p.shaker.phase, in.on_ground));
  const double buffet = e.buffet.update(dt, fresh ? in.buffet : 0.0, fresh && phaseOpen(p.buffet.phase, in.on_ground));
  const double roll =
      e.ground_roll.update(dt, fresh ? in.ground_roll : 0.0, fresh && phaseOpen(p.ground_roll.phase, in.on_ground));
  return shaker + buffet + roll;
}

FeelModulation FeelSystem::modulation(const Entry& e, double cue) const {
  FeelModulation m;
  m.neutral = autopilot_.neutral(trim_.neutral());
  const QScales s = scheduleAt(e.profile.schedule, schedule_.filteredQ());
  m.gradient_scale = s.gradient;
  m.damping_scale = s.damping;
  m.servo_stiffness = autopilot_.weight() * e.profile.autopilot.servo_stiffness;
  m.servo_damping = autopilot_.weight() * e.profile.autopilot.servo_damping;
  m.cue_torque = cue;
  return m;
}

void FeelSystem::update(double t, const FeelInputs& in, double theta, double pilot_force) {
  const double dt = config_.sample_time;
  flight_fresh_ = flight_watch_.fresh(t, in.flight_stamp);
  autopilot_fresh_ = autopilot_watch_.fresh(t, in.autopilot_stamp);
  trim_fresh_ = trim_watch_.fresh(t, in.trim_stamp);

  blend_.update(dt);
  if (!blend_.blending()) from_ = to_;
  const int desired = (flight_fresh_ || !config_.fallback_on_stale_link) ? selected_ : safe_;
  if (desired != to_ && !blend_.blending()) switchTo(desired);  // a switch during a blend waits for its end

  trim_.update(dt, trim_fresh_ ? in.trim : TrimInput{}, theta);
  autopilot_.update(dt, autopilot_fresh_ && in.autopilot_engaged, in.autopilot_position, pilot_force, theta);
  // A stale link (or a non-finite q) filters back to the profile's default point: bumpless, and no gradient stays
  // scheduled on the last q of a simulator that is gone.
  const double q_default = entries_[to_].profile.schedule.q_default;
  schedule_.update(dt, flight_fresh_ && std::isfinite(in.dynamic_pressure) ? in.dynamic_pressure : q_default);

  const double cue_to = cues(entries_[to_], dt, flight_fresh_, in);
  const double cue_from = from_ != to_ ? cues(entries_[from_], dt, flight_fresh_, in) : 0.0;
  to_mod_ = modulation(entries_[to_], cue_to);
  from_mod_ = modulation(entries_[from_], cue_from);
  cue_torque_ = from_ != to_ ? (1.0 - blend_.weight()) * cue_from + blend_.weight() * cue_to : cue_to;
}

AdmittanceForceValue FeelSystem::evaluate(double theta, double omega) const {
  const AdmittanceForceValue b = evaluateForceLaw(entries_[to_].profile.force, to_mod_, theta, omega);
  if (from_ == to_) return b;
  const AdmittanceForceValue a = evaluateForceLaw(entries_[from_].profile.force, from_mod_, theta, omega);
  const double s = blend_.weight();
  return {a.force + s * (b.force - a.force), a.stiffness + s * (b.stiffness - a.stiffness),
          a.damping + s * (b.damping - a.damping)};
}

double FeelSystem::blendedInertia() const {
  const double to = entries_[to_].profile.inertia;
  if (from_ == to_) return to;
  const double from = entries_[from_].profile.inertia;
  return from + blend_.weight() * (to - from);
}

FeelStatus FeelSystem::status() const {
  FeelStatus s;
  const Entry& e = entries_[to_];
  s.profile = e.profile.name.data();
  s.on_safe_profile = to_ == safe_;
  s.blend = blend_.weight();
  s.autopilot = autopilot_.state();
  s.autopilot_weight = autopilot_.weight();
  s.trim_neutral = trim_.neutral();
  s.neutral = to_mod_.neutral;
  s.q = schedule_.filteredQ();
  s.gradient_scale = to_mod_.gradient_scale;
  s.damping_scale = to_mod_.damping_scale;
  s.cue_torque = cue_torque_;
  s.shaker_level = e.shaker.level();
  s.buffet_level = e.buffet.level();
  s.ground_roll_level = e.ground_roll.level();
  s.flight_stale = !flight_fresh_;
  s.autopilot_stale = !autopilot_fresh_;
  s.trim_stale = !trim_fresh_;
  return s;
}

}  // namespace active_yoke
