// The identification experiment as a state machine fed one sample per cycle (issue 19): what the identify node
// runs through the suite (hardware node, monitor, the usual enable path), ROS-free so that it is tested on the
// core simulator. Each cycle: step(sample) returns the motor torque to command for that sample. The schedule:
//   wait for the drive enabled (by the hardware's enable path: its auto-enable or hw/enable) -> a short rest
//   at zero torque in which the yoke must be released (|C_mes| at or below the tare threshold, the hardware's
//   enable_torque_max) -> free yoke: `realizations` random-phase multisines of `periods` periods each, added to a
//   gentle position hold -> a rest on the hold -> the fixture: requested (fixtureRequested()) and waited for
//   (fixtureMounted(): the operator on a bench, the simulator's fixture in a test) -> blocked yoke: the
//   multisines alone, a ring-down, the slow triangle ramp -> done (recordings()).
// It stops at once (zero torque from that sample on, stopped() with the reason) on: the pilot's hand on the yoke
// before the excitation starts; a travel or speed limit (the monitor's theta_max, omega_max); the drive leaving
// the enabled state (a monitor trip, a drive fault, a disable by anyone); a sensor fault; a non-finite sample;
// the operator's stop (stop()); the drive not enabled within enable_timeout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "active_yoke/core/identify/excitation.h"
#include "active_yoke/core/identify/experiment_spec.h"
#include "active_yoke/core/identify/identification.h"

namespace active_yoke {

// One cycle of the yoke as the hardware reports it (YokeState).
struct IdentifySample {
  std::uint64_t cycle = 0;
  double theta_y = 0.0;          // [rad]
  double theta_m = 0.0;          // [rad]
  double omega_y = 0.0;          // [rad/s]
  double omega_m = 0.0;          // [rad/s]
  double torque_measured = 0.0;  // C_mes [N.m]
  bool drive_enabled = false;
  bool fault = false;            // the hardware flags a trip, a sensor or a drive fault
  std::string fault_text;        // what the fault is, for the stop reason (may be empty)
};

enum class IdentifyPhase {
  kWaitEnable,    // zero torque until the drive is enabled
  kRest,          // zero torque, the hand check
  kFree,          // free-yoke multisines on the hold
  kFixture,       // the hold, waiting for the fixture
  kFixtureSettle, // zero torque, the fixture holds the yoke
  kBlocked,       // blocked-yoke multisines
  kRingDown,      // zero torque before the ramp
  kRamp,          // the triangle ramp
  kDone,
  kStopped,
};
const char* identifyPhaseName(IdentifyPhase p);

struct IdentifyScheduleOptions {
  double rate_hz = 1000.0;         // [Hz]
  double hand_threshold = 1.0;     // |C_mes| above it at the start = the hand on the yoke [N.m]
  double enable_timeout = 5.0;     // the drive must be enabled within it [s]
  double rest_time = 0.2;          // zero torque before the excitation (the hand check) [s]
  double settle_time = 0.5;        // rest on the hold after the free yoke, and after the fixture [s]
  bool free_setup = true;          // run the free-yoke set-up
  bool blocked_setup = true;       // run the blocked-yoke set-up (needs the fixture)
};

class IdentifyExperiment {
 public:
  // Designs every realization's multisine now (throws std::invalid_argument naming the field on a bad spec).
  IdentifyExperiment(const IdentExperimentSpec& spec, const IdentifyScheduleOptions& options);

  // The torque to command for this sample [N.m] (0 once stopped or done). Never allocates after the first
  // sample of each realization (the records are reserved at construction).
  double step(const IdentifySample& s);
  // The operator's stop (Ctrl-C, the stop service): zero torque from the next sample on.
  void stop(const std::string& why);
  // The fixture: requested once the free yoke is done (or at the start without it); the caller mounts it
  // (or asks the operator to) and says so.
  bool fixtureRequested() const;
  void fixtureMounted() { fixture_mounted_ = true; }

  IdentifyPhase phase() const { return phase_; }
  bool finished() const { return phase_ == IdentifyPhase::kDone || phase_ == IdentifyPhase::kStopped; }
  bool stopped() const { return phase_ == IdentifyPhase::kStopped; }
  const std::string& stopReason() const { return stop_reason_; }
  // Samples since the drive was enabled, and the total when the fixture is mounted as soon as it is asked for
  // (for progress) [cycles].
  std::uint64_t samplesRun() const { return run_; }
  std::uint64_t samplesPlanned() const;
  // The recordings of the set-ups run (free first), for identifyPlant; complete once done.
  const std::vector<SetupRecording>& recordings() const { return recordings_; }
  const IdentExperimentSpec& spec() const { return spec_; }

 private:
  void enter(IdentifyPhase p);
  void halt(const std::string& why);
  bool checkLimits(const IdentifySample& s);
  double excite(const IdentifySample& s, bool free);

  IdentExperimentSpec spec_;
  IdentifyScheduleOptions opt_;
  std::vector<Multisine> signals_;
  std::vector<double> ramp_;
  std::vector<SetupRecording> recordings_;
  IdentifyPhase phase_ = IdentifyPhase::kWaitEnable;
  std::string stop_reason_;
  bool fixture_mounted_ = false;
  std::uint64_t in_phase_ = 0;    // samples in the current phase
  std::uint64_t run_ = 0;
  int realization_ = 0;
  std::size_t index_ = 0;         // sample within the realization (or the ramp)
  double w_filt_ = 0.0, last_theta_m_ = 0.0, alpha_ = 0.0;
  bool have_last_ = false;
};

}  // namespace active_yoke
