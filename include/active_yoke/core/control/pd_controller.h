// PD inner loop, eq. (2): C_m = Kp (theta_ref - theta_y) - Kv s/(tau_v s + 1) theta_m, discretized by Tustin.
#pragma once

#include <string>

#include "active_yoke/core/control/position_controller.h"

namespace active_yoke {

struct PdGains {
  double Kp = 150.0;    // proportional gain on the tracking error [N.m/rad]
  double Kv = 4.8;      // derivative gain on the motor rate [N.m.s/rad]
  double tau_v = 1e-3;  // time constant of the derivative filter [s]
};

class PdController final : public PositionController {
 public:
  // Throws std::invalid_argument (naming the gain) on non-finite or negative gains, tau_v <= 0, T <= 0.
  PdController(const PdGains& gains, double sample_time, std::string name = "pd");

  double update(const PositionControllerInput& in) override;
  void reset() override;
  void seed(const PositionControllerInput& in) override;  // filter state as if theta_m had been constant
  const std::string& name() const override { return name_; }
  double sampleTime() const override { return T_; }
  std::unique_ptr<PositionController> clone() const override;
  // Kp on the error, -Kv s on theta_m (the rate filter and Tustin change only the O(s^2) terms).
  LowFrequencyGains lowFrequencyGains() const override;
  const PdGains& gains() const { return gains_; }

 private:
  PdGains gains_;
  double T_;
  std::string name_;
  // Tustin of s/(tau s + 1): v[k] = b0 (th[k] - th[k-1]) - a1 v[k-1].
  double b0_ = 0.0, a1_ = 0.0;
  double theta_m_prev_ = 0.0, rate_prev_ = 0.0;
};

}  // namespace active_yoke
