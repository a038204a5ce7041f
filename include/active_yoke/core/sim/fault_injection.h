// Faults the simulated hardware can inject, for tests (times in sim seconds, sample time k T, the same in real time
// and lockstep):
//   current_spike:    {t_start, duration, amplitude [A]}  added to the reported motor current
//   sensor_dropout:   {t_start, duration, channel: all|theta_y|theta_m|torque (default all)}  the channel(s)
//                     reported NaN, flagged FAULT_SENSOR (a lost encoder, a broken potentiometer wire)
//   stuck_sensor:     {t_start, channel: theta_y|theta_m|torque, duration (default forever)}  the channel keeps
//                     the value it had at t_start
//   stale_publishing: {t_start, duration}  the sample is not published, the plant keeps running
#pragma once

#include <cstdint>
#include <limits>

namespace active_yoke {

struct FaultWindow {
  bool enabled = false;
  double t_start = 0.0;                                       // [s]
  double duration = std::numeric_limits<double>::infinity();  // [s]
  bool contains(double t) const { return enabled && t >= t_start && t < t_start + duration; }
};

struct InjectedMeasurement {
  double theta_y, theta_m, torque_measured, motor_current;
};

struct FaultInjection {
  enum class Channel { kThetaY, kThetaM, kTorque, kAll };
  FaultWindow current_spike;
  double spike_amplitude = 0.0;  // [A]
  FaultWindow sensor_dropout;
  Channel dropout_channel = Channel::kAll;
  FaultWindow stuck_sensor;
  Channel stuck_channel = Channel::kThetaY;
  FaultWindow stale_publishing;

  // Applies the measurement faults at sample time t [s]; returns fault bits (fault::kSensor). Allocation-free.
  std::uint32_t apply(double t, InjectedMeasurement& m);
  bool suppressPublishing(double t) const { return stale_publishing.contains(t); }

 private:
  bool stuck_captured_ = false;
  double stuck_value_ = 0.0;
};

}  // namespace active_yoke
