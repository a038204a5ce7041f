// One feel profile (an aircraft or a task): the admittance's inertia and everything the force law, trim,
// autopilot, schedule and cues need. Plain data, trivially copyable (the name is a fixed buffer), so a profile
// can be handed to the loop without allocation. config/profiles/*.yaml hold them (core/config/feel_profile_config).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "active_yoke/core/feel/autopilot_backdrive.h"
#include "active_yoke/core/feel/cues.h"
#include "active_yoke/core/feel/force_law.h"
#include "active_yoke/core/feel/q_schedule.h"
#include "active_yoke/core/feel/trim.h"

namespace active_yoke {

struct FeelProfile {
  std::array<char, 64> name{};  // NUL-terminated
  double inertia = 1.0;         // Ja, the admittance's apparent (felt, with compensation) inertia [kg.m^2], > 0
  ForceLawParams force;
  TrimConfig trim;
  AutopilotConfig autopilot;
  QScheduleConfig schedule;
  ShakerConfig shaker;
  VibrationConfig buffet;
  VibrationConfig ground_roll;
  double blend_time = 1.0;  // a switch to this profile is blended over this time [s], > 0
  // Reference values for the feel test of a sweep (0 = not given: derived from the force law).
  double travel = 0.5;      // half travel swept by the static test, stop to stop [rad], > 0
  // Converts Part 60's tolerances in lbf into torques for the feel test (2 lbf breakout, 5 lbf force): the
  // grip's distance from the yoke's axis [m], > 0.
  double lever_arm = 0.05;
};

void setProfileName(FeelProfile& p, const std::string& name);
std::string profileName(const FeelProfile& p);

// The paper's linear feel Yref = 1 / (Ja s^2 + Da s + Ka) as a profile (no breakout, friction, stops or cues).
FeelProfile linearProfile(double Ja, double Da, double Ka, const std::string& name = "paper_linear");

// Why the profile is unusable (the first bad key, its value and the allowed range); sample_time [s] of the loop
// bounds the cue frequencies.
std::optional<std::string> checkFeelProfile(const FeelProfile& p, double sample_time);

}  // namespace active_yoke
