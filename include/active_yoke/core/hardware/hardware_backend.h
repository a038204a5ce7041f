// What the one hardware node needs of the thing behind it: the simulated plant today, a CiA 402 drive and a
// CiA 401 sensor module on CAN next. The node owns everything that must behave the same on every backend (drive
// state, command guard, yoke-rate estimate, publishing, diagnostics); a backend only measures and actuates.
#pragma once

#include <cstdint>

namespace active_yoke {

// One sample of the yoke as the backend reports it at the start of a cycle. No yoke rate: the bench has no
// yoke tachometer, so the node estimates it from theta_y for every backend alike (YokeRateEstimator).
struct BackendSample {
  std::uint64_t cycle = 0;
  double t = 0.0;                // sample instant, k T [s]
  double theta_y = 0.0;          // potentiometer [rad]
  double theta_m = 0.0;          // motor position, at the gear output [rad]
  double omega_m = 0.0;          // motor rate, at the gear output [rad/s]
  double torque_measured = 0.0;  // torque sensor C_mes [N.m]
  double torque_applied = 0.0;   // motor torque acting over the coming period, as the drive reports it [N.m]
  double motor_current = 0.0;    // as the drive reports it [A]
  std::uint32_t fault_bits = 0;  // fault:: bits the backend raised for this sample (sensor, drive)
  const char* fault_text = "";   // why, when fault_bits != 0 (storage owned by the backend, valid until its next cycle)
  bool publish = true;           // false: this sample is not published (a fault-injected stale link)
};

class HardwareBackend {
 public:
  virtual ~HardwareBackend() = default;

  virtual const char* name() const = 0;
  virtual double samplePeriod() const = 0;  // [s]

  // The current cycle's sample. Called once per cycle, before apply().
  virtual BackendSample measure() = 0;
  // The torque the node decided for this cycle [N.m] (already guarded and clamped) and whether the drive is
  // to be enabled. A disabled drive applies no torque at all, including any it had queued.
  virtual void apply(double torque, bool drive_enabled) = 0;
  // To the next cycle: a simulation integrates one period; a bus backend sends the command and the SYNC.
  virtual void advance() = 0;
};

}  // namespace active_yoke
