// Trim: the neutral the gradient centres on. It moves at the trim rate on trim up/down, slews (at jump_rate,
// never a step) to a commanded trim position, and on a trim release follows the yoke (first order, release_time)
// so that the force resets around the position the pilot holds, as on a real yoke; the neutral stays where the
// release ends. Always within [neutral_min, neutral_max]. Allocation-free.
#pragma once

#include <optional>
#include <string>

namespace active_yoke {

struct TrimConfig {
  double rate = 0.05;          // trim rate on up/down [rad/s], > 0
  double jump_rate = 0.5;      // slew rate toward a commanded trim position [rad/s], > 0
  double release_time = 0.05;  // time constant of the neutral following the yoke during a release [s], > 0
  double neutral_min = -0.5;   // trim range [rad]
  double neutral_max = 0.5;    // [rad], > neutral_min
};
std::optional<std::string> checkTrim(const TrimConfig& c);  // names trim.<key>, the value and the range

enum class TrimCommand { kNone = 0, kUp = 1, kDown = -1 };

struct TrimInput {
  TrimCommand command = TrimCommand::kNone;
  bool has_target = false;  // slew to `target`
  double target = 0.0;      // [rad]
  bool release = false;     // trim release held
};

class Trim {
 public:
  explicit Trim(const TrimConfig& c = {}) : c_(c) {}
  // A new range does not clamp the neutral at once (a force step): an out-of-range neutral slews into it.
  void configure(const TrimConfig& c) { c_ = c; }
  // One period dt [s] with the yoke (admittance) at theta [rad].
  void update(double dt, const TrimInput& in, double theta);
  void reset(double neutral) { neutral_ = clamp(neutral); target_active_ = false; }
  double neutral() const { return neutral_; }  // [rad]
  const TrimConfig& config() const { return c_; }

 private:
  double clamp(double v) const { return v < c_.neutral_min ? c_.neutral_min : (v > c_.neutral_max ? c_.neutral_max : v); }
  TrimConfig c_;
  double neutral_ = 0.0;
  bool target_active_ = false;
  double target_ = 0.0;
};

}  // namespace active_yoke
