#include "active_yoke/core/can/bus_load.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace active_yoke {
namespace can {

double heartbeatBitsPerSecond(double period_s) {
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    throw std::invalid_argument("heartbeat period = " + std::to_string(period_s) + " s: must be finite and > 0");
  }
  return canFrameBitsWorstCase(1) / period_s;
}

BusLoad estimateBusLoad(const SyncCycle& cycle, double cycle_rate, double bitrate, double background) {
  auto check = [](double v, const char* name, const char* unit, bool zero_ok) {
    if (!std::isfinite(v) || v < 0.0 || (!zero_ok && v == 0.0)) {
      throw std::invalid_argument(std::string("bus load ") + name + " = " + std::to_string(v) + " " + unit +
                                  (zero_ok ? ": must be finite and >= 0" : ": must be finite and > 0"));
    }
  };
  check(cycle_rate, "cycle_rate", "Hz", false);
  check(bitrate, "bitrate", "bit/s", false);
  check(background, "background", "bit/s", true);
  BusLoad b;
  b.bits_per_cycle_worst = canFrameBitsWorstCase(cycle.syncLength());
  b.bits_per_cycle_nominal = canFrameBitsNominal(cycle.syncLength());
  for (std::size_t i = 0; i < cycle.tpdoCount(); ++i) {
    b.bits_per_cycle_worst += canFrameBitsWorstCase(cycle.tpdo(i).length());
    b.bits_per_cycle_nominal += canFrameBitsNominal(cycle.tpdo(i).length());
  }
  for (std::size_t i = 0; i < cycle.rpdoCount(); ++i) {
    b.bits_per_cycle_worst += canFrameBitsWorstCase(cycle.rpdo(i).length());
    b.bits_per_cycle_nominal += canFrameBitsNominal(cycle.rpdo(i).length());
  }
  b.load_worst = (b.bits_per_cycle_worst * cycle_rate + background) / bitrate;
  b.load_nominal = (b.bits_per_cycle_nominal * cycle_rate + background) / bitrate;
  return b;
}

}  // namespace can
}  // namespace active_yoke
