// Per-yoke safety monitor: current (peak + I2t), torque-sensor overload, angle and rate limits, non-finite
// data, deadline misses, drive fault, pilot-device instability and a staleness watchdog. The first trip is
// latched with a reason (values of msg/SafetyState.msg REASON_*) and a detail text naming the measured value
// and the limit. update() and checkStale() are real-time safe: no allocation, no exceptions; the detail is
// formatted with snprintf into a fixed buffer, only when a trip happens.
#pragma once

#include <cstddef>
#include <cstdint>

#include "active_yoke/core/safety/current_monitor.h"
#include "active_yoke/core/safety/oscillation_detector.h"
#include "active_yoke/core/safety/sensor_plausibility.h"

namespace active_yoke {

// Same numeric values as msg/SafetyState.msg REASON_*.
enum class TripReason : std::uint8_t {
  kNone = 0,
  kPeakCurrent = 1,
  kI2t = 2,
  kTorqueOverload = 3,
  kPositionLimit = 4,
  kVelocityLimit = 5,
  kStaleState = 6,
  kDeadlineMiss = 7,
  kInstability = 8,
  kNonFinite = 9,
  kDriveFault = 10,
  kSensorFault = 11,
};
// Short lower-case name, e.g. "peak_current"; "unknown" for a value outside the enum.
const char* tripReasonName(TripReason reason);

// One control cycle of one yoke as the monitor sees it (from YokeState + the command bookkeeping).
struct YokeSample {
  double t = 0.0;                 // sampling instant [s] (same clock as checkStale's `now`)
  std::uint64_t cycle = 0;        // YokeState.cycle
  double theta_y = 0.0;           // [rad]
  double theta_m = 0.0;           // [rad]: judged too, a motor-position dropout makes the servo go limp
  double omega_y = 0.0;           // [rad/s]
  double torque_measured = 0.0;   // C_mes [N.m]
  double motor_current = 0.0;     // [A]
  bool command_received = true;   // did a command arrive for this cycle
  bool drive_fault = false;       // the drive reports a fault (YokeState.drive_state == DRIVE_FAULT)
  bool sensor_fault = false;      // the hardware flags a sensor fault (YokeState.fault_bits & FAULT_SENSOR)
};

struct SafetyMonitorConfig {
  double sample_time = 0.001;         // control period [s], > 0; copied into current / oscillation
  CurrentMonitorConfig current;       // its sample_time is overwritten with sample_time
  OscillationDetectorConfig oscillation;  // its sample_time is overwritten with sample_time; fed omega_y
  bool instability_enabled = true;    // trip on the oscillation detector
  // theta_y, theta_m and C_mes judged against each other (sensor_plausibility.h); its sample_time is
  // overwritten with sample_time. An implausible set trips SENSOR_FAULT.
  SensorPlausibilityConfig plausibility;
  double torque_sensor_max = 40.0;    // |C_mes| limit [N.m], > 0
  double theta_max = 1.0;             // |theta_y| limit [rad], > 0
  double omega_max = 10.0;            // |omega_y| limit [rad/s], > 0
  double state_timeout = 0.02;        // no sample for longer than this -> STALE [s], > 0
  int deadline_miss_cycles = 10;      // more than this many consecutive cycles without a command trip [-], >= 0
  double sensor_fault_time = 0.01;    // a sensor fault lasting longer than this trips [s], >= 0
  double rearm_i2t_fraction = 0.5;    // reset() needs i2t_fraction below this [-], in (0, 1]
  double rearm_oscillation_level = 0.5;  // reset() needs the oscillation level below this [-], in (0, 1]
};

class SafetyMonitor {
 public:
  static constexpr std::size_t kTextSize = 256;

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  explicit SafetyMonitor(const SafetyMonitorConfig& config);

  // One cycle. Returns tripped() (latched). Sub-monitors keep running after a trip (the I2t model keeps
  // cooling) so that reset() can judge whether the cause has cleared. Checks in order of precedence when
  // several fire in the same cycle: non-finite, drive fault, sensor fault (flagged, then implausible), peak current, I2t, torque overload,
  // position, velocity, deadline miss, instability. Time is counted in cycles, not in samples received: the
  // current of a sample that follows missing cycles counts for each of them (I2t, peak tolerance). A sample
  // older than or equal to the last one is ignored (it was judged already).
  bool update(const YokeSample& sample);

  // Watchdog, call periodically (e.g. from a timer): trips STALE when now - last sample time > state_timeout.
  // Before the first sample, the first call to checkStale() starts the clock. Returns tripped().
  bool checkStale(double now);

  // Clears the latch only if no condition is active any more: current within the peak limit, I2t fraction
  // below rearm_i2t_fraction, |C_mes|, |theta_y|, |omega_y| within limits, finite data, no drive fault, the
  // missed-command count within its limit, the oscillation level below rearm_oscillation_level and a sample
  // no older than state_timeout at `now` [s]. Returns false and sets resetRefusal() otherwise (not RT-critical
  // but allocation-free).
  bool reset(double now);

  // The hardware restarted: its cycle count starts again, so the next sample is judged whatever its cycle (once),
  // with one period of heating. The latch, the I2t model, the detector and the plausibility baseline carry over.
  void beginRun() { new_run_ = true; }

  // The I2t state of an earlier monitor of this yoke (a reload): see CurrentMonitor::restoreI2tEnergy; a
  // non-finite energy is the worst case (just below the trip level). For start-up, before the first update().
  void restoreThermalState(double energy, double elapsed) { current_.restoreI2tEnergy(energy, elapsed); }
  double i2tEnergy() const { return current_.i2tEnergy(); }  // [A^2.s], what a successor restores
  const char* resetRefusal() const { return refusal_; }

  bool tripped() const { return reason_ != TripReason::kNone; }
  TripReason reason() const { return reason_; }
  const char* detail() const { return detail_; }     // "" when not tripped
  std::uint64_t tripCycle() const { return trip_cycle_; }  // cycle of the trip sample (last cycle for STALE)
  double tripTime() const { return trip_time_; }     // [s]

  double currentRms() const { return current_.rms(); }              // [A]
  double i2tFraction() const { return current_.i2tFraction(); }     // [-], 1 = trip
  double oscillationLevel() const { return oscillation_.level(); }  // [-], 1 = trip
  int missedCommandCycles() const { return missed_commands_; }
  bool hasSample() const { return has_sample_; }
  double lastSampleTime() const { return last_t_; }  // [s]
  const YokeSample& lastSample() const { return last_; }
  const CurrentMonitor& currentMonitor() const { return current_; }
  const OscillationDetector& oscillationDetector() const { return oscillation_; }
  const SensorPlausibility& plausibility() const { return plausibility_; }
  const SafetyMonitorConfig& config() const { return config_; }

 private:
  // Writes the first active condition's reason and text (text only if `text` != nullptr).
  TripReason activeCondition(const YokeSample& s, bool for_reset, char* text, std::size_t size) const;
  void latch(TripReason reason, std::uint64_t cycle, double t);

  SafetyMonitorConfig config_;
  CurrentMonitor current_;
  OscillationDetector oscillation_;
  SensorPlausibility plausibility_;
  SensorPlausibility::Verdict plausibility_verdict_ = SensorPlausibility::Verdict::kPlausible;
  YokeSample last_{};
  bool has_sample_ = false;
  bool new_run_ = false;
  bool clock_started_ = false;
  double last_t_ = 0.0;
  int missed_commands_ = 0;
  bool last_nonfinite_ = false;
  bool sensor_fault_active_ = false;
  double sensor_fault_since_ = 0.0;  // [s]
  TripReason reason_ = TripReason::kNone;
  std::uint64_t trip_cycle_ = 0;
  double trip_time_ = 0.0;
  char detail_[kTextSize] = "";
  char refusal_[kTextSize] = "";
};

}  // namespace active_yoke
