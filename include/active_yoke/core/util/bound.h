// An allowed interval of a number and the phrase that names it in error messages ("a finite number in
// [0.02, 10]"), so that the YAML loader and the live checks of the control path word a refusal alike.
#pragma once

#include <limits>
#include <string>

namespace active_yoke {

// Allowed interval of a number; describe() gives the "a finite number > 0" phrase of the messages.
struct Bound {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_strict = false;
  bool hi_strict = false;
  bool contains(double v) const;
  std::string describe() const;
};
Bound anyNumber();
Bound positive();              // > 0
Bound nonNegative();           // >= 0
Bound atLeast(double lo);      // >= lo
Bound closed(double lo, double hi);  // [lo, hi]

std::string formatNumber(double v);

// "<name> = <v>: must be <bound> [<unit>]" when v is outside b, std::nullopt-like empty string otherwise.
std::string boundViolation(const std::string& name, double v, const Bound& b, const std::string& unit);

}  // namespace active_yoke
