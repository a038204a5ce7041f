#include "active_yoke/core/feel/q_schedule.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace active_yoke {

std::optional<std::string> checkSchedule(const QScheduleConfig& c) {
  std::ostringstream os;
  if (c.count > kMaxSchedulePoints) {
    os << "schedule.points: " << c.count << " points: must be at most " << kMaxSchedulePoints;
    return os.str();
  }
  if (!(std::isfinite(c.filter_time) && c.filter_time > 0.0)) {
    os << "schedule.filter_time = " << c.filter_time << ": must be a finite number > 0 [s]";
    return os.str();
  }
  if (!(std::isfinite(c.q_default) && c.q_default >= 0.0)) {
    os << "schedule.q_default = " << c.q_default << ": must be a finite number >= 0 [Pa]";
    return os.str();
  }
  for (std::size_t i = 0; i < c.count; ++i) {
    const QSchedulePoint& p = c.points[i];
    const double lo = i == 0 ? 0.0 : c.points[i - 1].q;
    if (!(std::isfinite(p.q) && (i == 0 ? p.q >= 0.0 : p.q > lo))) {
      os << "schedule.points[" << i << "].q = " << p.q << ": must be a finite number " << (i == 0 ? ">= " : "> ")
         << lo << " [Pa] (increasing)";
      return os.str();
    }
    if (!(std::isfinite(p.gradient_scale) && p.gradient_scale > 0.0)) {
      os << "schedule.points[" << i << "].gradient_scale = " << p.gradient_scale << ": must be a finite number > 0 [-]";
      return os.str();
    }
    if (!(std::isfinite(p.damping_scale) && p.damping_scale > 0.0)) {
      os << "schedule.points[" << i << "].damping_scale = " << p.damping_scale << ": must be a finite number > 0 [-]";
      return os.str();
    }
  }
  return std::nullopt;
}

QScales scheduleAt(const QScheduleConfig& c, double q) {
  if (c.count == 0) return {};
  const auto& p = c.points;
  if (q <= p[0].q) return {p[0].gradient_scale, p[0].damping_scale};
  for (std::size_t i = 1; i < c.count; ++i) {
    if (q <= p[i].q) {
      const double w = (q - p[i - 1].q) / (p[i].q - p[i - 1].q);
      return {p[i - 1].gradient_scale + w * (p[i].gradient_scale - p[i - 1].gradient_scale),
              p[i - 1].damping_scale + w * (p[i].damping_scale - p[i - 1].damping_scale)};
    }
  }
  return {p[c.count - 1].gradient_scale, p[c.count - 1].damping_scale};
}

QScales scheduleMin(const QScheduleConfig& c) {
  if (c.count == 0) return {};
  QScales s{c.points[0].gradient_scale, c.points[0].damping_scale};
  for (std::size_t i = 1; i < c.count; ++i) {
    s.gradient = std::min(s.gradient, c.points[i].gradient_scale);
    s.damping = std::min(s.damping, c.points[i].damping_scale);
  }
  return s;
}

QScales scheduleMax(const QScheduleConfig& c) {
  if (c.count == 0) return {};
  QScales s{c.points[0].gradient_scale, c.points[0].damping_scale};
  for (std::size_t i = 1; i < c.count; ++i) {
    s.gradient = std::max(s.gradient, c.points[i].gradient_scale);
    s.damping = std::max(s.damping, c.points[i].damping_scale);
  }
  return s;
}

void QSchedule::update(double dt, double q) {
  if (!std::isfinite(q)) return;
  q_ += (1.0 - std::exp(-dt / c_.filter_time)) * (std::max(q, 0.0) - q_);
}

}  // namespace active_yoke
