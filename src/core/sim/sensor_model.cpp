#include "active_yoke/core/sim/sensor_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace {

void require(bool ok, const std::string& field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(os.str());
}

void check(const SensorChannelSpec& ch, const std::string& name) {
  require(std::isfinite(ch.offset), "sensors." + name + ".offset", ch.offset, "finite [channel unit]");
  require(std::isfinite(ch.noise_std) && ch.noise_std >= 0.0, "sensors." + name + ".noise_std", ch.noise_std,
          "a finite number >= 0 [channel unit]");
  require(std::isfinite(ch.quantum) && ch.quantum >= 0.0, "sensors." + name + ".quantum", ch.quantum,
          "a finite number >= 0 [channel unit] (0 = no quantization)");
}

}  // namespace

SensorModel::SensorModel(const SensorModelSpec& spec) : spec_(spec), rng_(spec.seed) {
  check(spec_.theta_y, "theta_y");
  check(spec_.theta_m, "theta_m");
  check(spec_.torque, "torque");
}

void SensorModel::reseed(std::uint64_t seed) {
  spec_.seed = seed;
  rng_.seed(seed);
  normal_.reset();  // drop a cached second variate so the sequence depends on the seed only
}

double SensorModel::apply(const SensorChannelSpec& ch, double truth) {
  // A variate is drawn on every call, even with noise_std = 0, so that turning one channel's noise on or
  // off does not change the noise sequence seen by the others.
  const double n = normal_(rng_);
  const double v = truth + ch.offset + ch.noise_std * n;
  if (ch.quantum > 0.0) return ch.quantum * std::round(v / ch.quantum);  // nearest level, ties away from 0
  return v;
}

}  // namespace active_yoke
