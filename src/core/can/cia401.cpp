#include "active_yoke/core/can/cia401.h"

#include <cmath>
#include <stdexcept>

namespace active_yoke {
namespace can {

AnalogInput::AnalogInput(const AnalogInputConfig& c) : c_(c) {
  const std::string w = "analog input '" + c.name + "' ";
  if (c.sub_index == 0 || c.sub_index == 255) {
    throw std::invalid_argument(w + "sub_index = " + std::to_string(c.sub_index) + ": allowed 1..254 (0x6401)");
  }
  if (!std::isfinite(c.gain) || c.gain == 0.0) {
    throw std::invalid_argument(w + "gain = " + std::to_string(c.gain) + ": must be finite and non-zero");
  }
  if (!std::isfinite(c.offset)) {
    throw std::invalid_argument(w + "offset = " + std::to_string(c.offset) + ": must be finite");
  }
  if (!std::isfinite(c.min) || !std::isfinite(c.max) || !(c.min < c.max)) {
    throw std::invalid_argument(w + "range [" + std::to_string(c.min) + ", " + std::to_string(c.max) +
                                "]: min and max must be finite with min < max");
  }
}

AnalogReading AnalogInput::convert(std::int16_t raw) const {
  AnalogReading r;
  const double v = c_.gain * raw + c_.offset;
  r.in_range = raw != INT16_MAX && raw != INT16_MIN && v >= c_.min && v <= c_.max;
  r.value = v - tare_;
  return r;
}

bool AnalogInput::tare(std::int16_t raw) {
  const double saved = tare_;
  tare_ = 0.0;
  const AnalogReading r = convert(raw);
  if (!r.in_range) {
    tare_ = saved;
    return false;
  }
  tare_ = r.value;
  return true;
}

}  // namespace can
}  // namespace active_yoke
