#include "active_yoke/core/feel/feel_runtime.h"

#include <cmath>
#include <limits>

namespace active_yoke {
namespace {
bool unitInterval(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }
}  // namespace

const char* checkFlightStateSample(const FlightStateSample& s) {
  if (!std::isfinite(s.stamp)) return "non-finite stamp";
  if (!(std::isfinite(s.dynamic_pressure) && s.dynamic_pressure >= 0.0))
    return "dynamic_pressure must be a finite number >= 0 [Pa]";
  if (!unitInterval(s.buffet)) return "buffet must be a finite number in [0, 1]";
  if (!unitInterval(s.ground_roll)) return "ground_roll must be a finite number in [0, 1]";
  return nullptr;
}

const char* checkAutopilotSample(const AutopilotSample& s) {
  if (!std::isfinite(s.stamp)) return "non-finite stamp";
  if (!std::isfinite(s.position)) return "position must be a finite number [rad]";
  return nullptr;
}

const char* checkTrimSample(const TrimSample& s) {
  if (!std::isfinite(s.stamp)) return "non-finite stamp";
  const int c = static_cast<int>(s.trim.command);
  if (c < -1 || c > 1) return "command must be UP (1), NONE (0) or DOWN (-1)";
  if (s.trim.has_target && !std::isfinite(s.trim.target)) return "target must be a finite number [rad]";
  return nullptr;
}

FeelRuntime::FeelRuntime(const FeelProfile& profile, const FeelProfile& safe, const FeelSystemConfig& config)
    : system_(profile, safe, config) {}

const char* FeelRuntime::offerFlightState(const FlightStateSample& s) {
  if (const char* why = checkFlightStateSample(s)) {
    refused_flight_.fetch_add(1, std::memory_order_relaxed);
    return why;
  }
  flight_box_.write(s);
  have_flight_.store(true, std::memory_order_release);
  return nullptr;
}

const char* FeelRuntime::offerAutopilot(const AutopilotSample& s) {
  if (const char* why = checkAutopilotSample(s)) {
    refused_autopilot_.fetch_add(1, std::memory_order_relaxed);
    return why;
  }
  autopilot_box_.write(s);
  have_autopilot_.store(true, std::memory_order_release);
  return nullptr;
}

const char* FeelRuntime::offerTrim(const TrimSample& s) {
  if (const char* why = checkTrimSample(s)) {
    refused_trim_.fetch_add(1, std::memory_order_relaxed);
    return why;
  }
  trim_box_.write(s);
  have_trim_.store(true, std::memory_order_release);
  return nullptr;
}

void FeelRuntime::requestProfile(const FeelProfile& profile) {
  ProfileRequest r;
  r.serial = request_serial_.fetch_add(1) + 1;
  r.profile = profile;
  profile_box_.write(r);
}

void FeelRuntime::update(double t, double theta, double pilot_force) {
  // The newest of each group (a box never written holds its default: the group stays "never received").
  if (have_flight_.load(std::memory_order_acquire)) {
    const FlightStateSample& f = flight_box_.latest();
    inputs_.flight_stamp = f.stamp;
    inputs_.dynamic_pressure = f.dynamic_pressure;
    inputs_.stall_warning = f.stall_warning;
    inputs_.on_ground = f.on_ground;
    inputs_.buffet = f.buffet;
    inputs_.ground_roll = f.ground_roll;
  }
  if (have_autopilot_.load(std::memory_order_acquire)) {
    const AutopilotSample& a = autopilot_box_.latest();
    inputs_.autopilot_stamp = a.stamp;
    inputs_.autopilot_engaged = a.engaged;
    inputs_.autopilot_position = a.position;
  }
  if (have_trim_.load(std::memory_order_acquire)) {
    const TrimSample& s = trim_box_.latest();
    inputs_.trim_stamp = s.stamp;
    inputs_.trim = s.trim;
  }
  const ProfileRequest& r = profile_box_.latest();
  if (r.serial != applied_serial_) {
    applied_serial_ = r.serial;
    if (!system_.select(r.profile)) switches_.fetch_add(1, std::memory_order_relaxed);
  }
  system_.update(t, inputs_, theta, std::isfinite(pilot_force) ? pilot_force : 0.0);
}

}  // namespace active_yoke
