// Safe live impedance: the first line of defence against a (Ja, Da, Ka) that the pilot could destabilize.
// The controller node asks it about every start-up and reconfigure impedance; the monitor's trip stays the last
// line of defence for what the envelope does not cover (e.g. a hard clench, docs/safety.md).
//
// Definition (what "safe" means, with its safety factor):
//   Ja_min(Da, Ka) = smallest Ja for which the exact sampled closed loop (plant ZOH, the inner controller as the
//                    runtime runs it, Yref by Tustin, the configured command delay) is stable for EVERY pilot of
//                    the envelope box Jp in [0, Jp_max], Kp in [0, Kp_max], Dp in [Dp_min, Dp_max]
//                    (jaLimit() of ja_limit.h, discrete domain);
//   safe  <=>  Ja >= margin_factor * Ja_min(Da, Ka)      (pilot_envelope.margin_factor, >= 1).
// The factor is on the apparent inertia because Ja is what an operator turns down and what the pilot coupling
// is most sensitive to (sec. 3.3): 1.2 keeps every accepted Ja 20 % above the edge of instability, which covers
// the 1 % search tolerance and a plant/pilot model that is off by a comparable amount.
// Ka = 0 (no spring) is analysed with Ka = 1e-3 N.m/rad: the free theta_ref drift it allows is neutral (a loop
// eigenvalue at exactly 1), not an instability, and would otherwise refuse every Ka = 0 request.
// Limits of the definition: stability is assumed monotone in Ja (as jaLimit assumes), the box search has the
// resolution documented in box_margin.h, and the analysis is linear (the torque clamp is not modelled).
#pragma once

#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/robust/ja_limit.h"
#include "active_yoke/core/robust/yoke_loop.h"

namespace active_yoke {

struct SafeImpedanceOptions {
  double rel_tol = 1e-2;          // relative accuracy of Ja_min (an upper bound within it) [-]
  int directions_per_side = 4;    // envelope box ray grid, see BoxSearchOptions [-]
  std::size_t cache_size = 256;   // (Da, Ka) pairs remembered; the cache is cleared when it is full [-]
};

// The inner controller of a loaded controller config, as the analysis models it.
InnerControllerModel innerControllerModel(const ControllerConfig& controller);
// The loop the check analyses: plant, rate and command delay of `yoke`, the given controller (Ja, Da, Ka of
// the spec are the yoke config's start-up values and are replaced by each request).
YokeLoopSpec safeImpedanceLoop(const YokeConfig& yoke, const ControllerConfig& controller);

class SafeImpedanceCheck {
 public:
  // Uses yoke.pilot_envelope and yoke.admittance_limits (the Ja search range is
  // [Ja_min_limit / margin_factor, Ja_max_limit / margin_factor]: beyond it the verdict on every admissible Ja is
  // already known). Throws std::invalid_argument naming the field on a bad envelope, factor or loop.
  SafeImpedanceCheck(const YokeConfig& yoke, const ControllerConfig& controller,
                     const SafeImpedanceOptions& options = {});
  SafeImpedanceCheck(const YokeLoopSpec& loop, const PilotEnvelope& envelope, const AdmittanceLimits& limits,
                     const std::string& controller_name, const SafeImpedanceOptions& options = {});

  // std::nullopt when `p` is safe, otherwise the refusal, e.g. "Ja = 0.08 kg.m^2 is below the smallest safe
  // Ja = 0.19 kg.m^2 for Da = 0.44 N.m.s/rad, Ka = 1 N.m/rad (controller pd; pilot envelope Jp <= 0.06 kg.m^2,
  // Kp <= 0 N.m/rad, Dp in [0, 10] N.m.s/rad; safety factor 1.2 on Ja_min = 0.158 kg.m^2)". Non-finite or
  // non-physical values are refused too. Fits AdditionalImpedanceCheck (impedance_request.h). Thread-safe;
  // slow (a jaLimit search, ~20-30 ms, bench_safe_impedance) only for a (Da, Ka) not seen before, a map look-up otherwise. Not for the
  // real-time path.
  std::optional<std::string> check(const AdmittanceParams& p) const;

  // margin_factor * Ja_min(Da, Ka) [kg.m^2]; +inf when no Ja of the search range is robustly stable. Cached.
  double smallestSafeJa(double Da, double Ka) const;
  // The jaLimit() result behind it (cached).
  JaLimitResult limit(double Da, double Ka) const;

  const JaLimitOptions& searchOptions() const { return search_; }
  const PilotEnvelopeBox& envelope() const { return box_; }
  double marginFactor() const { return margin_factor_; }
  std::size_t computations() const;  // jaLimit searches run so far (cache misses) [-]

 private:
  YokeLoopSpec loop_;
  PilotEnvelopeBox box_;
  double margin_factor_ = 1.2;
  std::string controller_name_;
  JaLimitOptions search_;
  std::size_t cache_size_ = 256;
  mutable std::mutex mutex_;  // guards the cache; held during a search so that two callers do not both search
  mutable std::map<std::pair<double, double>, JaLimitResult> cache_;
  mutable std::size_t computations_ = 0;
};

}  // namespace active_yoke
