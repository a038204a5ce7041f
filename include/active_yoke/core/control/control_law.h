// One yoke's complete control law: outer admittance loop around the inner position controller (Fig. 3).
// theta_ref = Yref * (fade * (C_mes - tare) + external), C_m = limit(C_theta(theta_ref - theta_y, theta_m, C_mes)).
// Shared by the controller node and the simulator so that both run exactly the same code.
#pragma once

#include <limits>
#include <memory>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/control/position_controller.h"

namespace active_yoke {

struct ControlLawConfig {
  double sample_time = 1e-3;     // loop period [s]
  double torque_limit = 20.0;    // clamp on the commanded motor torque, gear output side [N.m]
  double fade_in_time = 0.0;     // admittance input ramps 0 -> 1 over this time after start() [s]; 0 = none
  double smoothing_time = 0.0;   // time constant of the target -> in-force impedance filter [s]; 0 = immediate
  bool tare_on_start = false;    // subtract the torque reading taken at start() from C_mes
  // The commanded torque ramps 0 -> 1 over this time after start() and after a rejected (non-finite) input, when
  // the inner controller is re-seeded, so neither an enable nor a recovery kicks the motor [s]; 0 = none.
  double resume_time = 0.0;
  // start() refuses while |C_mes| is above this: someone holds the yoke, and taring that torque would make the
  // yoke run away toward -tare on release [N.m]. It bounds the tare too.
  double enable_torque_max = std::numeric_limits<double>::infinity();
  // Yoke compensation (admittance.compensate_yoke, docs/robustness.md "What the pilot feels"): the torque sensor
  // sits between the motor and the yoke, so the pilot feels the yoke's own inertia on top of whatever Yref
  // renders, the sensor misses the friction torque f (omega_y - omega_m) = (f/k) dC_mes/dt, and the servo lags
  // a moving reference by a = servoVelocityLag() of the inner law. With compensation every Ja (target, in
  // force) is the FELT inertia: Yref runs with Ja_int = Ja - yoke_inertia, and theta_ref = theta + lead omega
  // of Yref's state, lead = friction_lead + a (a velocity feed-forward).
  bool compensate_yoke = false;
  double yoke_inertia = 0.0;     // Jy [kg.m^2], >= 0; with compensation every Ja must exceed it
  double friction_lead = 0.0;    // f / k [s], >= 0
};

enum class StartResult {
  kStarted,
  kNonFinite,    // a non-finite measurement: retry with the next sample
  kTorqueHeld,   // |C_mes| > enable_torque_max: the yoke is held; retry once it is released
};
const char* startResultText(StartResult r);

struct ControlLawInput {
  double theta_y = 0.0;          // [rad]
  double theta_m = 0.0;          // [rad]
  double torque_measured = 0.0;  // C_mes [N.m]
  double external_torque = 0.0;  // coupling torque added at the admittance input [N.m]
};

struct ControlLawOutput {
  double theta_ref = 0.0;       // [rad]
  double omega_ref = 0.0;       // [rad/s]
  double tracking_error = 0.0;  // theta_ref - theta_y [rad]
  double torque_command = 0.0;  // after the torque limit [N.m]
  double torque_input = 0.0;    // admittance input actually used [N.m]
  double fade = 0.0;            // fade-in factor in force [-]
  double output_fade = 0.0;     // ramp on the commanded torque after start() / a recovery [-]
  bool saturated = false;       // torque limit active
  bool input_rejected = false;  // a non-finite measurement: command forced to 0, states held
  bool active = false;          // false before start() and after stop(): command is 0
};

class YokeControlLaw {
 public:
  // Throws std::invalid_argument (naming the parameter) on a bad config or initial impedance, or when the
  // inner controller's sample time differs from config.sample_time.
  YokeControlLaw(std::unique_ptr<PositionController> inner, const AdmittanceParams& initial,
                 const ControlLawConfig& config);

  // Bumpless enable: theta_ref and omega_ref seeded from the measured theta_y (omega 0), inner controller
  // seeded with zero tracking error, torque offset tared (if configured), fade-in restarted, target impedance
  // put in force at once (the states are re-seeded, so there is nothing to smooth), output fade restarted. A
  // non-finite measurement or a held yoke refuses the start: the law stays inactive. Allocation-free.
  StartResult start(double theta_y, double theta_m, double torque_measured);
  // Hold: states reset, command 0 until the next start().
  void stop();
  bool active() const { return active_; }

  // One control cycle. Real-time safe: no allocation, no locks, no logging, no exceptions.
  // Order: in-force impedance moves one filter step toward the target, admittance steps with
  // fade * (C_mes - tare) + external, inner controller sees (theta_ref - theta_y, theta_m, raw C_mes), limit.
  // fade used in cycle n after start() is min(1, n T / fade_in_time) (n = 0 first). A non-finite theta_y,
  // theta_m or C_mes: torque 0, input_rejected, nothing advances (admittance, inner, fade, smoothing); the first
  // finite sample after it re-seeds the inner controller at that sample and restarts the output fade, so the
  // gap's change of theta_m is not differentiated as one sample.
  // A non-finite external torque counts as 0 and sets input_rejected; the cycle runs.
  ControlLawOutput step(const ControlLawInput& in);

  // New requested impedance (felt Ja with compensation, which must then exceed yoke_inertia); the loop moves toward it with the rate-independent first-order filter
  // alpha = 1 - exp(-T / smoothing_time), snapping onto it within 1e-12 relative (absolute floor 1e-12 SI
  // for a zero target). Returns false (target unchanged) if checkAdmittance() fails (that path allocates the
  // message string, the accepting path does not).
  bool setTarget(const AdmittanceParams& target);
  // Negative or non-finite values are refused (returns false).
  bool setSmoothingTime(double seconds);
  void setAdmittanceMode(AdmittanceMode mode) { admittance_.setMode(mode); }
  // A force law in place of the admittance's Da omega + Ka theta (core/feel's FeelSystem); Ja stays the one in
  // force (felt, with compensation). nullptr restores the linear admittance. Not owned.
  void setForceLaw(const AdmittanceForce* law) { admittance_.setForceLaw(law); }
  const AdmittanceModel& admittance() const { return admittance_; }

  const AdmittanceParams& target() const { return target_; }
  // The impedance in force as set (felt Ja with compensation); the admittance model runs internalInForce().
  const AdmittanceParams& inForce() const { return in_force_; }
  const AdmittanceParams& internalInForce() const { return admittance_.params(); }
  double compensationLead() const { return lead_; }  // [s], 0 without compensation
  const PositionController& inner() const { return *inner_; }
  const ControlLawConfig& config() const { return config_; }
  double tare() const { return tare_; }

 private:
  std::unique_ptr<PositionController> inner_;
  AdmittanceModel admittance_;
  ControlLawConfig config_;
  TorqueLimit limit_;
  AdmittanceParams target_;
  AdmittanceParams in_force_;       // felt (= internal without compensation)
  double jc_ = 0.0;                 // inertia removed from every Ja [kg.m^2]
  double lead_ = 0.0;               // theta_ref = theta + lead_ omega [s]
  double smoothing_alpha_ = 1.0;
  double tare_ = 0.0;
  double fade_ = 0.0;
  double fade_step_ = 1.0;          // fade increment per sample [-]
  unsigned long long fade_count_ = 0;  // samples since start(): fade = min(1, count * fade_step_), no drift
  double output_fade_step_ = 1.0;      // output ramp increment per sample after start() [-]
  double ramp_step_ = 1.0;             // the ramp in use: output_fade_step_, or a shorter one after a gap [-]
  unsigned long long output_count_ = 0;  // samples since start() or the last recovery
  bool resuming_ = false;              // the previous sample was rejected
  unsigned long long rejected_run_ = 0;  // consecutive rejected samples (the gap being recovered from)
  bool active_ = false;

  void smoothTowardTarget();
  AdmittanceParams internal(const AdmittanceParams& felt) const { return {felt.Ja - jc_, felt.Da, felt.Ka}; }
  bool acceptable(const AdmittanceParams& felt) const { return !checkAdmittance(felt) && felt.Ja > jc_; }
};

}  // namespace active_yoke
