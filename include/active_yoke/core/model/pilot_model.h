// The pilot: a bio-impedance (Jp, Dp, Kp) that may change over time, and an intended torque profile.
// Defaults and ranges from sec. 3.3 and its references: Dp about 5.5 N.m.s/rad, Kp from 2 to 400 N.m/rad,
// Jp very uncertain (the paper's worst cases are 0.028 and 0.06 kg.m^2).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "active_yoke/core/model/yoke_plant.h"

namespace active_yoke {

// From t_start the impedance moves smoothly (raised cosine) from its value at t_start to `target`,
// reaching it rise_time later and keeping it until a later event.
struct ImpedanceEvent {
  double t_start = 0.0;    // [s]
  double rise_time = 0.2;  // [s] >= 0
  PilotImpedance target;
};

class PilotImpedanceProfile {
 public:
  PilotImpedanceProfile() = default;
  // Events are sorted by t_start (stable: of two events at the same instant the later one wins); throws
  // std::invalid_argument naming the event field on negative impedances, rise times or times.
  PilotImpedanceProfile(const PilotImpedance& initial, std::vector<ImpedanceEvent> events);
  // A "clench" at t: stiffness and inertia rise to the given values over rise_time (default 0.2 s).
  static ImpedanceEvent clench(double t, const PilotImpedance& clenched, double rise_time = 0.2);

  PilotImpedance at(double t) const;
  // True when the impedance is not constant on [t0, t1] (the simulator then sub-steps that period).
  bool changesWithin(double t0, double t1) const;
  bool attached() const;  // any non-zero impedance at any time
  const PilotImpedance& initial() const { return initial_; }
  const std::vector<ImpedanceEvent>& events() const { return events_; }  // sorted by t_start

 private:
  // Value at t [s] produced by the first n_events (sorted) events only.
  PilotImpedance evaluate(std::size_t n_events, double t) const;

  PilotImpedance initial_;
  std::vector<ImpedanceEvent> events_;
  std::vector<PilotImpedance> start_values_;  // value at each event's t_start, where its blend begins
};

enum class TorqueShape {
  kNone,
  kStep,       // amplitude from t_start (until t_start + duration when duration > 0)
  kRampHold,   // linear 0 -> amplitude over ramp_time, then held (until the end of duration when > 0)
  kSine,       // amplitude sin(2 pi f (t - t_start))
  kChirp,      // linear chirp from frequency_hz to frequency_end_hz over duration
  kBursts,     // sine bursts of burst_on seconds every period seconds (carrier restarts at phase 0 each burst)
};

struct TorqueComponent {
  TorqueShape shape = TorqueShape::kNone;
  double t_start = 0.0;           // [s]
  double duration = 0.0;          // [s]; 0 = until the end (for a chirp: required > 0)
  double amplitude = 0.0;         // [N.m]
  double ramp_time = 0.0;         // [s], ramp-and-hold
  double frequency_hz = 1.0;      // [Hz], sine / chirp start / burst carrier
  double frequency_end_hz = 1.0;  // [Hz], chirp end
  double period = 1.0;            // [s], bursts
  double burst_on = 0.5;          // [s], bursts
};

// The pilot's intended torque C_p(t): a sum of components.
class PilotTorqueProfile {
 public:
  PilotTorqueProfile() = default;
  // Throws std::invalid_argument naming the offending field.
  explicit PilotTorqueProfile(std::vector<TorqueComponent> components);
  double at(double t) const;  // [N.m]
  const std::vector<TorqueComponent>& components() const { return components_; }

 private:
  std::vector<TorqueComponent> components_;
};

struct PilotModel {
  PilotImpedanceProfile impedance;
  PilotTorqueProfile torque;
};

TorqueShape torqueShapeFromString(const std::string& name);  // throws std::invalid_argument listing the names
std::string toString(TorqueShape shape);

}  // namespace active_yoke
