#include "active_yoke/core/safety/safety_monitor.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace {

[[noreturn]] void refuse(const char* field, double value, const std::string& range) {
  std::ostringstream os;
  os << "SafetyMonitorConfig." << field << " = " << value << ": must be " << range;
  throw std::invalid_argument(os.str());
}

void requirePositive(const char* field, double v, const char* unit) {
  if (!std::isfinite(v) || v <= 0.0) refuse(field, v, std::string("finite and > 0 [") + unit + "]");
}

SafetyMonitorConfig withSampleTime(SafetyMonitorConfig c) {
  requirePositive("sample_time", c.sample_time, "s");
  c.current.sample_time = c.sample_time;
  c.oscillation.sample_time = c.sample_time;
  c.plausibility.sample_time = c.sample_time;
  return c;
}

// A non-finite measurement that the hardware flags as a sensor fault (a dropout it knows of: the control law
// outputs zero torque on it) is that sensor fault, tolerated for sensor_fault_time like any other; a non-finite
// value the hardware does not account for means the chain itself is broken and trips at once.
const char* firstNonFinite(const YokeSample& s) {
  if (!std::isfinite(s.t)) return "t";
  if (!std::isfinite(s.motor_current)) return "motor_current";
  if (s.sensor_fault) return nullptr;
  if (!std::isfinite(s.theta_y)) return "theta_y";
  if (!std::isfinite(s.theta_m)) return "theta_m";
  if (!std::isfinite(s.omega_y)) return "omega_y";
  if (!std::isfinite(s.torque_measured)) return "torque_measured";
  return nullptr;
}

}  // namespace

const char* tripReasonName(TripReason reason) {
  switch (reason) {
    case TripReason::kNone: return "none";
    case TripReason::kPeakCurrent: return "peak_current";
    case TripReason::kI2t: return "i2t";
    case TripReason::kTorqueOverload: return "torque_overload";
    case TripReason::kPositionLimit: return "position_limit";
    case TripReason::kVelocityLimit: return "velocity_limit";
    case TripReason::kStaleState: return "stale_state";
    case TripReason::kDeadlineMiss: return "deadline_miss";
    case TripReason::kInstability: return "instability";
    case TripReason::kNonFinite: return "nonfinite";
    case TripReason::kDriveFault: return "drive_fault";
    case TripReason::kSensorFault: return "sensor_fault";
  }
  return "unknown";
}

SafetyMonitor::SafetyMonitor(const SafetyMonitorConfig& config)
    : config_(withSampleTime(config)),
      current_(config_.current),
      oscillation_(config_.oscillation),
      plausibility_(config_.plausibility) {
  requirePositive("torque_sensor_max", config_.torque_sensor_max, "N.m");
  requirePositive("theta_max", config_.theta_max, "rad");
  requirePositive("omega_max", config_.omega_max, "rad/s");
  requirePositive("state_timeout", config_.state_timeout, "s");
  if (config_.deadline_miss_cycles < 0) refuse("deadline_miss_cycles", config_.deadline_miss_cycles, ">= 0 [cycles]");
  if (!std::isfinite(config_.sensor_fault_time) || config_.sensor_fault_time < 0.0)
    refuse("sensor_fault_time", config_.sensor_fault_time, "finite and >= 0 [s]");
  if (!std::isfinite(config_.rearm_i2t_fraction) || config_.rearm_i2t_fraction <= 0.0 ||
      config_.rearm_i2t_fraction > 1.0)
    refuse("rearm_i2t_fraction", config_.rearm_i2t_fraction, "in (0, 1] [-]");
  if (!std::isfinite(config_.rearm_oscillation_level) || config_.rearm_oscillation_level <= 0.0 ||
      config_.rearm_oscillation_level > 1.0)
    refuse("rearm_oscillation_level", config_.rearm_oscillation_level, "in (0, 1] [-]");
}

TripReason SafetyMonitor::activeCondition(const YokeSample& s, bool for_reset, char* text, std::size_t n) const {
  const char* still = for_reset ? "still " : "";
  if (const char* field = firstNonFinite(s)) {
    if (text) std::snprintf(text, n, "non-finite %s in the hardware state", field);
    return TripReason::kNonFinite;
  }
  if (s.drive_fault) {
    if (text) std::snprintf(text, n, "the drive %sreports a fault (cycle %" PRIu64 ")", still, s.cycle);
    return TripReason::kDriveFault;
  }
  // (1e-9 s: t is k T in floating point, and "10 ms" must mean 10 cycles at 1 kHz.)
  if (s.sensor_fault && (for_reset || s.t - sensor_fault_since_ >= config_.sensor_fault_time - 1e-9)) {
    if (text)
      std::snprintf(text, n, "the hardware %sflags a sensor fault (for %.3f s, limit %.3f s)", still,
                    s.t - sensor_fault_since_, config_.sensor_fault_time);
    return TripReason::kSensorFault;
  }
  {
    const SensorPlausibility& p = plausibility_;
    const SensorPlausibilityConfig& pc = p.config();
    const bool frozen = for_reset ? (p.frozenTime() >= pc.frozen_time - 1e-9 && p.frozenMotorTravel() > pc.frozen_travel)
                                  : plausibility_verdict_ == SensorPlausibility::Verdict::kFrozenThetaY;
    const bool inconsistent =
        for_reset ? !p.consistentNow() : plausibility_verdict_ == SensorPlausibility::Verdict::kInconsistent;
    if (frozen) {
      if (text)
        std::snprintf(text, n,
                      "implausible sensors: theta_y %sfrozen at %.5f rad for %.3f s while theta_m moved %.4f rad "
                      "(limits %.3f s, %.4f rad)",
                      still, s.theta_y, p.frozenTime(), p.frozenMotorTravel(), pc.frozen_time, pc.frozen_travel);
      return TripReason::kSensorFault;
    }
    if (inconsistent) {
      if (text)
        std::snprintf(text, n,
                      "implausible sensors: C_mes %.2f N.m %sdisagrees with k (theta_y - theta_m) = %.2f N.m by %.2f "
                      "N.m beyond its start-up offset (allowed %.2f N.m, for %.3f s, limit %.3f s)",
                      s.torque_measured, still, pc.stiffness * (s.theta_y - s.theta_m), p.deviation(), p.allowance(),
                      p.outOfToleranceTime(), pc.time);
      return TripReason::kSensorFault;
    }
  }
  const CurrentMonitorConfig& cc = config_.current;
  if (for_reset ? current_.aboveLimit() : current_.peakExceeded()) {
    if (text)
      std::snprintf(text, n, "motor current %.1f A %sabove peak limit %.1f A for %.3f s (tolerance %.3f s)",
                    current_.lastCurrent(), still, cc.peak_current, current_.overPeakTime(), cc.peak_tolerance_time);
    return TripReason::kPeakCurrent;
  }
  if (for_reset ? current_.i2tFraction() >= config_.rearm_i2t_fraction : current_.i2tExceeded()) {
    if (text)
      std::snprintf(text, n,
                    "I2t thermal model at %.0f %% of its trip level%s (motor current %.1f A, RMS %.1f A, "
                    "continuous limit %.1f A, time constant %.2f s)",
                    100.0 * current_.i2tFraction(), for_reset ? ", re-arm needs less" : "", current_.lastCurrent(),
                    current_.rms(), cc.continuous_current, cc.i2t_time_constant);
    return TripReason::kI2t;
  }
  if (std::fabs(s.torque_measured) > config_.torque_sensor_max) {
    if (text)
      std::snprintf(text, n, "torque sensor reads %.2f N.m, %sbeyond its %.2f N.m range", s.torque_measured, still,
                    config_.torque_sensor_max);
    return TripReason::kTorqueOverload;
  }
  if (std::fabs(s.theta_y) > config_.theta_max) {
    if (text)
      std::snprintf(text, n, "yoke angle %.3f rad %sbeyond limit %.3f rad", s.theta_y, still, config_.theta_max);
    return TripReason::kPositionLimit;
  }
  if (std::fabs(s.omega_y) > config_.omega_max) {
    if (text)
      std::snprintf(text, n, "yoke rate %.2f rad/s %sbeyond limit %.2f rad/s", s.omega_y, still, config_.omega_max);
    return TripReason::kVelocityLimit;
  }
  if (missed_commands_ > config_.deadline_miss_cycles) {
    if (text)
      std::snprintf(text, n, "%d consecutive cycles without a command (limit %d)", missed_commands_,
                    config_.deadline_miss_cycles);
    return TripReason::kDeadlineMiss;
  }
  if (config_.instability_enabled) {
    const OscillationDetectorConfig& oc = config_.oscillation;
    const bool active = for_reset ? (oscillation_.tripped() || oscillation_.level() >= config_.rearm_oscillation_level)
                                  : oscillation_.tripped();
    if (active) {
      if (text) {
        if (!for_reset && !oscillation_.levelTripped())
          std::snprintf(text, n,
                        "pilot-device oscillation growing: %.2f-%.0f Hz yoke-rate energy x%.2f per %.3f s window, "
                        "RMS %.2f rad/s (trip threshold %.2f rad/s)",
                        oc.band_low_hz, oc.band_high_hz, oscillation_.growthRatio(), oc.window,
                        oscillation_.bandRms(), oc.rms_threshold);
        else
          std::snprintf(text, n,
                        "pilot-device oscillation: %.2f-%.0f Hz yoke-rate RMS %.2f rad/s %s(%.2f x threshold %.2f rad/s)",
                        oc.band_low_hz, oc.band_high_hz, oscillation_.bandRms(), for_reset ? "still high " : "",
                        oscillation_.level(), oc.rms_threshold);
      }
      return TripReason::kInstability;
    }
  }
  return TripReason::kNone;
}

void SafetyMonitor::latch(TripReason reason, std::uint64_t cycle, double t) {
  reason_ = reason;
  trip_cycle_ = cycle;
  trip_time_ = t;
}

bool SafetyMonitor::update(const YokeSample& s) {
  if (has_sample_ && !new_run_ && s.cycle <= last_.cycle) return tripped();
  // Periods since the previous sample: a gap's cycles heat the motor too.
  const std::uint64_t periods =
      has_sample_ && !new_run_ ? std::min<std::uint64_t>(s.cycle - last_.cycle, 1000000) : 1;
  new_run_ = false;
  has_sample_ = true;
  clock_started_ = true;
  if (std::isfinite(s.t)) last_t_ = s.t;
  if (s.command_received) missed_commands_ = 0;
  else if (missed_commands_ < 1000000000) ++missed_commands_;
  if (s.sensor_fault && !sensor_fault_active_) sensor_fault_since_ = s.t;
  sensor_fault_active_ = s.sensor_fault;
  current_.update(s.motor_current, periods);
  oscillation_.update(s.omega_y);
  plausibility_verdict_ = s.sensor_fault ? SensorPlausibility::Verdict::kPlausible
                                         : plausibility_.update(s.theta_y, s.theta_m, s.torque_measured, s.omega_y,
                                                                static_cast<unsigned long>(periods));
  last_ = s;
  if (!tripped()) {
    const TripReason r = activeCondition(s, false, detail_, kTextSize);
    if (r != TripReason::kNone) latch(r, s.cycle, s.t);
  }
  return tripped();
}

bool SafetyMonitor::checkStale(double now) {
  if (!std::isfinite(now)) return tripped();
  if (!clock_started_) {
    clock_started_ = true;
    last_t_ = now;
    return tripped();
  }
  const double age = now - last_t_;
  if (!tripped() && age > config_.state_timeout) {
    if (has_sample_)
      std::snprintf(detail_, kTextSize, "no hardware state for %.3f s (timeout %.3f s, last cycle %" PRIu64 ")", age,
                    config_.state_timeout, last_.cycle);
    else
      std::snprintf(detail_, kTextSize, "no hardware state received in %.3f s (timeout %.3f s)", age,
                    config_.state_timeout);
    latch(TripReason::kStaleState, last_.cycle, now);
  }
  return tripped();
}

bool SafetyMonitor::reset(double now) {
  refusal_[0] = '\0';
  if (!tripped()) return true;
  if (!has_sample_ || !std::isfinite(now) || now - last_t_ > config_.state_timeout) {
    if (has_sample_)
      std::snprintf(refusal_, kTextSize, "cannot reset: hardware state is %.3f s old (timeout %.3f s)", now - last_t_,
                    config_.state_timeout);
    else
      std::snprintf(refusal_, kTextSize, "cannot reset: no hardware state received yet");
    return false;
  }
  char why[kTextSize - 48];  // leaves room for the "cannot reset (...)" prefix
  const TripReason r = activeCondition(last_, true, why, sizeof why);
  if (r != TripReason::kNone) {
    std::snprintf(refusal_, kTextSize, "cannot reset (%s): %s", tripReasonName(r), why);
    return false;
  }
  reason_ = TripReason::kNone;
  trip_cycle_ = 0;
  trip_time_ = 0.0;
  detail_[0] = '\0';
  return true;
}

}  // namespace active_yoke
