// The force gradient: a piecewise-linear force against deflection from the neutral, each side its own list of
// segments (so it may be asymmetric), the last slope extrapolated beyond the last breakpoint. F(0) = 0 and F is
// continuous; a q schedule scales it as a whole. Fixed storage: evaluation is allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace active_yoke {

struct GradientSegment {
  double to = 0.0;     // deflection where the segment ends (> 0 on the positive side, < 0 on the negative) [rad]
  double slope = 0.0;  // force gradient over the segment [N.m/rad], >= 0
};

constexpr std::size_t kMaxGradientSegments = 8;

struct GradientSide {
  std::array<GradientSegment, kMaxGradientSegments> segments{};
  std::size_t count = 0;
};

struct ForceGradientSpec {
  GradientSide positive;  // theta > neutral; breakpoints strictly increasing
  GradientSide negative;  // theta < neutral; breakpoints strictly decreasing
};

// A linear gradient of `slope` [N.m/rad] on both sides.
ForceGradientSpec linearGradient(double slope);

// Why the spec is unusable (count 0 or above the maximum, a breakpoint on the wrong side or out of order, a
// negative or non-finite slope), naming the side, the segment, the value and the allowed range.
std::optional<std::string> checkGradient(const ForceGradientSpec& spec);

// Force [N.m] (opposing the deflection) and its local slope [N.m/rad] at deflection x [rad], unscaled.
void evaluateGradient(const ForceGradientSpec& spec, double x, double* force, double* stiffness);

// The smallest and largest slope any segment presents [N.m/rad].
double minGradientSlope(const ForceGradientSpec& spec);
double maxGradientSlope(const ForceGradientSpec& spec);

}  // namespace active_yoke
