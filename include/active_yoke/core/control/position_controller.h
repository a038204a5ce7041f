// The inner position servo loop C_theta: one interface, several laws chosen by configuration.
#pragma once

#include <memory>
#include <string>

namespace active_yoke {

// The three measurements the paper's controllers may use (sec. 4: theta_ref - theta_y, theta_m, C_mes).
struct PositionControllerInput {
  double tracking_error = 0.0;   // theta_ref - theta_y [rad]
  double theta_m = 0.0;          // motor angle at the gear output [rad]
  double torque_measured = 0.0;  // C_mes [N.m]
};

// The law at low frequency, per input (error, theta_m, C_mes): K(s) = k0 + k1 s + O(s^2) (for a discrete law,
// in s with z = e^{sT}). Enough to know how far the servo lags a moving reference (servoVelocityLag()).
struct LowFrequencyGains {
  double k0[3] = {0.0, 0.0, 0.0};  // [N.m/rad, N.m/rad, -]
  double k1[3] = {0.0, 0.0, 0.0};  // [N.m.s/rad, N.m.s/rad, s]
};

// Velocity lag a [s] of the inner loop, theta_y / theta_ref = T(0) (1 - a s + O(s^2)). To first order in s the
// transmission is rigid and C_mes = O(s^2) (it carries the yoke's acceleration), so for any plant
// T(s) = K_e / (K_e - K_m) + O(s^2) terms, K_e and K_m the error and theta_m channels:
// a = (e1 - m1) / (e0 - m0) - e1 / e0. PD of eq. (2): a = Kv / Kp. Throws std::invalid_argument when e0 = 0 or
// e0 = m0 (no static position servo).
double servoVelocityLag(const LowFrequencyGains& g);

class PositionController {
 public:
  virtual ~PositionController() = default;
  // One sample at the loop rate; returns the unsaturated motor torque C_m [N.m]. Real-time safe.
  virtual double update(const PositionControllerInput& in) = 0;
  // Clears the internal state (as if the loop had been at rest with zero inputs).
  virtual void reset() = 0;
  // Sets the internal state to the equilibrium for constant inputs `in` (bumpless enable), where defined.
  virtual void seed(const PositionControllerInput& in) = 0;
  virtual const std::string& name() const = 0;
  virtual double sampleTime() const = 0;
  virtual std::unique_ptr<PositionController> clone() const = 0;
  // The law's low-frequency expansion (the yoke compensation's servo lag is derived from it).
  virtual LowFrequencyGains lowFrequencyGains() const = 0;
};

// Symmetric clamp of the motor torque.
class TorqueLimit {
 public:
  explicit TorqueLimit(double limit_nm);  // limit [N.m] > 0; throws std::invalid_argument otherwise
  // Returns the clamped torque; `saturated` tells whether the clamp was active. NaN maps to 0 (saturated).
  double apply(double torque, bool* saturated = nullptr) const;
  double limit() const { return limit_; }

 private:
  double limit_;
};

}  // namespace active_yoke
