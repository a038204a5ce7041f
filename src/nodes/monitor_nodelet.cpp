// Monitor nodelet: see include/active_yoke/ros/monitor_nodelet.h and docs/safety.md (the safety chain).
//
// Deadline judging: core/safety/deadline_judge.h; the sample of a state carries its verdict on an earlier command.
// Staleness: in lockstep a ros::Timer on sim time against the states' header stamps (both /clock); in real time
// a steady timer on CLOCK_MONOTONIC against each state's monotonic arrival time (the header stamps are wall time).
#include "active_yoke/ros/monitor_nodelet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <pluginlib/class_list_macros.hpp>

#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/ros/sender_param.h"
#include "active_yoke/core/safety/verdict_heartbeat.h"
#include "active_yoke/ros/topic_queues.h"

namespace active_yoke {

namespace {
constexpr double kHeartbeatPeriod = 0.1;  // [s], ~10 Hz
constexpr double kThermalPersistPeriod = 1.0;  // [s] between writes of ~thermal_state
constexpr double kAwakeTickPeriod = 0.02;  // [s] wall, lockstep: awake_silence_'s ticks (5 in its 0.1 s max tick)

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}

MonitorNodelet::~MonitorNodelet() {
  thread_.stop();  // before the subscriptions and timers whose callbacks it runs
  state_sub_.shutdown();
  command_sub_.shutdown();
  reset_srv_.shutdown();
  stale_timer_.stop();
  heartbeat_timer_.stop();
  stale_steady_timer_.stop();
  awake_timer_.stop();
  diagnostics_timer_.stop();
  thermal_timer_.stop();
}

void MonitorNodelet::onInit() {
  ros::NodeHandle nh(getNodeHandle());
  nh.setCallbackQueue(&queue_);
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  int realtime_priority = 0;
  int cpu = -1;
  try {
    yoke_ = params::loadYokeConfigParam(pnh);
    monitor_ = std::make_unique<SafetyMonitor>(makeSafetyMonitorConfig(yoke_.safety, yoke_.samplePeriod()));
    double energy = 0.0, stamp = 0.0;
    if (pnh.getParam("thermal_state/energy", energy) && pnh.getParam("thermal_state/wall_time", stamp)) {
      // Written once a second: the last second before the old monitor went may have heated the motor at up to
      // the peak current, unrecorded; it cooled only after. A wall-clock step backwards gives a negative age: no
      // cooling then (restoreThermalState).
      const double ip = yoke_.safety.peak_current, ic = yoke_.safety.continuous_current;
      monitor_->restoreThermalState(energy + (ip * ip - ic * ic) * kThermalPersistPeriod,
                                    ros::WallTime::now().toSec() - stamp - kThermalPersistPeriod);
      thermal_restored_ = true;
      NODELET_WARN_STREAM(getName() << ": I2t state of an earlier monitor restored: " << 100.0 * monitor_->i2tFraction()
                                    << " % of the trip level");
    }
    startup_grace_ = params::getDouble(pnh, "startup_grace", 2.0, 0.0, 3600.0, "s");
    const bool lockstep = params::getBool(ros::NodeHandle(), "/active_yoke/lockstep", false);
    const auto command_slack = static_cast<std::uint64_t>(params::getInt(
        pnh, "command_slack_cycles", lockstep ? 200 : 2, 0, static_cast<int>(DeadlineJudge::kRing) - 2, "cycles"));
    deadline_ = std::make_unique<DeadlineJudge>(command_slack, startup_grace_);
    lockstep_ = lockstep;
    lockstep_stale_wall_ = params::getDouble(pnh, "lockstep_stale_wall", 0.5, 0.0, 3600.0, "s, wall clock");
    // A stray hw/command publisher must not answer for a dead controller (its deadline trip).
    controller_ = std::make_unique<SenderIdentity>(
        params::senderIdentityParam(pnh, nh.getNamespace(), "controller_publisher"));
    stand_in_ = std::make_unique<SenderIdentity>(
        params::senderIdentityParam(pnh, nh.getNamespace(), "handover_publisher"));
    verdict_msg_.sender = senderId(getName());
    verdict_msg_.monitor_run = makeRunId();
    verdict_msg_.resets = 0;
    realtime_priority = params::getInt(pnh, "realtime_priority", 0, 0, 99, "SCHED_FIFO priority, 0 = off");
    cpu = params::realtimeCpu(pnh, realtime_priority, lockstep);
    // Real time: a verdict that did not change is a heartbeat, and the hardware only needs one within
    // safety.verdict_timeout; a change (trip, reset) is published at once. Every state by default: each skipped
    // verdict takes a cycle off how long a delayed monitor is tolerated, and the receivers take verdicts without
    // a wake-up of their own. Lockstep: every state is answered (the hardware waits for it).
    const int max_every = std::max(1, static_cast<int>(std::llround(yoke_.safety.verdict_timeout * yoke_.rate_hz)) / 4);
    verdict_every_ = static_cast<std::uint64_t>(
        lockstep ? 1 : params::getInt(pnh, "verdict_every", 1, 1, max_every, "cycles"));
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;
  }

  // 16, not 1: a trip published just before a heartbeat must reach a lagging subscriber (a recorder) too.
  safety_pub_ = nh.advertise<SafetyState>("safety/state", 16, /*latch=*/true);
  // Latched: a hardware or controller whose subscription connects after a verdict was sent gets the newest one at
  // once (in lockstep nothing else would come: the hardware waits for it before the next state).
  verdict_pub_ = nh.advertise<SafetyVerdict>("safety/verdict", kCycleTopicQueue, /*latch=*/true);
  publishState();  // latched "not tripped" so the hardware and the controller have a verdict from the start

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  // Every state counts (I2t integrates them, the peak tolerance counts them): a monitor that falls behind
  // catches up rather than drops.
  state_sub_ = nh.subscribe("hw/state", kCycleTopicQueue, &MonitorNodelet::onState, this, hints);
  ros::NodeHandle command_nh(nh);
  command_nh.setCallbackQueue(lockstep_ ? &queue_ : &command_queue_);
  command_sub_ = command_nh.subscribe("hw/command", kCycleTopicQueue, &MonitorNodelet::onCommand, this, hints);
  reset_srv_ = nh.advertiseService("safety/reset", &MonitorNodelet::onReset, this);

  start_time_ = now();
  const double stale_period = std::max(yoke_.safety.state_timeout / 4.0, yoke_.samplePeriod());
  // Judged at the time the check was due, not when this thread got to it: the states published before then are
  // already ahead of it in this queue, so a monitor thread delayed by the scheduler does not see its own delay
  // as a stale hardware.
  if (lockstep_) {
    stale_timer_ = nh.createTimer(ros::Duration(stale_period), [this](const ros::TimerEvent& e) {
      onStaleTimer((e.current_expected.isZero() ? ros::Time::now() : e.current_expected).toSec());
    });
  } else {
    stale_steady_timer_ = nh.createSteadyTimer(ros::WallDuration(stale_period), [this](const ros::SteadyTimerEvent& e) {
      onStaleTimer(e.current_expected.isZero() ? now() : e.current_expected.toSec());
    });
  }
  heartbeat_timer_ = nh.createTimer(ros::Duration(kHeartbeatPeriod), &MonitorNodelet::onHeartbeat, this);
  if (lockstep_) {
    awake_timer_ = nh.createSteadyTimer(ros::WallDuration(kAwakeTickPeriod),
                                        [this](const ros::SteadyTimerEvent&) { awake_silence_.tick(steadySeconds()); });
  }

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID(nh.getNamespace() + " yoke");
  updater_->add("safety monitor", this, &MonitorNodelet::diagnose);
  diagnostics_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_->force_update(); });
  // Once a second (one XML-RPC call to the master, a millisecond, well inside verdict_timeout).
  thermal_timer_ = nh.createWallTimer(ros::WallDuration(kThermalPersistPeriod), [this](const ros::WallTimerEvent&) { persistThermalState(); });

  // One below the loop and the controller: the monitor must keep up, but never delay a command.
  const int priority = lockstep_ ? 0 : std::max(0, realtime_priority - 1);
  thread_.start(&queue_, priority, [this, priority](const std::string& why) {
    NODELET_WARN("%s: real-time setup (SCHED_FIFO %d, locked memory, ~cpu) partly refused: %s",
                 getName().c_str(), priority, why.c_str());
  }, threadName(getName(), "monitor"), cpu);

  const SafetyLimits& s = yoke_.safety;
  NODELET_INFO_STREAM(getName() << ": peak " << s.peak_current << " A for " << s.peak_tolerance_time
                                << " s, continuous " << s.continuous_current << " A, state_timeout "
                                << s.state_timeout << " s, deadline_miss_cycles " << s.deadline_miss_cycles
                                << ", instability detector " << s.oscillation.band_low_hz << "-"
                                << s.oscillation.band_high_hz << " Hz (window " << s.oscillation.window << " s, "
                                << s.oscillation.rms_threshold << " rad/s RMS)"
                                << ", startup_grace " << startup_grace_ << " s, command_slack "
                                << deadline_->commandSlack() << " cycles");
}

double MonitorNodelet::now() const {
  return lockstep_ ? ros::Time::now().toSec() : ros::SteadyTime::now().toSec();
}

void MonitorNodelet::onCommand(const ros::MessageEvent<const MotorCommand>& event) {
  const bool stand_in = stand_in_holds_ && !stand_in_->open();
  const SenderIdentity& holder = stand_in ? *stand_in_ : *controller_;
  if (!holder.accepts(event.getPublisherName(), event.getConstMessage()->sender)) {
    const SenderIdentity& other = stand_in ? *controller_ : *stand_in_;
    if (!other.open() && other.accepts(event.getPublisherName(), event.getConstMessage()->sender)) {
      ++not_holder_commands_;  // the party of the hand-over that does not hold the commands now
      return;
    }
    ++refused_commands_;
    NODELET_WARN_THROTTLE(1.0, "%s: hw/command from '%s' not counted (only '%s' answers for the controller); "
                          "%llu so far", getName().c_str(), event.getPublisherName().c_str(),
                          holder.allowed().c_str(), static_cast<unsigned long long>(refused_commands_));
    return;
  }
  deadline_->onCommand(event.getConstMessage()->cycle);
}

void MonitorNodelet::onState(const YokeState::ConstPtr& state) {
  if (!lockstep_) command_queue_.callAvailable();  // the commands that came since the last state
  if (state->run_id != hw_run_) {
    // A restarted hardware counts its cycles from 0 again: judge its states (the trip latch, the I2t model and
    // the detector carry over), and say which run each verdict is about, so that a verdict on the old run does
    // not count for the new one (core/safety/verdict_heartbeat.h).
    if (samples_judged_ > 0) {
      monitor_->beginRun();
      deadline_->restart();
      ++hw_restarts_;
    }
    hw_run_ = state->run_id;
  }
  // The commands answering this state (and, in real time, the ones taken at the next) are judged against the
  // holder it names: the holder changes only while the drive is disabled, when a missing command is no hazard.
  stand_in_holds_ = state->command_holder == YokeState::COMMANDS_STAND_IN;
  const double t = lockstep_ ? state->header.stamp.toSec() : now();
  const DeadlineJudge::Verdict verdict = deadline_->onState(state->cycle, t);
  if (verdict == DeadlineJudge::Verdict::kRepeated) {  // a re-sent state (lockstep t_0): answered, not re-judged
    publishVerdict();
    return;
  }
  if (samples_judged_ == 0 && !thermal_restored_ && state->verdict_cycle > 0) {
    // Another monitor judged this run before us (a reload) and left no thermal state: assume the worst, a motor
    // just below its I2t trip level, never a cold one.
    monitor_->restoreThermalState(std::numeric_limits<double>::quiet_NaN(), 0.0);
    NODELET_WARN_STREAM(getName() << ": started on a running hardware without a persisted I2t state: assuming "
                                     "the worst case (the trip level); it cools at the continuous current");
  }
  YokeSample s;
  s.t = t;
  s.cycle = state->cycle;
  s.theta_y = state->theta_y;
  s.omega_y = state->omega_y;
  s.torque_measured = state->torque_measured;
  s.motor_current = state->motor_current;
  s.theta_m = state->theta_m;
  s.drive_fault = state->drive_state == YokeState::DRIVE_FAULT;
  s.sensor_fault = (state->fault_bits & YokeState::FAULT_SENSOR) != 0;
  // A missing command of a disabled drive is no hazard (no torque): only an enabled drive's controller must keep
  // its deadline. So a suite shut down in order (drives disabled first, then the nodes) does not trip.
  s.command_received = verdict == DeadlineJudge::Verdict::kOnTime || state->drive_state != YokeState::DRIVE_ENABLED;
  awake_silence_.heard(steadySeconds());
  last_state_enabled_ = state->drive_state == YokeState::DRIVE_ENABLED;
  ++states_;

  monitor_->update(s);
  ++samples_judged_;
  // The trip's latency as the hardware measured it: the first state that carries the trip after it latched.
  if (monitor_->tripped() && latency_cycles_ < 0 && (state->fault_bits & YokeState::FAULT_SAFETY_TRIP) &&
      state->cycle > monitor_->tripCycle() && state->trip_latency_cycles >= 0) {
    latency_cycles_ = state->trip_latency_cycles;
    publishState();
  }
  publishIfChanged();  // a change is published at once
  if (state->cycle % verdict_every_ == 0) publishVerdict();
}

void MonitorNodelet::onStaleTimer(double due) {
  // A hardware never seen is only judged after the start-up grace (nodes start in any order); checkStale()
  // starts its clock at its first call.
  if (!monitor_->hasSample() && !grace_over_) {
    if (due - start_time_ < startup_grace_) return;
    grace_over_ = true;
  }
  // Lockstep: /clock reaches this node over its own connection and may run ahead of hw/state still in flight
  // (always so with plain nodes under load). A state is only missing once none has come while this monitor was
  // awake for a while in wall time too (AwakeSilence: not while it was itself stopped); a stale hardware in
  // lockstep costs the clock a timeout per cycle, so it still trips.
  if (lockstep_ && monitor_->hasSample()) {
    awake_silence_.tick(steadySeconds());
    if (awake_silence_.silence() < lockstep_stale_wall_) return;
  }
  // The same rule as for commands: a hardware whose last state showed its drive disabled holds no torque, and
  // it cannot be enabled again without states this monitor judges (the verdict's freshness); in real time its
  // silence is a node shut down in order, not a hazard.
  if (!lockstep_ && monitor_->hasSample() && !last_state_enabled_) return;
  monitor_->checkStale(due);
  publishIfChanged();
}

void MonitorNodelet::onHeartbeat(const ros::TimerEvent&) { publishState(); }

void MonitorNodelet::publishVerdict() {
  verdict_msg_.header.stamp = ros::Time::now();
  verdict_msg_.cycle = monitor_->hasSample() ? monitor_->lastSample().cycle : 0;
  verdict_msg_.samples_judged = samples_judged_;
  verdict_msg_.run_id = hw_run_;
  verdict_msg_.tripped = monitor_->tripped();
  verdict_msg_.reason = static_cast<std::uint8_t>(monitor_->reason());
  verdict_msg_.trip_cycle = monitor_->tripped() ? monitor_->tripCycle() : 0;
  const SafetyVerdict::Ptr out = verdict_pool_.acquire();
  *out = verdict_msg_;
  verdict_pub_.publish(out);
}

void MonitorNodelet::publishIfChanged() {
  if (monitor_->tripped() == published_tripped_) return;
  publishState();
  publishVerdict();
  if (monitor_->tripped()) {
    NODELET_ERROR_STREAM(getName() << ": TRIPPED (" << tripReasonName(monitor_->reason()) << ") at cycle "
                                   << monitor_->tripCycle() << ": " << monitor_->detail());
  }
}

void MonitorNodelet::publishState() {
  const bool tripped = monitor_->tripped();
  state_msg_.header.stamp = ros::Time::now();
  state_msg_.tripped = tripped;
  state_msg_.reason = static_cast<std::uint8_t>(monitor_->reason());
  state_msg_.detail = monitor_->detail();
  state_msg_.cycle = tripped ? monitor_->tripCycle() : 0;
  state_msg_.current_rms = monitor_->currentRms();
  state_msg_.i2t_fraction = monitor_->i2tFraction();
  state_msg_.oscillation_energy = monitor_->oscillationLevel();
  if (!tripped) latency_cycles_ = -1;
  state_msg_.latency_cycles = latency_cycles_;
  state_msg_.latency = latency_cycles_ >= 0 ? static_cast<double>(latency_cycles_) * yoke_.samplePeriod() : 0.0;
  safety_pub_.publish(state_msg_);
  published_tripped_ = tripped;
}

bool MonitorNodelet::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (!monitor_->tripped()) {
    res.success = true;
    res.message = "not tripped: nothing to re-arm";
    // Still counted: a reloaded monitor is untripped while the hardware keeps the old trip latched until it sees
    // a reset (core/safety/trip_latch.h); this call is that operator's reset.
    ++verdict_msg_.resets;
    publishVerdict();
    return true;
  }
  const std::string reason = tripReasonName(monitor_->reason());
  if (monitor_->reset(now())) {
    res.success = true;
    res.message = "re-armed after " + reason + "; re-enable the drive with hw/enable";
    ++verdict_msg_.resets;
    NODELET_WARN_STREAM(getName() << ": " << res.message);
  } else {
    res.success = false;
    res.message = "still tripped (" + reason + "): " + monitor_->resetRefusal();
  }
  publishIfChanged();
  return true;
}

void MonitorNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const SafetyLimits& lim = yoke_.safety;
  if (monitor_->tripped()) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "tripped: %s", tripReasonName(monitor_->reason()));
  } else if (monitor_->currentRms() > lim.continuous_current || monitor_->i2tFraction() > 0.5) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "current above the continuous limit");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "armed");
  }
  status.add("trip reason", tripReasonName(monitor_->reason()));
  status.add("trip detail", monitor_->detail());
  status.add("trip cycle", monitor_->tripCycle());
  status.add("hardware restarts seen", hw_restarts_);
  status.add("trip latency [cycles] (violating sample -> zero torque, from the hardware)", latency_cycles_);
  status.add("current RMS [A]", monitor_->currentRms());
  status.add("continuous current limit [A]", lim.continuous_current);
  status.add("peak current limit [A]", lim.peak_current);
  status.add("I2t fraction [-] (1 = trip)", monitor_->i2tFraction());
  status.add("oscillation level [-] (1 = trip)", monitor_->oscillationLevel());
  status.add("consecutive cycles without command", monitor_->missedCommandCycles());
  status.add("missed commands (total)", deadline_->missedTotal());
  status.add("states received", states_);
  status.add("refused commands (not the controller)", refused_commands_);
  status.add("commands holder", stand_in_holds_ ? stand_in_->allowed() : controller_->allowed());
  status.add("commands of the hand-over's other party (not counted)", not_holder_commands_);
  status.add("clock", lockstep_ ? "sim time (/clock)" : "CLOCK_MONOTONIC");
}

}  // namespace active_yoke

namespace active_yoke {
void MonitorNodelet::persistThermalState() {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  pnh.setParam("thermal_state/energy", monitor_->i2tEnergy());
  pnh.setParam("thermal_state/wall_time", ros::WallTime::now().toSec());
}
}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::MonitorNodelet, nodelet::Nodelet)
