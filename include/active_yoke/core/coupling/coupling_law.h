// Pilot/copilot coupling: the torque each yoke's admittance input receives from the other yoke.
// Modes (values of msg/CouplingState.msg MODE_*): independent, rigid (force reflection + a position-sync
// spring), spring (virtual spring-damper), priority (master/follower with takeover). Dual-input detection
// and a link-loss fallback to independent. update() is real-time safe: no allocation, no exceptions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace active_yoke {

enum class CouplingMode : std::uint8_t { kIndependent = 0, kRigid = 1, kSpring = 2, kPriority = 3 };
enum class Priority : std::uint8_t { kNone = 0, kPilot = 1, kCopilot = 2 };

const char* couplingModeName(CouplingMode mode);  // "independent", "rigid", "spring", "priority"
const char* priorityName(Priority p);             // "pilot", "copilot", "" for none (CouplingState.priority)
// "pilot", "copilot", "none" (SetPriority.srv) -> Priority; std::nullopt for anything else.
std::optional<Priority> parsePriority(const std::string& name);
// Mode from an integer (Coupling.cfg `mode`); std::nullopt outside 0..3.
std::optional<CouplingMode> couplingModeFromInt(int value);

// Live-tunable gains (cfg/Coupling.cfg). The gains are impedance acting on a person's hands, so each has an
// upper bound (couplingGainRange(), checked by checkCouplingGains()), a live change is filtered toward its target
// (CouplingLawConfig::gain_smoothing_time), and the coupling node checks a request against the stability of the
// coupled pair (core/robust/coupled_pair_stability.h) before it reaches the law.
struct CouplingGains {
  // Rigid mode position-sync spring and damper [N.m/rad], [N.m.s/rad]. Kept soft: the spring acts on the
  // two yokes' difference through the admittance and the servo lag. 50 N.m/rad made that differential mode
  // unstable at Ja = 0.2 kg.m^2 (coupling rostest); the coupled-pair check puts the largest safe value at the
  // shipped impedance (Ja 1, Da 0.44, Ka 1, PD) at 6.9 N.m/rad, so 5 is the default.
  double sync_stiffness = 5.0;
  double sync_damping = 0.5;
  double Kc = 20.0;                 // spring mode stiffness [N.m/rad]
  double Dc = 1.0;                  // spring mode damping [N.m.s/rad]
  // Priority mode: follower pulled to the master's angle [N.m/rad]; the coupled-pair check's largest safe value
  // at the shipped impedance is 11.3 N.m/rad (the follower's admittance, Ka = 1, is soft against it).
  double follow_stiffness = 8.0;
  double follow_torque_max = 5.0;   // priority mode: bound on the follower's coupling torque [N.m]
  double dual_input_threshold = 2.0;  // both |C_mes| beyond this, opposite signs -> dual input [N.m]
};
// The allowed range of each gain (the coupling node's parameter schema) [SI].
struct CouplingGainRange {
  const char* name;
  double min, max;
  bool min_open;  // true: > min (else >= min)
  const char* unit;
};
// In the order of CouplingGains' fields; the bounds are why in coupling_law.cpp.
const std::array<CouplingGainRange, 7>& couplingGainRanges();
// Why `g` is refused, naming the field, the value and the range; std::nullopt when valid.
std::optional<std::string> checkCouplingGains(const CouplingGains& g);
// The documented rule between gains and the law's thresholds: the takeover threshold must exceed the follow
// torque limit, so a pilot resisting the follow spring does not take over by accident. std::nullopt when kept.
std::optional<std::string> checkCouplingRules(const CouplingGains& g, double takeover_threshold);

struct CouplingLawConfig {
  double sample_time = 0.001;          // update period [s], > 0
  CouplingGains gains;
  double dual_input_time = 0.1;        // condition must hold (set) / be absent (clear) this long [s], >= 0
  double dual_input_release_ratio = 0.5;  // clears below ratio * threshold (hysteresis) [-], in (0, 1]
  double takeover_threshold = 8.0;     // |C_mes| that claims priority [N.m], > 0
  double takeover_time = 0.5;          // held this long while the other yoke stays below it [s], >= 0
  double link_recovery_time = 0.2;     // both states fresh this long before the requested mode returns [s], >= 0
  double engage_time = 0.5;            // coupling torque fades in over this after a mode (re)engages [s], >= 0
  // The torque in force when the mode in force falls to independent (link loss, a tripped, disabled or faulted
  // partner, a request) is held and faded out over this, never dropped within one cycle [s], in [0, 1].
  double release_time = 0.1;
  // Live gain changes: the gains in force move toward the requested ones with alpha = 1 - exp(-T / tau), as
  // the controller moves Ja/Da/Ka (setGains() never steps a gain) [s], in [0.01, 10].
  double gain_smoothing_time = 0.2;
  // Bound on each yoke's coupling torque [N.m], in (0, 40]: whatever the law, the mode and the gains, no
  // reading of the other yoke (a sensor gone wrong before it is flagged) passes more than this (issue 18 item 12).
  double torque_max = 20.0;
};

// Why a yoke is no coupling partner (the coupling node reads it from the yoke's hw/state).
enum class PartnerHealth : std::uint8_t { kHealthy = 0, kTripped, kDisabled, kFaulted, kSensorFault };
// "healthy", "tripped", "disabled", "faulted", "sensor fault"
const char* partnerHealthName(PartnerHealth h);

// What the coupling node reads of a yoke's hw/state.
struct PartnerStatus {
  bool drive_enabled = false;   // drive_state == DRIVE_ENABLED
  bool drive_fault = false;     // drive_state == DRIVE_FAULT
  std::uint32_t fault_bits = 0;  // YokeState.fault_bits (values of YokeState.FAULT_*)
};
// Any fault bit makes a yoke no partner (issue 18 item 12): the drive's (64) or a drive fault first, then a
// trip or a stale verdict (16, 128), a sensor fault (32), then any other bit (a command timeout, a rejected or
// clamped command, a bit this code does not know); without one, a drive not enabled is disabled.
PartnerHealth partnerHealthOf(const PartnerStatus& s);

struct CouplingYokeInput {
  double theta_y = 0.0;          // [rad]
  double omega_y = 0.0;          // [rad/s]
  double torque_measured = 0.0;  // C_mes [N.m]
  bool fresh = false;            // the state is recent (the caller's staleness test) and finite
  PartnerHealth health = PartnerHealth::kHealthy;  // a tripped, disabled or faulted yoke is a lost link
};

struct CouplingOutput {
  static constexpr std::size_t kAlertSize = 128;
  double torque_pilot = 0.0;    // added to the pilot admittance input [N.m]
  double torque_copilot = 0.0;  // added to the copilot admittance input [N.m]
  CouplingMode mode = CouplingMode::kIndependent;            // in force
  CouplingMode requested_mode = CouplingMode::kIndependent;
  Priority priority = Priority::kNone;
  bool dual_input = false;
  bool link_healthy = false;
  using Alert = std::array<char, kAlertSize>;
  Alert alert{};  // NUL-terminated, "" when none
};

class CouplingLaw {
 public:
  // Throws std::invalid_argument naming the field, its value and the allowed range.
  explicit CouplingLaw(const CouplingLawConfig& config);

  // Laws (C1, C2 measured torques, th/w angles/rates; index 1 = pilot, 2 = copilot):
  //  independent: 0, 0.
  //  rigid:    tau1 = C2 + s, tau2 = C1 - s, s = sync_stiffness (th2 - th1) + sync_damping (w2 - w1).
  //  spring:   tau1 = Kc (th2 - th1) + Dc (w2 - w1), tau2 = -tau1.
  //  priority: master 0; follower clamp(follow_stiffness (th_master - th_follower), +-follow_torque_max);
  //            no master -> 0, 0. Takeover (priority mode only): a yoke with |C| > takeover_threshold for
  //            takeover_time while the other stays <= threshold takes priority; it stays until setPriority()
  //            or another takeover.
  // Whenever the mode in force changes, the torque cross-fades linearly from the one in force to the new law's,
  // over engage_time into a coupled mode and over release_time into independent: no step in either direction.
  // Link loss (either input not fresh, non-finite or not healthy): mode in force independent (the last torque
  // fades out over release_time), alert "link lost: <yoke> state stale" or "link lost: <yoke> yoke tripped"
  // (disabled, faulted); the requested mode returns after link_recovery_time of both fresh and healthy.
  CouplingOutput update(const CouplingYokeInput& pilot, const CouplingYokeInput& copilot);

  void setMode(CouplingMode mode);
  CouplingMode requestedMode() const { return requested_; }
  CouplingMode modeInForce() const { return in_force_; }
  // Returns false (and keeps the old gains) when checkCouplingGains() or checkCouplingRules() refuses them; `why`
  // gets the reason. Accepted gains are a target: the gains in force move toward it (gain_smoothing_time).
  bool setGains(const CouplingGains& gains, std::string* why = nullptr);
  const CouplingGains& gains() const { return config_.gains; }  // the target
  const CouplingGains& gainsInForce() const { return in_force_gains_; }
  void setPriority(Priority p);
  Priority priority() const { return priority_; }
  bool dualInput() const { return dual_input_; }
  bool linkHealthy() const { return link_healthy_; }
  const CouplingLawConfig& config() const { return config_; }

 private:
  void updateDualInput(double c1, double c2);
  void updateTakeover(double c1, double c2);
  void smoothGains();
  void beginTransition(CouplingMode to);
  void fade(double& t1, double& t2);
  void bound(double& t1, double& t2) const;  // clamps both to +-torque_max

  CouplingLawConfig config_;
  // Durations converted to sample counts once (>= 1 where a count must be reached).
  std::size_t recovery_needed_ = 1, dual_needed_ = 1, takeover_needed_ = 1, engage_needed_ = 0;
  CouplingMode requested_ = CouplingMode::kIndependent;
  CouplingMode in_force_ = CouplingMode::kIndependent;
  Priority priority_ = Priority::kNone;
  bool link_healthy_ = false;
  std::size_t fresh_count_ = 0;     // consecutive samples with both inputs fresh
  bool dual_input_ = false;
  std::size_t dual_count_ = 0;      // consecutive samples of the set (or, when set, of the clear) condition
  std::size_t takeover_pilot_ = 0;  // consecutive samples the pilot alone is beyond takeover_threshold
  std::size_t takeover_copilot_ = 0;
  std::size_t release_needed_ = 0;
  std::size_t fade_count_ = 0, fade_needed_ = 0;  // cross-fade progress after a change of the mode in force
  double from_pilot_ = 0.0, from_copilot_ = 0.0;  // the torques in force when it began [N.m]
  double last_pilot_ = 0.0, last_copilot_ = 0.0;  // the last torques put out [N.m]
  CouplingGains in_force_gains_;
  double gain_alpha_ = 1.0;
};

}  // namespace active_yoke
