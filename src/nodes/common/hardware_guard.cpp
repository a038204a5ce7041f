#include "active_yoke/ros/hardware_guard.h"

#include <utility>

#include "active_yoke/YokeState.h"

namespace active_yoke {

static_assert(fault::kCommandTimeout == YokeState::FAULT_COMMAND_TIMEOUT, "fault bit mismatch");
static_assert(fault::kNonfiniteCommand == YokeState::FAULT_NONFINITE_COMMAND, "fault bit mismatch");
static_assert(fault::kUnauthorizedCommand == YokeState::FAULT_UNAUTHORIZED_COMMAND, "fault bit mismatch");
static_assert(fault::kTorqueClamped == YokeState::FAULT_TORQUE_CLAMPED, "fault bit mismatch");
static_assert(fault::kSafetyTrip == YokeState::FAULT_SAFETY_TRIP, "fault bit mismatch");
static_assert(fault::kSensor == YokeState::FAULT_SENSOR, "fault bit mismatch");
static_assert(fault::kDrive == YokeState::FAULT_DRIVE, "fault bit mismatch");

HardwareGuard::HardwareGuard(const CommandGuardConfig& config, SenderIdentity authorized)
    : guard_(config), authorized_(std::move(authorized)) {}

bool HardwareGuard::onCommand(const ros::MessageEvent<const MotorCommand>& event) {
  if (!authorized_.accepts(event.getPublisherName(), event.getConstMessage()->sender)) {
    unauthorized_.fetch_add(1, std::memory_order_relaxed);
    pending_faults_.fetch_or(fault::kUnauthorizedCommand, std::memory_order_relaxed);
    return false;
  }
  const MotorCommand& msg = *event.getConstMessage();
  const std::uint64_t produced = produced_.load(std::memory_order_acquire);
  if (msg.cycle > produced) {
    future_.fetch_add(1, std::memory_order_relaxed);  // never the newest: it would silence the real ones
    return true;
  }
  if (!CommandGuard::supersedes(msg.cycle, latest_cycle_.load(std::memory_order_acquire), produced)) {
    older_.fetch_add(1, std::memory_order_relaxed);
    return true;  // the controller's own, only late: not an intruder
  }
  CommandSample sample;
  const std::uint32_t bits = CommandGuard::screen(msg.torque, msg.cycle, sample);
  if (bits) {
    nonfinite_.fetch_add(1, std::memory_order_relaxed);
    pending_faults_.fetch_or(bits, std::memory_order_relaxed);
  }
  latest_.write(sample);
  // Published after the box write, so a reader that sees this cycle also finds the sample in the box.
  latest_cycle_.store(static_cast<std::int64_t>(msg.cycle), std::memory_order_release);
  return true;
}

GuardOutput HardwareGuard::step(std::uint64_t cycle, bool drive_enabled) {
  CommandSample sample;
  latest_.read(sample);
  const std::uint32_t reception = pending_faults_.exchange(0, std::memory_order_relaxed);
  const GuardOutput out = guard_.apply(cycle, sample, drive_enabled, reception);
  timeout_cycles_.store(guard_.timeoutCycles(), std::memory_order_relaxed);
  clamped_cycles_.store(guard_.clampedCycles(), std::memory_order_relaxed);
  return out;
}

}  // namespace active_yoke
