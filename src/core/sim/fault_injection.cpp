#include "active_yoke/core/sim/fault_injection.h"

#include "active_yoke/core/safety/command_guard.h"

namespace active_yoke {

std::uint32_t FaultInjection::apply(double t, InjectedMeasurement& m) {
  std::uint32_t bits = 0;
  if (current_spike.contains(t)) m.motor_current += spike_amplitude;
  if (stuck_sensor.contains(t)) {
    double& channel = stuck_channel == Channel::kThetaY   ? m.theta_y
                      : stuck_channel == Channel::kThetaM ? m.theta_m
                                                          : m.torque_measured;
    if (!stuck_captured_) {
      stuck_value_ = channel;
      stuck_captured_ = true;
    }
    channel = stuck_value_;
  }
  if (sensor_dropout.contains(t)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool all = dropout_channel == Channel::kAll;
    if (all || dropout_channel == Channel::kThetaY) m.theta_y = nan;
    if (all || dropout_channel == Channel::kThetaM) m.theta_m = nan;
    if (all || dropout_channel == Channel::kTorque) m.torque_measured = nan;
    bits |= fault::kSensor;
  }
  return bits;
}

}  // namespace active_yoke
