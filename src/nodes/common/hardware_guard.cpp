#include "active_yoke/ros/hardware_guard.h"

#include <chrono>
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
    : HardwareGuard(config, std::move(authorized), SenderIdentity("", "")) {}

HardwareGuard::HardwareGuard(const CommandGuardConfig& config, SenderIdentity authorized, SenderIdentity stand_in)
    : guard_(config), authorized_(std::move(authorized)), stand_in_(std::move(stand_in)) {}

bool HardwareGuard::onCommand(const ros::MessageEvent<const MotorCommand>& event) {
  const MotorCommand& msg = *event.getConstMessage();
  const std::uint64_t produced = produced_.load(std::memory_order_acquire);
  // The holder named by the state this command answers (a command for a state not produced yet, refused below,
  // is judged against the newest one).
  const std::uint64_t answered = msg.cycle <= produced ? msg.cycle : produced;
  const bool stand_in_holds = !stand_in_.open() && produced - answered < kHolderRing &&
                              holders_[answered % kHolderRing].load(std::memory_order_relaxed) == YokeState::COMMANDS_STAND_IN;
  const SenderIdentity& holder = stand_in_holds ? stand_in_ : authorized_;
  if (!holder.accepts(event.getPublisherName(), msg.sender)) {
    const SenderIdentity& other = stand_in_holds ? authorized_ : stand_in_;
    if (!other.open() && other.accepts(event.getPublisherName(), msg.sender)) {
      not_holder_.fetch_add(1, std::memory_order_relaxed);  // the hand-over's other party: not an intruder
      return false;
    }
    unauthorized_.fetch_add(1, std::memory_order_relaxed);
    pending_faults_.fetch_or(fault::kUnauthorizedCommand, std::memory_order_relaxed);
    return false;
  }
  if (stand_in_holds)
    stand_in_last_ns_.store(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch()).count(),
                            std::memory_order_relaxed);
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
