// Sensor imperfections: offset, seeded Gaussian noise, then quantization, per channel.
#pragma once

#include <cstdint>
#include <random>

namespace active_yoke {

struct SensorChannelSpec {
  double offset = 0.0;     // added to the true value [channel unit]
  double noise_std = 0.0;  // standard deviation of white Gaussian noise [channel unit], >= 0
  double quantum = 0.0;    // quantization step [channel unit], 0 = none
};

struct SensorModelSpec {
  SensorChannelSpec theta_y;  // potentiometer [rad]
  SensorChannelSpec theta_m;  // resolver at the gear output [rad]
  SensorChannelSpec torque;   // torque sensor [N.m]
  std::uint64_t seed = 1;     // same seed, same noise sequence
};

class SensorModel {
 public:
  explicit SensorModel(const SensorModelSpec& spec = {});  // throws std::invalid_argument on bad values
  void reseed(std::uint64_t seed);
  double thetaY(double truth) { return apply(spec_.theta_y, truth); }
  double thetaM(double truth) { return apply(spec_.theta_m, truth); }
  double torque(double truth) { return apply(spec_.torque, truth); }
  const SensorModelSpec& spec() const { return spec_; }

 private:
  double apply(const SensorChannelSpec& ch, double truth);
  SensorModelSpec spec_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace active_yoke
