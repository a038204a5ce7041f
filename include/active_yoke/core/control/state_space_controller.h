// General state-space inner controller of any order with inputs (theta_ref - theta_y, theta_m, C_mes) and
// output C_m (the paper's structured H-infinity controller of eq. (5) is one).
#pragma once

#include <string>

#include <Eigen/Dense>

#include "active_yoke/core/lti/discrete_lti.h"
#include "active_yoke/core/control/position_controller.h"
#include "active_yoke/core/lti/state_space.h"

namespace active_yoke {

struct StateSpaceControllerSpec {
  std::string name = "state_space";
  StateSpace system;  // 3 inputs, 1 output; continuous (discretized by Tustin) or already discrete
  Eigen::Vector3d input_scale = Eigen::Vector3d::Ones();  // multiplies (error, theta_m, C_mes) before K
  double output_scale = 1.0;                              // multiplies K's output
  double prewarp_rad_s = 0.0;                             // Tustin prewarp frequency, 0 = none [rad/s]
};

class StateSpaceController final : public PositionController {
 public:
  // Throws std::invalid_argument when the system is not 3-input/1-output, when a discrete system's period
  // differs from `sample_time`, or on non-finite entries.
  StateSpaceController(const StateSpaceControllerSpec& spec, double sample_time);

  double update(const PositionControllerInput& in) override;
  void reset() override;
  void seed(const PositionControllerInput& in) override;
  const std::string& name() const override { return spec_.name; }
  double sampleTime() const override { return T_; }
  std::unique_ptr<PositionController> clone() const override;
  // From the discrete system with the scales: K(1) and T dK/dz(1) (z = e^{sT}).
  LowFrequencyGains lowFrequencyGains() const override;

  const StateSpaceControllerSpec& spec() const { return spec_; }
  const StateSpace& discreteSystem() const { return lti_.system(); }

 private:
  StateSpaceControllerSpec spec_;
  double T_;
  DiscreteLti lti_;
  Eigen::VectorXd u_;  // pre-sized input buffer (3)
};

}  // namespace active_yoke
