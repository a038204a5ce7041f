#include "active_yoke/core/feel/force_gradient.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace active_yoke {

ForceGradientSpec linearGradient(double slope) {
  ForceGradientSpec s;
  s.positive.count = 1;
  s.positive.segments[0] = {1.0, slope};
  s.negative.count = 1;
  s.negative.segments[0] = {-1.0, slope};
  return s;
}

namespace {
std::optional<std::string> checkSide(const GradientSide& side, const char* name, double sign) {
  std::ostringstream os;
  if (side.count < 1 || side.count > kMaxGradientSegments) {
    os << "force.gradient." << name << ": " << side.count << " segments: must be 1.." << kMaxGradientSegments;
    return os.str();
  }
  double previous = 0.0;
  for (std::size_t i = 0; i < side.count; ++i) {
    const GradientSegment& s = side.segments[i];
    if (!(std::isfinite(s.to) && sign * s.to > sign * previous)) {
      os << "force.gradient." << name << "[" << i << "].to = " << s.to << ": must be a finite number "
         << (sign > 0 ? "> " : "< ") << previous << " [rad] (breakpoints move away from the neutral)";
      return os.str();
    }
    if (!(std::isfinite(s.slope) && s.slope >= 0.0)) {
      os << "force.gradient." << name << "[" << i << "].slope = " << s.slope
         << ": must be a finite number >= 0 [N.m/rad]";
      return os.str();
    }
    previous = s.to;
  }
  return std::nullopt;
}

void evaluateSide(const GradientSide& side, double x, double* force, double* stiffness) {
  // x >= 0 in the side's own sense (|deflection|); breakpoints |to|.
  double f = 0.0, start = 0.0;
  for (std::size_t i = 0; i < side.count; ++i) {
    const double end = std::abs(side.segments[i].to);
    const double slope = side.segments[i].slope;
    if (x <= end || i + 1 == side.count) {
      *force = f + slope * (x - start);
      *stiffness = slope;
      return;
    }
    f += slope * (end - start);
    start = end;
  }
  *force = 0.0;
  *stiffness = 0.0;
}
}  // namespace

std::optional<std::string> checkGradient(const ForceGradientSpec& spec) {
  if (auto why = checkSide(spec.positive, "positive", 1.0)) return why;
  return checkSide(spec.negative, "negative", -1.0);
}

void evaluateGradient(const ForceGradientSpec& spec, double x, double* force, double* stiffness) {
  if (x >= 0.0) {
    evaluateSide(spec.positive, x, force, stiffness);
  } else {
    evaluateSide(spec.negative, -x, force, stiffness);
    *force = -*force;
  }
}

double minGradientSlope(const ForceGradientSpec& spec) {
  double m = spec.positive.segments[0].slope;
  for (std::size_t i = 0; i < spec.positive.count; ++i) m = std::min(m, spec.positive.segments[i].slope);
  for (std::size_t i = 0; i < spec.negative.count; ++i) m = std::min(m, spec.negative.segments[i].slope);
  return m;
}

double maxGradientSlope(const ForceGradientSpec& spec) {
  double m = spec.positive.segments[0].slope;
  for (std::size_t i = 0; i < spec.positive.count; ++i) m = std::max(m, spec.positive.segments[i].slope);
  for (std::size_t i = 0; i < spec.negative.count; ++i) m = std::max(m, spec.negative.segments[i].slope);
  return m;
}

}  // namespace active_yoke
