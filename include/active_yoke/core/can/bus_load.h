// Bus-load estimate of one bus, for the diagnostics (warn above 70 %) and docs/can.md: the cycle's SYNC,
// TPDOs and RPDOs at the cycle rate, plus background traffic (heartbeats), in bits on the wire with and
// without worst-case bit stuffing.
#pragma once

#include "active_yoke/core/can/sync_cycle.h"

namespace active_yoke {
namespace can {

struct BusLoad {
  unsigned bits_per_cycle_worst = 0;    // SYNC + every PDO of the cycle, worst-case stuffing [bits]
  unsigned bits_per_cycle_nominal = 0;  // the same without stuff bits [bits]
  double load_worst = 0.0;              // fraction of the bitrate, background included [-]
  double load_nominal = 0.0;            // [-]
};

// Heartbeat traffic of one node with producer period period_s [s]: one 1-byte frame per period [bits/s].
double heartbeatBitsPerSecond(double period_s);

// cycle_rate [Hz] > 0, bitrate [bit/s] > 0, background [bits/s] >= 0 (worst case, e.g. the heartbeats).
// Throws std::invalid_argument naming the parameter.
BusLoad estimateBusLoad(const SyncCycle& cycle, double cycle_rate, double bitrate, double background = 0.0);

}  // namespace can
}  // namespace active_yoke
