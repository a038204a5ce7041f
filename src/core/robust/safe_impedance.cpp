#include "active_yoke/core/robust/safe_impedance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Ka = 0 leaves Yref with a pole at s = 0 (Tustin: z = 1 exactly): theta_ref and the yoke may rest anywhere, a
// neutral mode no pilot can excite into growth, but a spectral radius of exactly 1 reads as "not stable". The
// search uses this spring instead [N.m/rad]: 1 N.m would hold the yoke 1000 rad away, so the mode moves just
// inside the unit circle (1 - 2e-6 at Da = 0.44) and the rest of the loop is unchanged to first order.
constexpr double kNeutralKa = 1e-3;

void bad(const std::string& field, double v, const char* allowed) {
  std::ostringstream os;
  os << field << " = " << v << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

// Rounded UP to 3 significant digits, so that requesting the printed limit is accepted.
double ceil3(double v) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 2.0);
  return std::ceil(v / scale - 1e-9) * scale;
}

std::string envelopeText(const PilotEnvelopeBox& b, double factor) {
  std::ostringstream os;
  os << "pilot envelope Jp <= " << b.Jp_max << " kg.m^2, Kp <= " << b.Kp_max << " N.m/rad, Dp in [" << b.Dp_min
     << ", " << b.Dp_max << "] N.m.s/rad; safety factor " << factor;
  return os.str();
}

}  // namespace

InnerControllerModel innerControllerModel(const ControllerConfig& c) {
  InnerControllerModel m;
  m.type = c.type == ControllerConfig::Type::kPd ? InnerControllerModel::Type::kPd
                                                 : InnerControllerModel::Type::kStateSpace;
  m.pd = c.pd;
  m.state_space = c.state_space;
  return m;
}

YokeLoopSpec safeImpedanceLoop(const YokeConfig& yoke, const ControllerConfig& controller) {
  YokeLoopSpec s;
  s.plant = yoke.plant;
  s.admittance = yoke.admittance;
  s.controller = innerControllerModel(controller);
  s.sample_time = yoke.samplePeriod();
  s.command_delay = yoke.command_delay;
  return withYokeCompensation(s, yoke.compensate_yoke);
}

SafeImpedanceCheck::SafeImpedanceCheck(const YokeConfig& yoke, const ControllerConfig& controller,
                                       const SafeImpedanceOptions& options)
    : SafeImpedanceCheck(safeImpedanceLoop(yoke, controller), yoke.pilot_envelope, yoke.admittance_limits,
                         controller.name, options) {}

SafeImpedanceCheck::SafeImpedanceCheck(const YokeLoopSpec& loop, const PilotEnvelope& e,
                                       const AdmittanceLimits& limits, const std::string& controller_name,
                                       const SafeImpedanceOptions& o)
    : loop_(loop), controller_name_(controller_name), cache_size_(std::max<std::size_t>(1, o.cache_size)) {
  validate(loop_);
  auto nonNegative = [](const char* f, double v, const char* unit) {
    if (!(std::isfinite(v) && v >= 0)) bad(std::string("pilot_envelope.") + f, v, unit);
  };
  nonNegative("Jp_max", e.Jp_max, "a finite number >= 0 [kg.m^2]");
  nonNegative("Kp_max", e.Kp_max, "a finite number >= 0 [N.m/rad]");
  nonNegative("Dp_min", e.Dp_min, "a finite number >= 0 [N.m.s/rad]");
  if (!(std::isfinite(e.Dp_max) && e.Dp_max >= e.Dp_min))
    bad("pilot_envelope.Dp_max", e.Dp_max, "a finite number >= Dp_min [N.m.s/rad]");
  if (!(std::isfinite(e.margin_factor) && e.margin_factor >= 1.0))
    bad("pilot_envelope.margin_factor", e.margin_factor, "a finite number >= 1 [-]");
  if (!(std::isfinite(limits.Ja_max) && limits.Ja_max > 0))
    bad("admittance_limits.Ja_max", limits.Ja_max, "a finite number > 0 [kg.m^2]");
  if (!(std::isfinite(o.rel_tol) && o.rel_tol > 0 && o.rel_tol < 0.1)) bad("rel_tol", o.rel_tol, "in (0, 0.1) [-]");
  if (o.directions_per_side < 1) bad("directions_per_side", o.directions_per_side, ">= 1 [-]");
  box_ = PilotEnvelopeBox{e.Jp_max, e.Kp_max, e.Dp_min, e.Dp_max};
  margin_factor_ = e.margin_factor;
  search_.domain = LoopDomain::kDiscrete;
  search_.rel_tol = o.rel_tol;
  search_.directions_per_side = o.directions_per_side;
  // Every admissible Ja lies in [Ja_min_limit, Ja_max_limit]: a Ja_min below Ja_min_limit / factor makes all of
  // them safe, one above Ja_max_limit / factor none; only the range between needs resolving.
  search_.Ja_hi = limits.Ja_max / margin_factor_;
  search_.Ja_lo = std::min(std::max(limits.Ja_min, 1e-4) / margin_factor_, 0.5 * search_.Ja_hi);
}

JaLimitResult SafeImpedanceCheck::limit(double Da, double Ka) const {
  if (!(std::isfinite(Da) && Da >= 0)) bad("Da", Da, "a finite number >= 0 [N.m.s/rad]");
  if (!(std::isfinite(Ka) && Ka >= 0)) bad("Ka", Ka, "a finite number >= 0 [N.m/rad]");
  std::lock_guard<std::mutex> lock(mutex_);
  const auto key = std::make_pair(Da, Ka);
  const auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  YokeLoopSpec s = loop_;
  s.admittance.Da = Da;
  s.admittance.Ka = std::max(Ka, kNeutralKa);
  s.admittance.Ja = search_.Ja_hi;
  const JaLimitResult r = jaLimit(s, box_, search_);
  ++computations_;
  if (cache_.size() >= cache_size_) cache_.clear();
  cache_.emplace(key, r);
  return r;
}

double SafeImpedanceCheck::smallestSafeJa(double Da, double Ka) const {
  const JaLimitResult r = limit(Da, Ka);
  // Not found and at Ja_hi: unstable over the whole range. Not found at Ja_lo: stable down to it (an upper bound).
  if (!r.found && r.Ja_min >= search_.Ja_hi) return kInf;
  return margin_factor_ * r.Ja_min;
}

std::optional<std::string> SafeImpedanceCheck::check(const AdmittanceParams& p) const {
  if (auto why = checkAdmittance(p)) return why;
  const JaLimitResult r = limit(p.Da, p.Ka);
  const double safe = (!r.found && r.Ja_min >= search_.Ja_hi) ? kInf : margin_factor_ * r.Ja_min;
  if (p.Ja >= safe) return std::nullopt;
  std::ostringstream os;
  // Which Ja the message speaks of: with yoke compensation every Ja is the felt one.
  const char* kind = loop_.compensation_Jy > 0 ? " (felt)" : " (of the admittance model; the pilot also feels the yoke)";
  if (!std::isfinite(safe)) {
    os << "no Ja up to " << margin_factor_ * search_.Ja_hi << " kg.m^2" << kind << " is safe for Da = " << p.Da
       << " N.m.s/rad, Ka = " << p.Ka << " N.m/rad with controller " << controller_name_
       << ": the loop is unstable even at Ja = " << search_.Ja_hi << " kg.m^2 for the pilot Jp = " << r.worst_Jp
       << " kg.m^2, Kp = " << r.worst_Kp << " N.m/rad, Dp = " << r.worst_Dp << " N.m.s/rad ("
       << envelopeText(box_, margin_factor_) << ")";
  } else {
    os << "Ja = " << p.Ja << " kg.m^2" << kind << " is below the smallest safe Ja = " << ceil3(safe) << " kg.m^2 for Da = " << p.Da
       << " N.m.s/rad, Ka = " << p.Ka << " N.m/rad (controller " << controller_name_ << "; "
       << envelopeText(box_, margin_factor_) << " on Ja_min = " << r.Ja_min << " kg.m^2, unstable below it for Jp = "
       << r.worst_Jp << " kg.m^2, Kp = " << r.worst_Kp << " N.m/rad, Dp = " << r.worst_Dp << " N.m.s/rad)";
  }
  return os.str();
}

std::size_t SafeImpedanceCheck::computations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return computations_;
}

}  // namespace active_yoke
