#include "active_yoke/core/util/bound.h"

#include <cmath>
#include <sstream>

namespace active_yoke {

bool Bound::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_strict ? !(v > lo) : !(v >= lo)) return false;
  if (hi_strict ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Bound::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string s = "a finite number";
  if (has_lo && has_hi) {
    s += std::string(" in ") + (lo_strict ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
         (hi_strict ? ")" : "]");
  } else if (has_lo) {
    s += std::string(lo_strict ? " > " : " >= ") + formatNumber(lo);
  } else if (has_hi) {
    s += std::string(hi_strict ? " < " : " <= ") + formatNumber(hi);
  }
  return s;
}

Bound anyNumber() { return Bound{}; }
Bound positive() { return Bound{0.0, std::numeric_limits<double>::infinity(), true, false}; }
Bound nonNegative() { return Bound{0.0, std::numeric_limits<double>::infinity(), false, false}; }
Bound atLeast(double lo) { return Bound{lo, std::numeric_limits<double>::infinity(), false, false}; }
Bound closed(double lo, double hi) { return Bound{lo, hi, false, false}; }

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string boundViolation(const std::string& name, double v, const Bound& b, const std::string& unit) {
  if (b.contains(v)) return {};
  return name + " = " + formatNumber(v) + ": must be " + b.describe() + " [" + unit + "]";
}

}  // namespace active_yoke
