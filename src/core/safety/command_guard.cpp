#include "active_yoke/core/safety/command_guard.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace active_yoke {

CommandGuard::CommandGuard(const CommandGuardConfig& config) : config_(config) {
  if (!std::isfinite(config.hard_torque_clamp) || config.hard_torque_clamp <= 0.0) {
    std::ostringstream os;
    os << "hard_torque_clamp = " << config.hard_torque_clamp << ": must be a finite number > 0 [N.m]";
    throw std::invalid_argument(os.str());
  }
  if (config.watchdog_cycles < 1) {
    std::ostringstream os;
    os << "watchdog_cycles = " << config.watchdog_cycles << ": must be an integer >= 1 [cycles]";
    throw std::invalid_argument(os.str());
  }
}

std::uint32_t CommandGuard::screen(double torque, std::uint64_t cycle, CommandSample& out) {
  out.cycle = cycle;
  out.valid = true;
  if (!std::isfinite(torque)) {
    out.torque = 0.0;
    return fault::kNonfiniteCommand;
  }
  out.torque = torque;
  return 0;
}

void CommandGuard::arm(std::uint64_t cycle) { armed_cycle_ = cycle; }

GuardOutput CommandGuard::apply(std::uint64_t cycle, const CommandSample& latest, bool drive_enabled,
                                std::uint32_t reception_faults) {
  GuardOutput out;
  out.fault_bits = reception_faults;
  if (!drive_enabled) return out;

  // A command from before the arming, or from a "future" cycle (a restarted peer), is not fresh.
  const bool usable = latest.valid && latest.cycle >= armed_cycle_ && latest.cycle <= cycle;
  const std::uint64_t reference = usable ? latest.cycle : armed_cycle_;
  const std::uint64_t age = cycle >= reference ? cycle - reference : 0;
  if (age >= static_cast<std::uint64_t>(config_.watchdog_cycles)) {
    out.fault_bits |= fault::kCommandTimeout;
    ++timeout_cycles_;
    return out;
  }
  if (!usable) return out;  // grace period after arming: nothing to hold yet, zero torque

  const double limit = config_.hard_torque_clamp;
  out.torque = latest.torque;
  if (out.torque > limit || out.torque < -limit) {
    out.torque = out.torque > 0.0 ? limit : -limit;
    out.fault_bits |= fault::kTorqueClamped;
    ++clamped_cycles_;
  }
  return out;
}

}  // namespace active_yoke
