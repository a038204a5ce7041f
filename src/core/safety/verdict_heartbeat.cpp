#include "active_yoke/core/safety/verdict_heartbeat.h"

#include <chrono>
#include <random>

namespace active_yoke {

std::uint32_t makeRunId() {
  std::random_device rd;
  // random_device may be deterministic on some platforms: mix in the steady clock.
  const auto now = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  std::uint32_t id = rd() ^ static_cast<std::uint32_t>(now) ^ static_cast<std::uint32_t>(now >> 32);
  return id == 0 ? 1u : id;
}

}  // namespace active_yoke
