#include "active_yoke/core/control/control_law.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {
void require(bool ok, const char* name, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << "YokeControlLaw: " << name << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

const ControlLawConfig& checked(const ControlLawConfig& c) {
  require(std::isfinite(c.sample_time) && c.sample_time > 0.0, "sample_time", c.sample_time,
          "a finite period > 0 [s]");
  require(std::isfinite(c.torque_limit) && c.torque_limit > 0.0, "torque_limit", c.torque_limit,
          "a finite number > 0 [N.m]");
  require(std::isfinite(c.fade_in_time) && c.fade_in_time >= 0.0, "fade_in_time", c.fade_in_time,
          "a finite number >= 0 [s]");
  require(std::isfinite(c.smoothing_time) && c.smoothing_time >= 0.0, "smoothing_time", c.smoothing_time,
          "a finite number >= 0 [s]");
  require(std::isfinite(c.resume_time) && c.resume_time >= 0.0, "resume_time", c.resume_time,
          "a finite number >= 0 [s]");
  require(c.enable_torque_max > 0.0, "enable_torque_max", c.enable_torque_max, "a number > 0 [N.m]");
  return c;
}

const AdmittanceParams& checked(const AdmittanceParams& p) {
  if (auto why = checkAdmittance(p)) throw std::invalid_argument("YokeControlLaw: initial impedance: " + *why);
  return p;
}

// The admittance model's parameters for the initial (felt) impedance.
AdmittanceParams internalOf(const AdmittanceParams& felt, const ControlLawConfig& c) {
  AdmittanceParams p = checked(felt);
  if (!c.compensate_yoke) return p;
  require(std::isfinite(c.yoke_inertia) && c.yoke_inertia >= 0.0, "yoke_inertia", c.yoke_inertia,
          "a finite number >= 0 [kg.m^2]");
  require(std::isfinite(c.friction_lead) && c.friction_lead >= 0.0, "friction_lead", c.friction_lead,
          "a finite number >= 0 [s]");
  if (!(felt.Ja > c.yoke_inertia)) {
    std::ostringstream os;
    os << "YokeControlLaw: initial impedance: admittance.Ja = " << felt.Ja << " kg.m^2 (felt): must be > "
       << c.yoke_inertia << " kg.m^2, the yoke inertia that yoke compensation removes (the pilot feels at least "
       << "the yoke itself); allowed range (" << c.yoke_inertia << ", inf) kg.m^2";
    throw std::invalid_argument(os.str());
  }
  p.Ja -= c.yoke_inertia;
  return p;
}

double alphaFor(double smoothing_time, double T) {
  return smoothing_time > 0.0 ? 1.0 - std::exp(-T / smoothing_time) : 1.0;
}

// One first-order filter step; snaps onto the target once within 1e-12 relative (absolute floor 1e-12 SI for a
// zero target) so that the in-force value becomes exactly the target instead of creeping forever.
double approach(double current, double target, double alpha) {
  const double next = current + alpha * (target - current);
  return std::abs(target - next) <= 1e-12 * std::max(std::abs(target), 1.0) ? target : next;
}

bool finite(double v) { return std::isfinite(v); }
}  // namespace

YokeControlLaw::YokeControlLaw(std::unique_ptr<PositionController> inner, const AdmittanceParams& initial,
                               const ControlLawConfig& config)
    : inner_(std::move(inner)),
      admittance_(checked(config).sample_time, internalOf(initial, config)),
      config_(config),
      limit_(config.torque_limit),
      target_(initial),
      in_force_(initial) {
  if (!inner_) throw std::invalid_argument("YokeControlLaw: the inner position controller is missing");
  const double Ti = inner_->sampleTime();
  if (!(std::abs(Ti - config.sample_time) <= 1e-9 * config.sample_time)) {
    std::ostringstream os;
    os << "YokeControlLaw: inner controller '" << inner_->name() << "' sample time " << Ti
       << " s differs from sample_time = " << config.sample_time << " s (must be equal within 1e-9 relative)";
    throw std::invalid_argument(os.str());
  }
  smoothing_alpha_ = alphaFor(config.smoothing_time, config.sample_time);
  if (config.compensate_yoke) {
    jc_ = config.yoke_inertia;
    double servo_lag = 0.0;
    try {
      servo_lag = servoVelocityLag(inner_->lowFrequencyGains());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("YokeControlLaw: compensate_yoke with inner controller '") +
                                  inner_->name() + "': " + e.what());
    }
    lead_ = config.friction_lead + servo_lag;
    require(std::isfinite(lead_) && lead_ >= 0.0, "compensation lead (friction_lead + servo velocity lag)", lead_,
            "a finite number >= 0 [s] (an inner law that leads the reference cannot be compensated)");
  }
  fade_step_ = config.fade_in_time > 0.0 ? config.sample_time / config.fade_in_time : 1.0;
  output_fade_step_ = config.resume_time > 0.0 ? config.sample_time / config.resume_time : 1.0;
}

const char* startResultText(StartResult r) {
  switch (r) {
    case StartResult::kStarted: return "started";
    case StartResult::kNonFinite: return "a measurement is not finite";
    case StartResult::kTorqueHeld: return "the yoke is held (|C_mes| above enable_torque_max): release it to enable";
  }
  return "?";
}

StartResult YokeControlLaw::start(double theta_y, double theta_m, double torque_measured) {
  if (!(finite(theta_y) && finite(theta_m) && finite(torque_measured))) {
    active_ = false;
    return StartResult::kNonFinite;
  }
  if (std::abs(torque_measured) > config_.enable_torque_max) {
    active_ = false;
    return StartResult::kTorqueHeld;
  }
  in_force_ = target_;
  admittance_.setParams(internal(target_));
  tare_ = config_.tare_on_start ? torque_measured : 0.0;
  fade_count_ = 0;
  fade_ = config_.fade_in_time > 0.0 ? 0.0 : 1.0;
  // The previous admittance input is taken as the one the first cycle will see (without external torque), so
  // the trapezoid does not integrate a fictitious jump from 0.
  admittance_.reset(theta_y, 0.0, fade_ * (torque_measured - tare_));
  PositionControllerInput seed;
  seed.tracking_error = 0.0;
  seed.theta_m = theta_m;
  seed.torque_measured = torque_measured;
  inner_->seed(seed);
  output_count_ = 0;
  ramp_step_ = output_fade_step_;
  resuming_ = false;
  rejected_run_ = 0;
  active_ = true;
  return StartResult::kStarted;
}

void YokeControlLaw::stop() {
  active_ = false;
  admittance_.reset();
  inner_->reset();
  fade_ = 0.0;
  fade_count_ = 0;
}

bool YokeControlLaw::setTarget(const AdmittanceParams& target) {
  if (!acceptable(target)) return false;
  target_ = target;
  return true;
}

bool YokeControlLaw::setSmoothingTime(double seconds) {
  if (!(std::isfinite(seconds) && seconds >= 0.0)) return false;
  config_.smoothing_time = seconds;
  smoothing_alpha_ = alphaFor(seconds, config_.sample_time);
  return true;
}

void YokeControlLaw::smoothTowardTarget() {
  const AdmittanceParams& now = in_force_;
  if (now.Ja == target_.Ja && now.Da == target_.Da && now.Ka == target_.Ka) return;
  AdmittanceParams next;
  next.Ja = approach(now.Ja, target_.Ja, smoothing_alpha_);
  next.Da = approach(now.Da, target_.Da, smoothing_alpha_);
  next.Ka = approach(now.Ka, target_.Ka, smoothing_alpha_);
  // A convex combination of two valid sets (each felt Ja > Jc) is valid, so this cannot be refused; the state
  // stays in physical coordinates, so the change is bumpless (theta_ref keeps theta + lead omega).
  in_force_ = next;
  admittance_.setParams(internal(next));
}

ControlLawOutput YokeControlLaw::step(const ControlLawInput& in) {
  ControlLawOutput out;
  const bool measurements_ok = finite(in.theta_y) && finite(in.theta_m) && finite(in.torque_measured);
  out.active = active_;
  if (!active_) {
    out.input_rejected = !measurements_ok || !finite(in.external_torque);
    return out;
  }
  out.fade = fade_;
  if (!measurements_ok) {
    resuming_ = true;
    ++rejected_run_;
    out.input_rejected = true;
    out.theta_ref = admittance_.theta() + lead_ * admittance_.omega();
    out.omega_ref = admittance_.omega();
    return out;  // torque 0, every state (admittance, inner, fade, smoothing) held
  }
  double external = in.external_torque;
  if (!finite(external)) {
    external = 0.0;
    out.input_rejected = true;
  }

  smoothTowardTarget();
  out.torque_input = fade_ * (in.torque_measured - tare_) + external;
  out.theta_ref = admittance_.step(out.torque_input);
  out.omega_ref = admittance_.omega();
  out.theta_ref += lead_ * out.omega_ref;  // compensation: friction and servo-lag feed-forward (0 without)
  out.tracking_error = out.theta_ref - in.theta_y;

  PositionControllerInput ci;
  ci.tracking_error = out.tracking_error;
  ci.theta_m = in.theta_m;
  ci.torque_measured = in.torque_measured;
  if (resuming_) {
    inner_->seed(ci);
    output_count_ = 0;
    // After a gap of n rejected samples the output ramps back over n samples, resume_time at most: the state is
    // off by what n samples without torque let happen, and a longer ramp would let the pilot push the weakened
    // servo further than the gap did (a 5-sample burst with the full 50 ms ramp overshot the unfaulted run by
    // 1 N.m in the monitor rostest).
    const double gap = static_cast<double>(std::max<unsigned long long>(rejected_run_, 1));
    ramp_step_ = std::max(output_fade_step_, 1.0 / gap);
    resuming_ = false;
    rejected_run_ = 0;
  }
  // Sample n (0 first) after start or recovery gets (n + 1) x the ramp step, capped at 1.
  out.output_fade = std::min(1.0, static_cast<double>(output_count_ + 1) * ramp_step_);
  if (out.output_fade < 1.0) ++output_count_;
  out.torque_command = limit_.apply(out.output_fade * inner_->update(ci), &out.saturated);

  if (fade_ < 1.0) {
    ++fade_count_;
    fade_ = std::min(1.0, static_cast<double>(fade_count_) * fade_step_);
  }
  return out;
}

}  // namespace active_yoke
