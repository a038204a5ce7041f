#include "active_yoke/ros/mock_hardware_nodelet.h"
#include "active_yoke/ros/wait_for_subscriber.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/names.h>
#include <sensor_msgs/JointState.h>

#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/ros/realtime_priority.h"
#include "active_yoke/ros/topic_queues.h"

namespace active_yoke {
namespace {

// Sample instant of cycle k in lockstep: k T exactly, in integer nanoseconds (the lockstep clock uses the
// same formula, so k = round(t / T) is exact).
ros::Time stampForCycle(std::uint64_t k, double period) {
  const std::uint64_t period_ns = static_cast<std::uint64_t>(std::llround(period * 1e9));
  ros::Time t;
  t.fromNSec(k * period_ns);
  return t;
}

std::string lastNameComponent(const std::string& ns) {
  const auto slash = ns.find_last_of('/');
  return slash == std::string::npos ? ns : ns.substr(slash + 1);
}

}  // namespace

MockHardwareNodelet::~MockHardwareNodelet() {
  running_ = false;
  if (loop_thread_.joinable()) loop_thread_.join();
  if (control_spinner_) control_spinner_->stop();
}

void MockHardwareNodelet::onInit() {
  try {
    setup();
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;  // the manager's load fails; the launch file marks the loader required
  }
}

void MockHardwareNodelet::setup() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  yoke_ = params::getString(pnh, "yoke", lastNameComponent(nh.getNamespace()));
  if (yoke_.empty()) throw params::ParamError(pnh.resolveName("yoke") + ": empty (run inside a yoke namespace)");
  config_ = params::loadYokeConfigParam(pnh);
  const auto scenario = params::loadScenarioConfigParam(pnh);
  lockstep_ = pnh.hasParam("lockstep") ? params::getBool(pnh, "lockstep", false)
                                       : params::getBool(ros::NodeHandle(), "/active_yoke/lockstep", false);
  lockstep_timeout_ = params::getDouble(pnh, "lockstep_timeout", 1.5, 1e-3, 60.0, "s");
  const bool auto_enable = params::getBool(pnh, "auto_enable", true);
  const bool publish_joint_states = params::getBool(pnh, "publish_joint_states", true);
  // 10: 100 Hz is plenty for robot_state_publisher and RViz, and 1 kHz per yoke cost the recorder and
  // robot_state_publisher a fifth of a 2-core machine in the real-time simulation (hw/state has every cycle).
  joint_state_divider_ = params::getInt(pnh, "joint_state_divider", 10, 1, 1000, "cycles");
  realtime_priority_ = params::getInt(pnh, "realtime_priority", 0, 0, 99, "SCHED_FIFO priority, 0 = off");
  // Realtime mode: node (e.g. /record) that must subscribe hw/state before sample 0 ("" = start at once).
  wait_for_subscriber_ = params::getString(pnh, "wait_for_subscriber", "");
  std::string authorized = params::getString(pnh, "authorized_publisher", "");
  if (!authorized.empty() && authorized.front() != '/')
    authorized = ros::names::append(nh.getNamespace(), authorized);
  faults_ = readMockFaults(pnh);

  PlantSimConfig psc = makePlantSimConfig(config_, scenario ? scenario->sensors : SensorModelSpec{});
  // The drive's command pipeline is modelled here rather than in YokePlantSim so that a disable also
  // cuts the torque already in the pipeline, as a real drive's disable does.
  command_delay_ = psc.command_delay;
  psc.command_delay = 0;
  try {
    plant_ = std::make_unique<YokePlantSim>(psc, scenario ? scenario->pilot : PilotModel{});
  } catch (const std::exception& e) {
    throw params::ParamError(pnh.resolveName("config_file") + ": plant simulation: " + e.what());
  }
  period_ = plant_->samplePeriod();
  pipeline_.assign(static_cast<std::size_t>(command_delay_), 0.0);

  CommandGuardConfig gc;
  gc.hard_torque_clamp = config_.safety.hard_torque_clamp;
  gc.watchdog_cycles = config_.safety.watchdog_cycles;
  try {
    guard_ = std::make_unique<HardwareGuard>(gc, authorized);
  } catch (const std::exception& e) {
    throw params::ParamError(pnh.resolveName("config_file") + ": safety: " + e.what());
  }
  if (authorized.empty())
    NODELET_WARN("~authorized_publisher is empty: hw/command is accepted from ANY publisher");

  if (lockstep_) {
    bool sim_time = false;
    ros::NodeHandle().param("/use_sim_time", sim_time, false);
    if (!sim_time) NODELET_WARN("lockstep mode without /use_sim_time: other nodes will not follow /clock");
  }

  // Publishers: hw/state every cycle; /joint_states for robot_state_publisher.
  state_pub_ = nh.advertise<YokeState>("hw/state", kCycleTopicQueue);
  if (publish_joint_states) joint_pub_ = nh.advertise<sensor_msgs::JointState>("/joint_states", kCycleTopicQueue);

  // Control subscriptions on their own queue and thread.
  ros::NodeHandle control_nh(nh);
  control_nh.setCallbackQueue(&control_queue_);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  command_sub_ = control_nh.subscribe("hw/command", 4, &MockHardwareNodelet::onCommand, this, hints);
  safety_sub_ = control_nh.subscribe("safety/state", 4, &MockHardwareNodelet::onSafety, this, hints);

  enable_srv_ = nh.advertiseService("hw/enable", &MockHardwareNodelet::onEnable, this);

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID(yoke_ + "_mock_drive");
  updater_->add("loop", this, &MockHardwareNodelet::diagnose);
  diag_last_time_ = std::chrono::steady_clock::now();
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { updater_->update(); });

  if (auto_enable) {
    drive_state_ = YokeState::DRIVE_ENABLED;
    guard_->arm(0);
  }
  drive_state_shared_ = drive_state_;

  NODELET_INFO("%s: mock hardware for '%s', %s mode, %.1f Hz, command delay %d, scenario %s, authorized "
               "publisher '%s'", getName().c_str(), yoke_.c_str(), lockstep_ ? "lockstep" : "realtime",
               1.0 / period_, command_delay_, scenario ? scenario->name.c_str() : "(none: free yoke)",
               authorized.c_str());

  if (lockstep_) {
    clock_sub_ = control_nh.subscribe("/clock", 4, &MockHardwareNodelet::onClock, this, hints);
    lockstep_timer_ = control_nh.createWallTimer(
        ros::WallDuration(std::min(0.01, lockstep_timeout_ / 4.0)), &MockHardwareNodelet::onLockstepTimer, this);
    control_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &control_queue_);
    control_spinner_->start();
  } else {
    control_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &control_queue_);
    control_spinner_->start();
    running_ = true;
    loop_thread_ = std::thread(&MockHardwareNodelet::realtimeLoop, this);
  }
}

// ---- cycle -------------------------------------------------------------------------------------------

void MockHardwareNodelet::updateDriveState() {
  cycle_faults_ = 0;
  const bool tripped = tripped_.load(std::memory_order_acquire);
  const int request = enable_request_.exchange(-1, std::memory_order_acq_rel);
  if (tripped) {
    drive_state_ = YokeState::DRIVE_DISABLED;
    cycle_faults_ |= fault::kSafetyTrip;
  } else if (request == 1 && drive_state_ != YokeState::DRIVE_ENABLED) {
    drive_state_ = YokeState::DRIVE_ENABLED;
    guard_->arm(plant_->cycle());
  }
  if (request == 0) drive_state_ = YokeState::DRIVE_DISABLED;
  drive_state_shared_.store(drive_state_, std::memory_order_relaxed);
}

void MockHardwareNodelet::stepAndPublish(const ros::Time& stamp) {
  updateDriveState();
  const bool enabled = drive_state_ == YokeState::DRIVE_ENABLED;
  const GuardOutput out = guard_->step(plant_->cycle(), enabled);
  cycle_faults_ |= out.fault_bits;

  if (!enabled) {
    // A disabled drive produces no torque, including what was already in its pipeline.
    std::fill(pipeline_.begin(), pipeline_.end(), 0.0);
    torque_now_ = 0.0;
  } else if (pipeline_.empty()) {
    torque_now_ = out.torque;
  } else {
    torque_now_ = pipeline_[pipeline_head_];
    pipeline_[pipeline_head_] = out.torque;
    pipeline_head_ = (pipeline_head_ + 1) % pipeline_.size();
  }
  plant_->command(torque_now_);
  plant_->advance();
  cycles_.fetch_add(1, std::memory_order_relaxed);
  publishCurrent(stamp);
}

void MockHardwareNodelet::publishCurrent(const ros::Time& stamp) {
  PlantMeasurement m = plant_->measure();
  // Torque acting during the coming period: the head of the pipeline (or the last applied without one).
  m.torque_applied = pipeline_.empty() ? torque_now_ : pipeline_[pipeline_head_];
  if (drive_state_ != YokeState::DRIVE_ENABLED) m.torque_applied = 0.0;
  m.motor_current = plant_->motorCurrent(m.torque_applied);
  std::uint32_t bits = cycle_faults_ | faults_.apply(m.t, m);
  if (!std::isfinite(m.theta_y) || !std::isfinite(m.theta_m) || !std::isfinite(m.torque_measured))
    bits |= fault::kSensor;
  cycle_faults_ = 0;

  // One small allocation per cycle: nodelet subscribers get the message by pointer (zero copy), so it
  // must not be reused after publishing.
  auto msg = boost::make_shared<YokeState>();
  msg->header.stamp = stamp;
  msg->cycle = m.cycle;
  msg->theta_y = m.theta_y;
  msg->theta_m = m.theta_m;
  msg->omega_y = m.omega_y;  // plant truth (a real drive: filtered difference of theta_y)
  msg->omega_m = m.omega_m;
  msg->torque_measured = m.torque_measured;
  msg->torque_applied = m.torque_applied;
  msg->motor_current = m.motor_current;
  msg->drive_state = drive_state_;
  msg->fault_bits = bits;

  published_current_ = !faults_.suppressPublishing(m.t);
  last_state_ = msg;
  if (!published_current_) return;
  state_pub_.publish(msg);
  published_.fetch_add(1, std::memory_order_relaxed);
  if (joint_pub_ && m.cycle % static_cast<std::uint64_t>(joint_state_divider_) == 0) {
    auto js = boost::make_shared<sensor_msgs::JointState>();
    js->header.stamp = stamp;
    js->name.assign(1, yoke_ + "_yoke_joint");
    js->position.assign(1, m.theta_y);
    js->velocity.assign(1, m.omega_y);
    js->effort.assign(1, m.torque_measured);
    joint_pub_.publish(js);
  }
}

void MockHardwareNodelet::realtimeLoop() {
  const std::string refused = setRealtimePriority(realtime_priority_);
  if (!refused.empty())
    NODELET_WARN("cannot set SCHED_FIFO priority %d: %s (running at normal priority)", realtime_priority_,
                 refused.c_str());
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(period_ * 1e9)));
  if (!wait_for_subscriber_.empty()) {
    // Recorded session: sample 0 only once the recorder listens, so the bag holds the whole scenario.
    const auto started = Clock::now();
    const std::vector<std::string> topics{getNodeHandle().resolveName("hw/state")};
    while (running_.load(std::memory_order_relaxed) && ros::ok() && !nodeSubscribesAll(wait_for_subscriber_, topics)) {
      if (std::chrono::duration<double>(Clock::now() - started).count() > 60.0) {
        NODELET_WARN("%s did not subscribe to hw/state within 60 s: starting anyway", wait_for_subscriber_.c_str());
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // The master lists a subscriber before its connection is up: give it a moment, or sample 0 is lost.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  auto next = Clock::now();
  updateDriveState();
  publishCurrent(ros::Time::now());
  while (running_.load(std::memory_order_relaxed) && ros::ok()) {
    next += period;
    std::this_thread::sleep_until(next);
    const auto lateness = Clock::now() - next;
    if (lateness >= period) {
      // Whole periods missed: skip those deadlines (counted) instead of bursting catch-up cycles.
      const auto missed = lateness / period;
      overruns_.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
      next += missed * period;
    }
    const double late_s = std::chrono::duration<double>(lateness).count();
    if (late_s > max_lateness_.load(std::memory_order_relaxed)) max_lateness_.store(late_s, std::memory_order_relaxed);
    stepAndPublish(ros::Time::now());
  }
}

// ---- lockstep ----------------------------------------------------------------------------------------

void MockHardwareNodelet::onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
  const double t = msg->clock.toSec();
  const long long k_signed = std::llround(t / period_);
  if (k_signed < 0) return;
  const auto k = static_cast<std::uint64_t>(k_signed);
  if (std::fabs(t - static_cast<double>(k) * period_) > 0.25 * period_)
    NODELET_WARN_THROTTLE(5.0, "/clock %.6f s is not a multiple of the period %.6f s: rate_hz mismatch?", t, period_);
  if (!started_) {
    started_ = true;
    updateDriveState();
    publishCurrent(stampForCycle(plant_->cycle(), period_));
  } else if (k == plant_->cycle() && !have_pending_) {
    // Repeated tick (the clock re-sends t_k while waiting at start-up): re-send the same state.
    if (published_current_ && last_state_) state_pub_.publish(last_state_);
    return;
  }
  if (k <= plant_->cycle()) return;
  have_pending_ = true;
  pending_cycle_ = std::max(pending_cycle_, k);
  pending_deadline_ = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(lockstep_timeout_));
  tryProcessPending(false);
}

void MockHardwareNodelet::tryProcessPending(bool timed_out) {
  while (have_pending_ && plant_->cycle() < pending_cycle_) {
    const std::uint64_t need = plant_->cycle();
    const bool answered = guard_->latestCommandCycle() >= static_cast<std::int64_t>(need);
    // Nobody can answer a state that was not published (stale_publishing fault): do not wait for it.
    if (!answered && published_current_) {
      if (!timed_out) return;
      lockstep_misses_.fetch_add(1, std::memory_order_relaxed);
      NODELET_WARN_THROTTLE(2.0, "lockstep: no hw/command for cycle %llu within %.3f s (wall): holding the last "
                            "command", static_cast<unsigned long long>(need), lockstep_timeout_);
    }
    timed_out = false;
    stepAndPublish(stampForCycle(need + 1, period_));
    pending_deadline_ = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(lockstep_timeout_));
  }
  have_pending_ = false;
}

void MockHardwareNodelet::onLockstepTimer(const ros::WallTimerEvent&) {
  if (have_pending_ && std::chrono::steady_clock::now() >= pending_deadline_) tryProcessPending(true);
}

// ---- callbacks ---------------------------------------------------------------------------------------

void MockHardwareNodelet::onCommand(const ros::MessageEvent<const MotorCommand>& event) {
  if (!guard_->onCommand(event)) {
    NODELET_WARN_THROTTLE(1.0, "ignored hw/command from '%s' (authorized: '%s'); %llu so far",
                          event.getPublisherName().c_str(), guard_->authorizedPublisher().c_str(),
                          static_cast<unsigned long long>(guard_->unauthorizedCount()));
    return;
  }
  if (!std::isfinite(event.getConstMessage()->torque))
    NODELET_WARN_THROTTLE(1.0, "rejected a non-finite hw/command torque (cycle %llu): zero torque",
                          static_cast<unsigned long long>(event.getConstMessage()->cycle));
  if (lockstep_ && have_pending_) tryProcessPending(false);
}

void MockHardwareNodelet::onSafety(const SafetyState::ConstPtr& msg) {
  tripped_.store(msg->tripped, std::memory_order_release);
}

bool MockHardwareNodelet::onEnable(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  if (req.data && tripped_.load(std::memory_order_acquire)) {
    res.success = false;
    res.message = "refused: the monitor is tripped; call safety/reset first (once the cause is cleared)";
    return true;
  }
  enable_request_.store(req.data ? 1 : 0, std::memory_order_release);
  res.success = true;
  res.message = req.data ? "drive enable requested (takes effect next cycle)" : "drive disable requested";
  return true;
}

void MockHardwareNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const auto now = std::chrono::steady_clock::now();
  const std::uint64_t cycles = cycles_.load();
  const double dt = std::chrono::duration<double>(now - diag_last_time_).count();
  const double rate = dt > 0.0 ? static_cast<double>(cycles - diag_last_cycles_) / dt : 0.0;
  diag_last_cycles_ = cycles;
  diag_last_time_ = now;
  const double max_late = max_lateness_.exchange(0.0);
  const std::uint8_t drive = drive_state_shared_.load();

  if (drive != YokeState::DRIVE_ENABLED)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, tripped_ ? "drive disabled (monitor tripped)"
                                                                     : "drive disabled");
  else if (!lockstep_ && rate < 0.9 / period_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "loop rate below 90 % of rate_hz");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  status.add("mode", lockstep_ ? "lockstep" : "realtime");
  status.add("rate_hz (target)", 1.0 / period_);
  status.add("rate_hz (wall, measured)", rate);
  status.add("cycles", cycles);
  status.add("overruns (missed deadlines)", overruns_.load());
  status.add("max lateness since last report [s]", max_late);
  status.add("lockstep command timeouts", lockstep_misses_.load());
  status.add("watchdog timeout cycles", guard_->timeoutCycles());
  status.add("clamped cycles", guard_->clampedCycles());
  status.add("unauthorized commands", guard_->unauthorizedCount());
  status.add("non-finite commands", guard_->nonfiniteCount());
  status.add("drive_state", drive == YokeState::DRIVE_ENABLED ? "ENABLED" : drive == YokeState::DRIVE_FAULT ? "FAULT"
                                                                                                              : "DISABLED");
  status.add("monitor tripped", tripped_.load() ? "true" : "false");
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::MockHardwareNodelet, nodelet::Nodelet)
