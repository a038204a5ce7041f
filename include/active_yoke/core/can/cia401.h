// CiA 401 generic I/O module, analogue inputs: "read analogue input 16-bit" (0x6401:sub, INTEGER16), scaled
// to SI by a calibration gain and offset (value = gain * raw + offset), checked against the sensor's range
// (beyond it, or at the converter's end stops 0x7FFF / 0x8000 that CiA 401 modules report for over- and
// under-range, the reading is a sensor fault), with an optional tare as the mock hardware applies at enable.
#pragma once

#include <cstdint>
#include <string>

namespace active_yoke {
namespace can {

constexpr std::uint16_t kAnalogInput16Index = 0x6401;

struct AnalogInputConfig {
  std::string name;       // e.g. "torque_sensor", "potentiometer", for messages
  std::uint8_t sub_index = 1;  // 0x6401 sub-index (channel 1..254)
  double gain = 1.0;      // SI units per count, e.g. [N.m/count] or [rad/count]; finite, != 0
  double offset = 0.0;    // SI value at raw 0, e.g. [N.m] or [rad]; finite
  double min = 0.0;       // valid range of the scaled value (before tare), same unit; finite, min < max
  double max = 0.0;
};

struct AnalogReading {
  double value = 0.0;      // gain * raw + offset - tare [SI]
  bool in_range = false;   // false: sensor fault (out of range or converter end stop)
};

class AnalogInput {
 public:
  // Throws std::invalid_argument naming the input, the field, the value and the allowed range.
  explicit AnalogInput(const AnalogInputConfig& config);

  AnalogReading convert(std::int16_t raw) const;
  // Makes the present reading zero (subtracted from later readings); false (tare unchanged) if it is out
  // of range.
  bool tare(std::int16_t raw);
  void clearTare() { tare_ = 0.0; }
  double tareValue() const { return tare_; }
  const AnalogInputConfig& config() const { return c_; }

 private:
  AnalogInputConfig c_;
  double tare_ = 0.0;
};

}  // namespace can
}  // namespace active_yoke
