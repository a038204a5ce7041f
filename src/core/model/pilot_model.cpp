#include "active_yoke/core/model/pilot_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {
namespace {

void require(bool ok, const std::string& field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

std::string indexed(const char* what, std::size_t i, const char* field) {
  std::ostringstream os;
  os << what << "[" << i << "]." << field;
  return os.str();
}

// Raised cosine 0 -> 1 over s in [0, 1]: zero slope at both ends, so the arm's stiffness changes smoothly.
double raisedCosine(double s) {
  if (s <= 0.0) return 0.0;
  if (s >= 1.0) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * s));
}

PilotImpedance blend(const PilotImpedance& a, const PilotImpedance& b, double w) {
  return {a.Jp + w * (b.Jp - a.Jp), a.Dp + w * (b.Dp - a.Dp), a.Kp + w * (b.Kp - a.Kp)};
}

bool nonZero(const PilotImpedance& p) { return p.Jp != 0.0 || p.Dp != 0.0 || p.Kp != 0.0; }

}  // namespace

PilotImpedanceProfile::PilotImpedanceProfile(const PilotImpedance& initial, std::vector<ImpedanceEvent> events)
    : initial_(initial), events_(std::move(events)) {
  validate(initial_);
  for (std::size_t i = 0; i < events_.size(); ++i) {
    const ImpedanceEvent& e = events_[i];
    require(std::isfinite(e.t_start) && e.t_start >= 0.0, indexed("impedance_events", i, "t_start"), e.t_start,
            "a finite time >= 0 [s]");
    require(std::isfinite(e.rise_time) && e.rise_time >= 0.0, indexed("impedance_events", i, "rise_time"),
            e.rise_time, "a finite duration >= 0 [s]");
    try {
      validate(e.target);
    } catch (const std::invalid_argument& err) {
      std::ostringstream os;
      os << "impedance_events[" << i << "].target: " << err.what();
      throw std::invalid_argument(os.str());
    }
  }
  // Stable: events given at the same instant keep their order, the later one wins.
  std::stable_sort(events_.begin(), events_.end(),
                   [](const ImpedanceEvent& a, const ImpedanceEvent& b) { return a.t_start < b.t_start; });
  // An event blends from whatever the previous events had produced at its start, which may be mid-rise.
  start_values_.reserve(events_.size());
  for (std::size_t i = 0; i < events_.size(); ++i) start_values_.push_back(evaluate(i, events_[i].t_start));
}

ImpedanceEvent PilotImpedanceProfile::clench(double t, const PilotImpedance& clenched, double rise_time) {
  ImpedanceEvent e;
  e.t_start = t;
  e.rise_time = rise_time;
  e.target = clenched;
  return e;
}

PilotImpedance PilotImpedanceProfile::evaluate(std::size_t n_events, double t) const {
  // The last of the first n_events events that has started governs the value.
  std::size_t i = n_events;
  while (i > 0 && events_[i - 1].t_start > t) --i;
  if (i == 0) return initial_;
  const ImpedanceEvent& e = events_[i - 1];
  if (e.rise_time <= 0.0) return e.target;
  return blend(start_values_[i - 1], e.target, raisedCosine((t - e.t_start) / e.rise_time));
}

PilotImpedance PilotImpedanceProfile::at(double t) const { return evaluate(events_.size(), t); }

bool PilotImpedanceProfile::changesWithin(double t0, double t1) const {
  for (const ImpedanceEvent& e : events_) {
    if (e.rise_time > 0.0) {
      if (e.t_start < t1 && e.t_start + e.rise_time > t0) return true;
    } else if (e.t_start > t0 && e.t_start < t1) {
      // A step exactly at t0 is already in force over the whole period, one at t1 only from the next one.
      return true;
    }
  }
  return false;
}

bool PilotImpedanceProfile::attached() const {
  if (nonZero(initial_)) return true;
  return std::any_of(events_.begin(), events_.end(), [](const ImpedanceEvent& e) { return nonZero(e.target); });
}

PilotTorqueProfile::PilotTorqueProfile(std::vector<TorqueComponent> components) : components_(std::move(components)) {
  const char* w = "torque_components";
  for (std::size_t i = 0; i < components_.size(); ++i) {
    const TorqueComponent& c = components_[i];
    require(std::isfinite(c.t_start), indexed(w, i, "t_start"), c.t_start, "a finite time [s]");
    require(std::isfinite(c.duration) && c.duration >= 0.0, indexed(w, i, "duration"), c.duration,
            "a finite duration >= 0 [s] (0 = until the end)");
    require(std::isfinite(c.amplitude), indexed(w, i, "amplitude"), c.amplitude, "a finite torque [N.m]");
    switch (c.shape) {
      case TorqueShape::kNone:
      case TorqueShape::kStep:
        break;
      case TorqueShape::kRampHold:
        require(std::isfinite(c.ramp_time) && c.ramp_time >= 0.0, indexed(w, i, "ramp_time"), c.ramp_time,
                "a finite duration >= 0 [s]");
        break;
      case TorqueShape::kSine:
        require(std::isfinite(c.frequency_hz) && c.frequency_hz >= 0.0, indexed(w, i, "frequency_hz"),
                c.frequency_hz, "a finite frequency >= 0 [Hz]");
        break;
      case TorqueShape::kChirp:
        require(c.duration > 0.0, indexed(w, i, "duration"), c.duration, "> 0 [s] for a chirp");
        require(std::isfinite(c.frequency_hz) && c.frequency_hz >= 0.0, indexed(w, i, "frequency_hz"),
                c.frequency_hz, "a finite frequency >= 0 [Hz]");
        require(std::isfinite(c.frequency_end_hz) && c.frequency_end_hz >= 0.0, indexed(w, i, "frequency_end_hz"),
                c.frequency_end_hz, "a finite frequency >= 0 [Hz]");
        break;
      case TorqueShape::kBursts:
        require(std::isfinite(c.frequency_hz) && c.frequency_hz >= 0.0, indexed(w, i, "frequency_hz"),
                c.frequency_hz, "a finite frequency >= 0 [Hz]");
        require(std::isfinite(c.period) && c.period > 0.0, indexed(w, i, "period"), c.period,
                "a finite duration > 0 [s]");
        require(std::isfinite(c.burst_on) && c.burst_on > 0.0 && c.burst_on <= c.period, indexed(w, i, "burst_on"),
                c.burst_on, "in (0, period] [s]");
        break;
      default:
        require(false, indexed(w, i, "shape"), static_cast<double>(static_cast<int>(c.shape)), "a known shape");
    }
  }
}

namespace {
double componentAt(const TorqueComponent& c, double t) {
  const double tau = t - c.t_start;
  if (tau < 0.0 || (c.duration > 0.0 && tau >= c.duration)) return 0.0;
  switch (c.shape) {
    case TorqueShape::kStep:
      return c.amplitude;
    case TorqueShape::kRampHold:
      return c.ramp_time > 0.0 ? c.amplitude * std::min(tau / c.ramp_time, 1.0) : c.amplitude;
    case TorqueShape::kSine:
      return c.amplitude * std::sin(2.0 * M_PI * c.frequency_hz * tau);
    case TorqueShape::kChirp: {
      // Instantaneous frequency f0 + (f1 - f0) tau / duration; the phase is its integral.
      const double rate = (c.frequency_end_hz - c.frequency_hz) / c.duration;
      return c.amplitude * std::sin(2.0 * M_PI * (c.frequency_hz * tau + 0.5 * rate * tau * tau));
    }
    case TorqueShape::kBursts: {
      // Each burst restarts the carrier at phase 0, so every burst starts without a torque jump.
      const double in_period = std::fmod(tau, c.period);
      return in_period < c.burst_on ? c.amplitude * std::sin(2.0 * M_PI * c.frequency_hz * in_period) : 0.0;
    }
    default:
      return 0.0;
  }
}
}  // namespace

double PilotTorqueProfile::at(double t) const {
  double sum = 0.0;
  for (const TorqueComponent& c : components_) sum += componentAt(c, t);
  return sum;
}

namespace {
struct ShapeName {
  TorqueShape shape;
  const char* name;
};
constexpr ShapeName kShapeNames[] = {{TorqueShape::kNone, "none"},   {TorqueShape::kStep, "step"},
                                     {TorqueShape::kRampHold, "ramp_hold"}, {TorqueShape::kSine, "sine"},
                                     {TorqueShape::kChirp, "chirp"}, {TorqueShape::kBursts, "bursts"}};
}  // namespace

TorqueShape torqueShapeFromString(const std::string& name) {
  for (const ShapeName& s : kShapeNames) {
    if (name == s.name) return s.shape;
  }
  std::string list;
  for (const ShapeName& s : kShapeNames) list += (list.empty() ? "" : ", ") + std::string(s.name);
  throw std::invalid_argument("torque shape '" + name + "': must be one of " + list);
}

std::string toString(TorqueShape shape) {
  for (const ShapeName& s : kShapeNames) {
    if (s.shape == shape) return s.name;
  }
  return "unknown";
}

}  // namespace active_yoke
