#include "active_yoke/core/flightgear/flight_link.h"

#include <cmath>
#include <stdexcept>

#include "active_yoke/core/util/bound.h"

namespace active_yoke {
namespace flightgear {

std::string validateFlightLinkConfig(const FlightLinkConfig& c) {
  struct Check { const char* name; double v; Bound b; const char* unit; };
  const Check checks[] = {
      {"stale_time", c.stale_time, closed(0.05, 30.0), "s"},
      {"smoothing_time", c.smoothing_time, closed(0.0, 10.0), "s"},
      {"override_release_time", c.override_release_time, closed(0.05, 10.0), "s"},
      {"override_hold_time", c.override_hold_time, closed(0.0, 30.0), "s"},
      {"travel", c.axis.travel, closed(0.01, 1.6), "rad"},
  };
  for (const Check& k : checks) {
    const std::string m = boundViolation(k.name, k.v, k.b, k.unit);
    if (!m.empty()) return m;
  }
  if (c.axis.pull_sign != 1.0 && c.axis.pull_sign != -1.0) {
    return "pull_sign = " + formatNumber(c.axis.pull_sign) + ": must be 1 or -1";
  }
  return "";
}

const char* linkStatusName(LinkStatus s) {
  switch (s) {
    case LinkStatus::kNeverSeen: return "never seen";
    case LinkStatus::kLive: return "live";
    case LinkStatus::kPaused: return "paused";
    case LinkStatus::kStale: return "stale";
  }
  return "?";
}

FlightLink::FlightLink(const FlightLinkConfig& config) : c_(config) {
  const std::string error = validateFlightLinkConfig(config);
  if (!error.empty()) throw std::invalid_argument("flightgear: " + error);
}

void FlightLink::onState(double t, const FlightState& s) {
  if (overriding_) {
    if (overrideOver(t)) {
      overriding_ = false;  // released and seen off for the hold: an engagement from now on is the pilot's own
    } else if (s.ap_pitch) {
      if (ap_off_since_ >= 0.0) ++counters_.reassertions;  // it was off and came back by itself
      ap_off_since_ = -1.0;
    } else if (ap_off_since_ < 0.0) {
      ap_off_since_ = t;
    }
  }
  if (!s.ap_pitch) ap_filter_started_ = false;  // the next engagement starts its filter at its own target
  last_ = s;
  last_rx_ = t;
  seen_ = true;
  ++counters_.states;
}

LinkStatus FlightLink::status(double t) const {
  if (!seen_) return LinkStatus::kNeverSeen;
  if (t - last_rx_ > c_.stale_time) return LinkStatus::kStale;
  if (last_.paused) return LinkStatus::kPaused;
  return LinkStatus::kLive;
}

FeelInputs FlightLink::update(double t) {
  if (overriding_ && overrideOver(t)) overriding_ = false;
  FeelInputs out;
  out.status = status(t);
  const bool live = out.status == LinkStatus::kLive;
  if (was_live_ && out.status == LinkStatus::kStale) ++counters_.stale_events;
  was_live_ = live;
  if (!live) {
    // The filters start again from the first datagram after the gap: the feel fades back in on its side.
    filters_started_ = false;
    ap_filter_started_ = false;
    return out;
  }
  const double trim = last_.has_trim ? last_.elevator_trim : 0.0;
  const double trim_theta = c_.axis.thetaFor(0.0, trim);
  const double ap_theta = c_.axis.thetaFor(last_.elevator, trim);
  if (!filters_started_) {
    filters_started_ = true;
    t_filter_ = t;
    airspeed_f_ = last_.airspeed;
    q_f_ = last_.q;
    trim_theta_f_ = trim_theta;
  }
  if (last_.ap_pitch && !ap_filter_started_) {
    ap_filter_started_ = true;
    ap_theta_f_ = ap_theta;
  }
  const double dt = t - t_filter_;
  t_filter_ = t;
  const double a = (c_.smoothing_time <= 0.0 || dt < 0.0) ? 1.0 : 1.0 - std::exp(-dt / c_.smoothing_time);
  airspeed_f_ += a * (last_.airspeed - airspeed_f_);
  q_f_ += a * (last_.q - q_f_);
  trim_theta_f_ += a * (trim_theta - trim_theta_f_);
  if (last_.ap_pitch) ap_theta_f_ += a * (ap_theta - ap_theta_f_);

  out.airspeed = airspeed_f_;
  out.q = q_f_;
  out.stall_warning = last_.stall_warning;
  out.on_ground = last_.on_ground;
  out.ap_pitch = last_.ap_pitch && !sendAutopilotRelease(t);
  out.ap_theta = ap_theta_f_;
  out.trim_theta = trim_theta_f_;
  return out;
}

bool FlightLink::elevatorToSend(double t, double theta, double* elevator) const {
  if (!seen_ || !std::isfinite(theta)) return false;
  if (last_.ap_pitch && !sendAutopilotRelease(t)) return false;  // the autopilot owns the axis
  *elevator = c_.axis.elevatorFor(theta, last_.has_trim ? last_.elevator_trim : 0.0);
  return true;
}

void FlightLink::onPilotOverride(double t) {
  overriding_ = true;
  override_until_ = t + c_.override_release_time;
  ap_off_since_ = (seen_ && !last_.ap_pitch) ? t : -1.0;
  ++counters_.overrides;
}

bool FlightLink::overrideOver(double t) const {
  return t > override_until_ && ap_off_since_ >= 0.0 && t - ap_off_since_ >= c_.override_hold_time;
}

bool FlightLink::sendAutopilotRelease(double t) const { return overriding_ && !overrideOver(t); }

}  // namespace flightgear
}  // namespace active_yoke
