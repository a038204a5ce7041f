// The force-feel system of one yoke: the selected profile's force law, modulated by trim, autopilot back-drive,
// the q schedule and the cues, rendered by the admittance (it is the AdmittanceForce the control law takes).
// Per cycle: update() with the simulator inputs, then the control law's step() evaluates the force.
//   - A profile switch is blended (ProfileBlend), never a force step.
//   - Every input group (flight state, autopilot, trim) is watched for staleness: a stale flight link blends to
//     the safe profile and closes every cue gate (cues fade to exactly 0), and the filtered q returns to the
//     profile's schedule.q_default (bumpless); a stale autopilot input counts as not
//     engaged (the neutral returns to the trim); stale trim commands stop (the neutral holds).
// update() and evaluate() are allocation-free; so is select() (a profile is plain data).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>

#include "active_yoke/core/control/admittance_force.h"
#include "active_yoke/core/feel/autopilot_backdrive.h"
#include "active_yoke/core/feel/cues.h"
#include "active_yoke/core/feel/feel_profile.h"
#include "active_yoke/core/feel/input_watch.h"
#include "active_yoke/core/feel/profile_blend.h"
#include "active_yoke/core/feel/q_schedule.h"
#include "active_yoke/core/feel/trim.h"

namespace active_yoke {

// What the simulator says, with the time [s] each group last arrived (-inf: never).
struct FeelInputs {
  double flight_stamp = -std::numeric_limits<double>::infinity();
  double dynamic_pressure = 0.0;  // q [Pa]
  bool stall_warning = false;
  bool on_ground = true;
  double buffet = 0.0;            // buffet intensity [0, 1]
  double ground_roll = 0.0;       // ground-roll intensity [0, 1]
  double autopilot_stamp = -std::numeric_limits<double>::infinity();
  bool autopilot_engaged = false;
  double autopilot_position = 0.0;  // [rad]
  double trim_stamp = -std::numeric_limits<double>::infinity();
  TrimInput trim;
};

struct FeelSystemConfig {
  double sample_time = 1e-3;   // [s]
  double flight_max_age = 0.2;     // [s]
  double autopilot_max_age = 0.2;  // [s]
  double trim_max_age = 0.2;       // [s]
  // A stale flight link falls back to the safe profile (and the feel starts on it until the link is fresh).
  // false only for a bench without a simulator (the feel test), where the selected profile is always in force.
  bool fallback_on_stale_link = true;
};

struct FeelStatus {
  const char* profile = "";        // the profile being blended to (or in force)
  bool on_safe_profile = false;    // the flight link is stale
  double blend = 1.0;              // weight of that profile [0, 1]
  AutopilotState autopilot = AutopilotState::kOff;
  double autopilot_weight = 0.0;
  double trim_neutral = 0.0;       // [rad]
  double neutral = 0.0;            // with the autopilot [rad]
  double q = 0.0;                  // filtered [Pa]
  double gradient_scale = 1.0, damping_scale = 1.0;
  double cue_torque = 0.0;         // [N.m]
  double shaker_level = 0.0, buffet_level = 0.0, ground_roll_level = 0.0;
  bool flight_stale = true, autopilot_stale = true, trim_stale = true;
};

class FeelSystem : public AdmittanceForce {
 public:
  // Throws std::invalid_argument with checkFeelProfile()'s reason (prefixed by which profile) on a bad one.
  FeelSystem(const FeelProfile& profile, const FeelProfile& safe, const FeelSystemConfig& config = {});

  // Asks for a switch to `profile` (blended over its blend_time). Returns the reason and changes nothing when
  // checkFeelProfile() fails. Allocation-free when it succeeds.
  std::optional<std::string> select(const FeelProfile& profile);

  // One cycle at time t [s]: theta [rad] is the admittance's position, pilot_force [N.m] the measured torque.
  void update(double t, const FeelInputs& in, double theta, double pilot_force);

  AdmittanceForceValue evaluate(double theta, double omega) const override;

  // The inertia the admittance should have now: the target profile's Ja [kg.m^2] (the control law smooths it).
  double inertia() const { return entries_[to_].profile.inertia; }
  // The inertia blended like the force over a switch, (1 - s) Ja_old + s Ja_new [kg.m^2]: what the controller
  // hands the control law each cycle, so Ja does not step either.
  double blendedInertia() const;
  const FeelProfile& selected() const { return entries_[selected_].profile; }
  const FeelProfile& inForce() const { return entries_[to_].profile; }
  FeelStatus status() const;
  const FeelModulation& modulation() const { return to_mod_; }
  const Trim& trim() const { return trim_; }
  const AutopilotBackdrive& autopilot() const { return autopilot_; }
  bool blending() const { return blend_.blending(); }

 private:
  struct Entry {
    FeelProfile profile;
    StickShaker shaker;
    BandLimitedVibration buffet;
    BandLimitedVibration ground_roll;
  };
  void load(int index, const FeelProfile& p);
  void switchTo(int index);
  double cues(Entry& e, double dt, bool fresh, const FeelInputs& in);
  FeelModulation modulation(const Entry& e, double cue) const;

  FeelSystemConfig config_;
  // The safe profile (0) and three slots for selections: the blend's two ends and the next selection.
  std::array<Entry, 4> entries_;
  int safe_ = 0;
  int selected_ = 1;              // what the user selected
  int from_ = 1, to_ = 1;         // the blend in progress (from_ == to_: none)
  ProfileBlend blend_;
  Trim trim_;
  AutopilotBackdrive autopilot_;
  QSchedule schedule_;
  InputWatch flight_watch_, autopilot_watch_, trim_watch_;
  bool flight_fresh_ = false, autopilot_fresh_ = false, trim_fresh_ = false;
  FeelModulation from_mod_, to_mod_;
  double cue_torque_ = 0.0;
};

}  // namespace active_yoke
