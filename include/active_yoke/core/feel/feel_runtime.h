// The force feel of one running yoke (issue 20): a FeelSystem plus the lock-free hand-offs that feed it from the
// node's non-real-time side, so the node stays wiring.
//   - Inputs: the subscriber callbacks offer each message (flight state, autopilot, trim) with its stamp; a
//     non-finite or out-of-range one is refused and counted (the previous one stays in force, and its stamp
//     keeps ageing, so a sender of nothing but garbage goes stale). Each group is a TripleBuffer: the loop
//     takes the newest without waiting; the writers (non-real-time) are serialized among themselves only.
//   - Profile switch: the service validates and safety-checks a profile off the loop and requests it; the loop
//     selects it at its next cycle (FeelSystem::select() is allocation-free, the profile is plain data) and the
//     FeelSystem blends it in over its blend_time.
//   - Per cycle (the loop, one thread): update() takes what came, advances the feel; the control law evaluates
//     system() as its force law and follows inertia() (blended like the force).
// The loop side (update, system, inertia) never allocates, locks or throws.
#pragma once

#include <atomic>
#include <cstdint>

#include "active_yoke/core/feel/feel_system.h"
#include "active_yoke/core/util/triple_buffer.h"

namespace active_yoke {

struct FlightStateSample {
  double stamp = 0.0;             // [s], the loop's clock
  double dynamic_pressure = 0.0;  // q [Pa], finite, >= 0
  bool stall_warning = false;
  bool on_ground = true;
  double buffet = 0.0;            // [0, 1]
  double ground_roll = 0.0;       // [0, 1]
};

struct AutopilotSample {
  double stamp = 0.0;     // [s]
  bool engaged = false;
  double position = 0.0;  // commanded yoke position [rad], finite
};

struct TrimSample {
  double stamp = 0.0;  // [s]
  TrimInput trim;      // command in {-1, 0, 1}; target finite when has_target
};

// Why a sample is refused (a static string: the callbacks do not allocate for it), nullptr when it is accepted.
const char* checkFlightStateSample(const FlightStateSample& s);
const char* checkAutopilotSample(const AutopilotSample& s);
const char* checkTrimSample(const TrimSample& s);

class FeelRuntime {
 public:
  // Throws std::invalid_argument (FeelSystem's) on a profile that fails checkFeelProfile().
  FeelRuntime(const FeelProfile& profile, const FeelProfile& safe, const FeelSystemConfig& config);
  FeelRuntime(const FeelRuntime&) = delete;
  FeelRuntime& operator=(const FeelRuntime&) = delete;

  // Non-real-time threads (subscriber callbacks). Returns the reason of a refusal (counted), nullptr when taken.
  const char* offerFlightState(const FlightStateSample& s);
  const char* offerAutopilot(const AutopilotSample& s);
  const char* offerTrim(const TrimSample& s);

  // Non-real-time (the service): `profile` must already have passed checkFeelProfile() and the safety check.
  // The loop selects it at its next update(); a later request before that replaces it.
  void requestProfile(const FeelProfile& profile);

  // The loop, once per cycle before the control law's step: t [s] the cycle's time on the inputs' clock, theta
  // [rad] the admittance's position, pilot_force [N.m] the measured torque (non-finite counts as 0).
  void update(double t, double theta, double pilot_force);

  const FeelSystem& system() const { return system_; }  // the control law's AdmittanceForce (loop thread)
  double inertia() const { return system_.blendedInertia(); }  // [kg.m^2] (loop thread)
  FeelStatus status() const { return system_.status(); }       // loop thread
  const FeelInputs& inputs() const { return inputs_; }          // what the loop took last (loop thread)

  // Any thread.
  std::uint64_t refusedFlightStates() const { return refused_flight_.load(std::memory_order_relaxed); }
  std::uint64_t refusedAutopilots() const { return refused_autopilot_.load(std::memory_order_relaxed); }
  std::uint64_t refusedTrims() const { return refused_trim_.load(std::memory_order_relaxed); }
  std::uint64_t switchesApplied() const { return switches_.load(std::memory_order_relaxed); }

 private:
  struct ProfileRequest {
    std::uint64_t serial = 0;  // 0: none yet
    FeelProfile profile;
  };

  FeelSystem system_;
  TripleBuffer<FlightStateSample> flight_box_;
  TripleBuffer<AutopilotSample> autopilot_box_;
  TripleBuffer<TrimSample> trim_box_;
  TripleBuffer<ProfileRequest> profile_box_;
  std::atomic<bool> have_flight_{false}, have_autopilot_{false}, have_trim_{false};
  std::atomic<std::uint64_t> request_serial_{0};  // writer side (the service)
  std::uint64_t applied_serial_ = 0;  // loop side
  FeelInputs inputs_;                 // loop side: the newest of each group
  std::atomic<std::uint64_t> refused_flight_{0}, refused_autopilot_{0}, refused_trim_{0}, switches_{0};
};

}  // namespace active_yoke
