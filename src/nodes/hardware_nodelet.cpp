#include "active_yoke/ros/hardware_nodelet.h"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/names.h>
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include "active_yoke/core/sim/simulated_drive.h"
#include "active_yoke/core/util/monotonic_time.h"
#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/fault_injection_params.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/core/util/realtime_priority.h"
#include "active_yoke/ros/scenario_params.h"
#include "active_yoke/ros/sender_param.h"
#include "active_yoke/ros/topic_queues.h"
#include "active_yoke/ros/wait_for_subscriber.h"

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

HardwareNodelet::~HardwareNodelet() {
  running_ = false;
  if (loop_thread_.joinable()) loop_thread_.join();
  control_thread_.stop();
  joint_telemetry_.stop();
  wrench_telemetry_.stop();
  if (!latency_report_.empty()) writeLatencyReport();
}

void HardwareNodelet::writeLatencyReport() const {
  std::FILE* f = std::fopen(latency_report_.c_str(), "w");
  if (!f) {
    ROS_ERROR("cannot write ~latency_report %s: %s", latency_report_.c_str(), std::strerror(errno));
    return;
  }
  const LatencyHistogram& h = command_latency_;
  const double n = static_cast<double>(std::max<std::uint64_t>(1, cycles_.load()));
  std::fprintf(f,
               "{\"yoke\": \"%s\", \"cycles\": %llu, \"commands_timed\": %llu, \"p50_us\": %.1f, \"p90_us\": %.1f, "
               "\"p99_us\": %.1f, \"p999_us\": %.1f, \"max_us\": %.1f, \"misses_per_1e5\": %.2f, "
               "\"late_applied_per_1e5\": %.2f, \"wake_p99_us\": %.1f, \"wake_p999_us\": %.1f, "
               "\"wake_max_us\": %.1f, \"overruns\": %llu, \"realtime_priority\": %d, \"max_cycle\": %llu, "
               "\"wake_max_cycle\": %llu}\n",
               yoke_.c_str(), static_cast<unsigned long long>(cycles_.load()),
               static_cast<unsigned long long>(h.count()), h.percentileUs(0.5), h.percentileUs(0.9),
               h.percentileUs(0.99), h.percentileUs(0.999), h.maxUs(),
               1e5 * static_cast<double>(late_commands_.load()) / n, 1e5 * static_cast<double>(late_applied_.load()) / n,
               wake_lateness_.percentileUs(0.99), wake_lateness_.percentileUs(0.999), wake_lateness_.maxUs(),
               static_cast<unsigned long long>(overruns_.load()), realtime_priority_,
               static_cast<unsigned long long>(latency_max_cycle_.load()),
               static_cast<unsigned long long>(wake_max_cycle_.load()));
  std::fclose(f);
}

void HardwareNodelet::onInit() {
  try {
    setup();
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;  // the manager's load fails; the launch file marks the loader required
  }
}

std::unique_ptr<HardwareBackend> HardwareNodelet::makeBackend(const std::string& kind) {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  if (kind == "sim") {
    const auto scenario = params::loadScenarioConfigParam(pnh);
    // The simulated physics: the configured plant (never an identified overlay: that is what the nodes believe,
    // not what the yoke is), with the scenario's sensors, true plant and fixture, and ~true_plant_file over it
    // (issue 19: a truth the suite is not configured with).
    PlantSimConfig psc = scenario ? makeScenarioPlantSimConfig(physical_config_, *scenario)
                                  : makePlantSimConfig(physical_config_, SensorModelSpec{});
    const std::string true_plant_file = params::getString(pnh, "true_plant_file", "");
    try {
      if (!true_plant_file.empty()) applyTruePlant(psc, loadTruePlantFile(params::resolvePackagePath(true_plant_file)));
    } catch (const std::exception& e) {
      throw params::ParamError(pnh.resolveName("true_plant_file") + " = '" + true_plant_file + "': " + e.what());
    }
    try {
      auto backend = std::make_unique<SimulatedDrive>(psc, scenario ? scenario->pilot : PilotModel{},
                                                      readFaultInjection(pnh));
      sim_backend_ = backend.get();
      NODELET_INFO("%s: simulated yoke, scenario %s%s%s", getName().c_str(),
                   scenario ? scenario->name.c_str() : "(none: free yoke)",
                   true_plant_file.empty() ? "" : ", simulated true plant ", true_plant_file.c_str());
      return backend;
    } catch (const std::invalid_argument& e) {
      throw params::ParamError(pnh.getNamespace() + ": plant simulation: " + e.what());
    }
  }
  if (kind == "can") {
    params::ConfigSource bench_source;
    const BenchConfig bench = params::loadBenchConfigParam(pnh, &bench_source);
    CanDriveBackendConfig c;
    try {
      c.bus = bench.yoke(yoke_, bench_source.where);
      c.startup_writes = benchDriveStartupWrites(bench, c.bus, config_);
    } catch (const ConfigError& e) {
      throw params::ParamError(e.what());
    }
    // sim_can.launch puts the bus on a hub: ~can_interface overrides bench.yaml's (e.g. unix:/tmp/active_yoke_pilot.can).
    c.bus.can_interface = params::getString(pnh, "can_interface", c.bus.can_interface);
    // ~eds_file overrides bench.yaml's drive.eds_file (sim_can.launch: the virtual drive's EDS).
    c.bus.drive.eds_file = params::getString(pnh, "eds_file", c.bus.drive.eds_file);
    if (!c.bus.drive.eds_file.empty()) c.bus.drive.eds_file = params::resolvePackagePath(c.bus.drive.eds_file);
    const std::string no_injection = faultInjectionRefusal(kind, c.bus.can_interface);
    if (fault_injection_ && !no_injection.empty())
      throw params::ParamError(pnh.resolveName("fault_injection") + " = true: " + no_injection);
    c.master_node_id = bench.master_node_id;
    c.master_heartbeat_ms = bench.master_heartbeat_ms;
    c.gear_ratio = config_.plant.gear_ratio;
    c.sample_period = config_.samplePeriod();
    c.tare_on_enable = config_.tare_on_start;
    // Lockstep: wait (wall time) for a SYNC's TPDOs however loaded the machine is; real time: bench.yaml's deadline.
    if (lockstep_)
      c.receive_timeout = params::getDouble(pnh, "lockstep_receive_timeout", 0.5, 1e-3, 60.0, "s, wall");
    // Issue 18: the heartbeat tied to the loop, and the drive's own deadline on the command RPDO (docs/can.md
    // "the loop watchdog"). Off in lockstep, where the loop waits for /clock as long as the clock source likes.
    c.loop_stall_timeout =
        lockstep_ ? 0.0 : params::getDouble(pnh, "loop_stall_timeout", 0.02, 0.002, 0.25, "s, wall");
    c.rpdo_timeout_ms = lockstep_ ? 0 : static_cast<std::uint16_t>(
        params::getInt(pnh, "rpdo_timeout_ms", 50, 0, 250, "ms, 0x1400:05 of the drive; 0 = off"));
    c.heartbeat_priority = lockstep_ ? 0 : realtime_priority_;  // the heartbeat at the loop's priority
    c.lockstep = lockstep_;  // refused by the backend on a real CAN interface (issue 18)
    try {
      auto backend = std::make_unique<CanDriveBackend>(c);
      can_backend_ = backend.get();
      const can::BusLoad& load = backend->busLoad();
      NODELET_INFO("%s: CAN backend on %s (drive node %u, sensor node %u, %zu start-up SDO writes done), bus load "
                   "%.1f %% worst case at %.0f bit/s", getName().c_str(), c.bus.can_interface.c_str(),
                   c.bus.drive.node_id, c.bus.sensor.node_id, c.startup_writes.size(), 100.0 * load.load_worst,
                   c.bus.bitrate);
      return backend;
    } catch (const std::exception& e) {
      throw params::ParamError(pnh.getNamespace() + ": CAN backend (" + bench_source.where + "): " + e.what());
    }
  }
  throw params::ParamError(pnh.resolveName("backend") + " = '" + kind + "': must be one of sim, can");
}

void HardwareNodelet::setup() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  yoke_ = params::getString(pnh, "yoke", lastNameComponent(nh.getNamespace()));
  if (yoke_.empty()) throw params::ParamError(pnh.resolveName("yoke") + ": empty (run inside a yoke namespace)");
  params::ConfigSource source;
  config_ = params::loadYokeConfigParam(pnh, &source);
  physical_config_ = source.without_overlay;
  lockstep_ = params::lockstepMode(nh);
  lockstep_timeout_ = params::getDouble(pnh, "lockstep_timeout", 1.5, 1e-3, 60.0, "s");
  const bool publish_joint_states = params::getBool(pnh, "publish_joint_states", true);
  // /joint_states feeds robot_state_publisher and RViz, for which 100 Hz is plenty; hw/state has every cycle.
  joint_state_divider_ = params::getInt(pnh, "joint_state_divider", 10, 1, 1000, "cycles");
  realtime_priority_ = params::getInt(pnh, "realtime_priority", 0, 0, 99, "SCHED_FIFO priority, 0 = off");
  cpu_ = params::realtimeCpu(pnh, realtime_priority_, lockstep_);
  cpu_dma_latency_ = params::getInt(pnh, "cpu_dma_latency", 0, -1, 100000,
                                    "us: the deepest CPU idle exit latency allowed while the real-time loop runs "
                                    "(/dev/cpu_dma_latency), -1 = the system's setting");
  // Real time: the loop's latency figures as JSON at shutdown (scripts/loop_benchmark reads them).
  latency_report_ = params::getString(pnh, "latency_report", "");
  if (!latency_report_.empty()) {
    std::error_code ec;  // the directory of the report is made now: at shutdown it would be too late to say why
    std::filesystem::create_directories(std::filesystem::path(latency_report_).parent_path(), ec);
    if (ec) throw params::ParamError(pnh.resolveName("latency_report") + " = '" + latency_report_ +
                                     "': cannot create its directory: " + ec.message());
  }
  // Real time: node (e.g. /record) that must subscribe hw/state before sample 0 ("" = start at once).
  wait_for_subscriber_ = params::getString(pnh, "wait_for_subscriber", "");
  // Who may speak (core/safety/sender_identity.h): the controller's and the monitor's own names, not their
  // manager's, so another nodelet in the same manager cannot command or clear the drive.
  SenderIdentity authorized = params::senderIdentityParam(pnh, nh.getNamespace(), "authorized_publisher");
  // Issue 19: the one node that may take the drive's commands from the controller (hw/command_source), e.g. the
  // identify node of a running suite; "" = none may.
  SenderIdentity stand_in = params::senderIdentityParam(pnh, nh.getNamespace(), "handover_publisher");
  handover_timeout_ = params::getDouble(pnh, "handover_timeout", 1.0, 0.05, 60.0,
                                        "s, wall: a stand-in holding a disabled drive without a command for this long "
                                        "gives the commands back to the owner");
  monitor_ = std::make_unique<SenderIdentity>(params::senderIdentityParam(pnh, nh.getNamespace(), "monitor_publisher"));
  backend_kind_ = params::getString(pnh, "backend", "sim");
  // Test-only hooks (issue 18 item 1): off unless asked for, refused on a real CAN interface (makeBackend).
  fault_injection_ = params::getBool(pnh, "fault_injection", false);
  backend_ = makeBackend(backend_kind_);
  period_ = backend_->samplePeriod();
  verdict_max_age_ = static_cast<std::uint64_t>(std::llround(config_.safety.verdict_timeout / period_));
  const double rate_filter_hz =
      params::getDouble(pnh, "rate_filter_hz", 100.0, 1e-3, 0.5 / period_, "Hz, yoke-rate estimate cutoff");
  rate_ = std::make_unique<YokeRateEstimator>(period_, rate_filter_hz);

  CommandGuardConfig gc;
  gc.hard_torque_clamp = config_.safety.hard_torque_clamp;
  gc.watchdog_cycles = config_.safety.watchdog_cycles;
  try {
    guard_ = std::make_unique<HardwareGuard>(gc, authorized, stand_in);
  } catch (const std::exception& e) {
    throw params::ParamError(source.where + ": safety: " + e.what());
  }
  if (guard_->open()) NODELET_WARN("~authorized_publisher is empty: hw/command is accepted from ANY publisher");
  if (monitor_->open())
    NODELET_WARN("~monitor_publisher is empty: safety/verdict is accepted from ANY publisher");
  // A real drive is enabled explicitly by default (issue 18 item 9); the simulated yoke starts enabled.
  const bool auto_enable = params::getBool(pnh, "auto_enable", backend_kind_ != "can");
  supervisor_ = DriveSupervisor(auto_enable);
  auto_enable_pending_.store(supervisor_.autoEnablePending());
  authorization_ = std::make_unique<CommandAuthorization>(authorized.allowed(), stand_in.allowed());
  run_id_ = makeRunId();

  if (lockstep_) {
    bool sim_time = false;
    ros::NodeHandle().param("/use_sim_time", sim_time, false);
    if (!sim_time) NODELET_WARN("lockstep mode without /use_sim_time: other nodes will not follow /clock");
  }

  state_pub_ = nh.advertise<YokeState>("hw/state", kCycleTopicQueue);
  if (publish_joint_states) {
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("/joint_states", kCycleTopicQueue);
    wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("hw/wrench", kCycleTopicQueue);
    joint_msg_.name.assign(1, yoke_ + "_yoke_joint");
    joint_msg_.position.assign(1, 0.0);
    joint_msg_.velocity.assign(1, 0.0);
    joint_msg_.effort.assign(1, 0.0);
    wrench_msg_.header.frame_id = yoke_ + "_handle";
    joint_telemetry_.setThreadName(threadName(getName(), "t_joint"));
    wrench_telemetry_.setThreadName(threadName(getName(), "t_wrnch"));
    joint_telemetry_.setCpu(cpu_);
    wrench_telemetry_.setCpu(cpu_);
    joint_telemetry_.start(joint_pub_, lockstep_, 256, joint_msg_, publisherPriority(realtime_priority_), 0.02);
    wrench_telemetry_.start(wrench_pub_, lockstep_, 256, wrench_msg_, publisherPriority(realtime_priority_), 0.02);
  }
  // What ran, for a recording: the yoke configuration in force (latched, once).
  configuration_pub_ = nh.advertise<std_msgs::String>("hw/configuration", 1, /*latch=*/true);
  {
    std_msgs::String text;
    text.data = "# " + source.where + "\n" + source.yaml_text;
    configuration_pub_.publish(text);
  }

  ros::NodeHandle control_nh(nh);
  control_nh.setCallbackQueue(&control_queue_);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  command_sub_ = control_nh.subscribe("hw/command", 4, &HardwareNodelet::onCommand, this, hints);
  verdict_sub_ = control_nh.subscribe("safety/verdict", kCycleTopicQueue, &HardwareNodelet::onVerdict, this, hints);

  enable_srv_ = nh.advertiseService("hw/enable", &HardwareNodelet::onEnable, this);
  command_source_srv_ = nh.advertiseService("hw/command_source", &HardwareNodelet::onCommandSource, this);
  if (!stand_in.open())
    handover_timer_ = nh.createWallTimer(ros::WallDuration(std::min(0.1, handover_timeout_ / 4.0)),
                                         &HardwareNodelet::onHandoverTimer, this);
  if (sim_backend_) {
    // The simulated bench's identification fixture (issue 19): mounted or removed between two cycles.
    fixture_srv_ = nh.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
        "hw/sim/fixture", [this](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
          fixture_request_.store(req.data ? 1 : 0, std::memory_order_release);
          res.success = true;
          res.message = req.data ? "fixture mounted from the next cycle" : "fixture removed from the next cycle";
          return true;
        });
  }

  if (fault_injection_) {
    const double stall = params::getDouble(pnh, "loop_stall_duration", 0.5, 1e-3, LoopStallInjector::kMaxDurationS,
                                           "s, wall: how long hw/fault/stall_loop stops the loop inside its cycle");
    loop_stall_ = std::make_unique<LoopStallInjector>(stall);
    stall_srv_ = nh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "hw/fault/stall_loop", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          const std::string refused = loop_stall_->request();
          res.success = refused.empty();
          res.message = res.success ? "the loop stalls " + std::to_string(loop_stall_->durationS()) +
                                          " s from its next cycle (the process and its other threads live on)"
                                    : refused;
          return true;
        });
    NODELET_WARN("%s: ~fault_injection is on (a test stack): hw/fault/stall_loop stops the loop for %.3f s",
                 getName().c_str(), stall);
  }

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID(yoke_ + "_" + backend_->name() + "_drive");
  updater_->add("loop", this, &HardwareNodelet::diagnose);
  if (can_backend_) updater_->add("can", this, &HardwareNodelet::diagnoseCan);
  diag_last_time_ = std::chrono::steady_clock::now();
  diagnostics_timer_ =
      nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
        updater_->update();
        warnRefusedInputs();
      });

  NODELET_INFO("%s: hardware for '%s' on backend '%s', %s mode, %.1f Hz, rate filter %.1f Hz, configuration %s, "
               "authorized publisher '%s', stand-in '%s'", getName().c_str(), yoke_.c_str(), backend_->name(),
               lockstep_ ? "lockstep" : "realtime", 1.0 / period_, rate_filter_hz, source.where.c_str(),
               authorized.allowed().c_str(), stand_in.open() ? "(none)" : stand_in.allowed().c_str());

  if (lockstep_) {
    clock_sub_ = control_nh.subscribe("/clock", 4, &HardwareNodelet::onClock, this, hints);
    lockstep_timer_ = control_nh.createWallTimer(ros::WallDuration(std::min(0.01, lockstep_timeout_ / 4.0)),
                                                 &HardwareNodelet::onLockstepTimer, this);
    control_thread_.start(&control_queue_, 0, [](const std::string&) {}, threadName(getName(), "hw_cmd"));
  } else {
    // Real time: the loop thread itself takes the commands and verdicts that came, at each deadline, before it
    // applies one: a thread woken per command would cost a context switch per cycle (more than the cycle's own
    // work on a virtual machine) and could not make a command count sooner than the deadline anyway.
    running_ = true;
    loop_thread_ = std::thread(&HardwareNodelet::realtimeLoop, this);
  }
}

// ---- cycle -------------------------------------------------------------------------------------------

DriveDecision HardwareNodelet::decideDrive() {
  // From taking a request to publishing its decision, a hand-over must wait (driveView): seq_cst on purpose.
  deciding_.store(true);
  DriveCycleInput in;
  const bool tripped_now = tripped_.load(std::memory_order_acquire);
  const bool trip_latched = trip_seen_.exchange(false, std::memory_order_acq_rel);
  in.tripped = tripped_now || trip_latched;
  in.request = static_cast<EnableRequest>(enable_request_.exchange(-1, std::memory_order_acq_rel));
  // An enable asked after the reset, in a cycle that still reads a trip latched just before it: the trip acts in
  // this cycle, the request is kept for the next one (unless a newer request came), instead of being lost.
  if (in.request == EnableRequest::kEnable && trip_latched && !tripped_now) {
    int none = -1;
    enable_request_.compare_exchange_strong(none, static_cast<int>(EnableRequest::kEnable), std::memory_order_acq_rel);
  }
  in.drive_fault = drive_fault_shared_.load(std::memory_order_relaxed);
  const std::int64_t judged = verdict_cycle_.load(std::memory_order_acquire);
  in.verdict_fresh = verdictFresh(judged, cycle_, verdict_max_age_);
  // The enable rule of hw/enable applies to the start-up enable and to the cycle that takes a request: no tare of
  // a held yoke (NaN counts as held).
  in.torque_held = !(std::abs(torque_measured_shared_.load(std::memory_order_relaxed)) <= config_.enable_torque_max);
  const DriveDecision d = supervisor_.update(in);
  if (d.enable_refused_held) held_enable_refusals_.fetch_add(1, std::memory_order_relaxed);  // warned off the loop
  // Trip latency: from the sample that violated a limit to the cycle whose torque is zero because of it. The
  // decision taken now, after sample cycle_, sets the torque applied up to sample cycle_ + 1, which is the first
  // state to show the trip and zero torque.
  if (in.tripped && !trip_applied_) {
    trip_applied_ = true;
    const std::uint64_t violated = verdict_trip_cycle_.load(std::memory_order_relaxed);
    last_trip_latency_.store(cycle_ >= violated ? static_cast<std::int64_t>(cycle_ + 1 - violated) : -1,
                             std::memory_order_relaxed);
  } else if (!in.tripped) {
    trip_applied_ = false;
  }
  if (d.armed_now) guard_->arm(cycle_);
  drive_state_shared_.store(static_cast<std::uint8_t>(d.state));
  auto_enable_pending_.store(supervisor_.autoEnablePending());
  deciding_.store(false);
  return d;
}

void HardwareNodelet::stepAndPublish(const ros::Time& stamp) {
  drive_ = decideDrive();
  // The command for the sample just taken has not come: the guard holds an older one, later than command_delay.
  if (!lockstep_ && drive_.enabled() && guard_->latestCommandCycle() < static_cast<std::int64_t>(cycle_))
    late_applied_.fetch_add(1, std::memory_order_relaxed);
  const GuardOutput out = guard_->step(cycle_, drive_.enabled());
  drive_.fault_bits |= out.fault_bits;
  backend_->apply(out.torque, drive_.enabled());
  if (sim_backend_) {
    // Simulation only (hw/sim/fixture): a one-off re-discretization, not part of a real drive's loop.
    const int fixture = fixture_request_.exchange(-1, std::memory_order_acq_rel);
    if (fixture >= 0) sim_backend_->setFixture(fixture == 1);
  }
  backend_->advance();
  ++cycle_;
  cycles_.fetch_add(1, std::memory_order_relaxed);
  publishCurrent(stamp);
  // ~fault_injection: the cycle blocks after publishing its state, as a loop held on roscpp's publish lock would.
  if (loop_stall_) loop_stall_->stallIfRequested();
}

void HardwareNodelet::publishCurrent(const ros::Time& stamp) {
  const BackendSample s = backend_->measure();
  cycle_ = s.cycle;
  std::uint32_t bits = drive_.fault_bits | s.fault_bits;
  if (!std::isfinite(s.theta_y) || !std::isfinite(s.theta_m) || !std::isfinite(s.torque_measured))
    bits |= fault::kSensor;
  drive_.fault_bits = 0;
  const double omega_y = rate_->update(s.theta_y);

  // Nodelet subscribers get the message by pointer (zero copy): the pool reuses only what nobody holds.
  const YokeState::Ptr msg = state_pool_.acquire();
  msg->header.stamp = stamp;
  msg->cycle = s.cycle;
  msg->run_id = run_id_;
  msg->theta_y = s.theta_y;
  msg->theta_m = s.theta_m;
  msg->omega_y = omega_y;
  msg->omega_m = s.omega_m;
  msg->torque_measured = s.torque_measured;
  msg->torque_applied = s.torque_applied;  // what the drive reports, not what was asked
  msg->motor_current = s.motor_current;
  msg->drive_state = static_cast<std::uint8_t>(drive_.state);
  msg->fault_bits = bits;
  msg->verdict_cycle = static_cast<std::uint64_t>(std::max<std::int64_t>(0, verdict_cycle_.load(std::memory_order_relaxed)));
  msg->trip_latency_cycles = last_trip_latency_.load(std::memory_order_relaxed);
  const std::uint8_t holder = holder_.load(std::memory_order_acquire);
  msg->command_holder = holder;

  published_current_ = s.publish;
  last_state_ = msg;
  drive_fault_shared_.store((s.fault_bits & fault::kDrive) != 0, std::memory_order_release);
  torque_measured_shared_.store(s.torque_measured, std::memory_order_relaxed);
  last_cycle_shared_.store(s.cycle, std::memory_order_release);
  guard_->setProduced(s.cycle, holder);  // before the state goes out: its answer may come at once
  if (!published_current_) return;
  if (!lockstep_) {
    // The command's arrival is its receipt time (roscpp stamps it when it reaches this node's queue), on the
    // same clock as this.
    sample_ns_[s.cycle % kSampleRing].store(static_cast<std::int64_t>(ros::WallTime::now().toNSec()),
                                            std::memory_order_relaxed);
    sampled_cycle_.store(s.cycle, std::memory_order_release);  // before publishing: a command can come at once
  }
  state_pub_.publish(msg);
  published_.fetch_add(1, std::memory_order_relaxed);
  if (joint_pub_ && s.cycle % static_cast<std::uint64_t>(joint_state_divider_) == 0) {
    joint_msg_.header.stamp = stamp;
    joint_msg_.position[0] = s.theta_y;
    joint_msg_.velocity[0] = omega_y;
    joint_msg_.effort[0] = s.torque_measured;
    joint_telemetry_.publish(joint_msg_);
    // The measured torque about the joint axis (+y of the handle frame), for RViz.
    wrench_msg_.header.stamp = stamp;
    wrench_msg_.wrench.torque.y = s.torque_measured;
    wrench_telemetry_.publish(wrench_msg_);
  }
}

void HardwareNodelet::realtimeLoop() {
  nameThisThread(threadName(getName(), "hw"));
  const std::string refused = enterRealtime(realtime_priority_, cpu_);
  if (!refused.empty())
    NODELET_WARN("real-time setup (SCHED_FIFO %d, locked memory, ~cpu %d) partly refused: %s", realtime_priority_,
                 cpu_, refused.c_str());
  if (realtime_priority_ > 0 && cpu_dma_latency_ >= 0) {
    const std::string qos = cpu_latency_.request(cpu_dma_latency_);
    if (!qos.empty())
      NODELET_WARN("~cpu_dma_latency = %d us not requested: %s (the CPUs may sleep deeper)", cpu_dma_latency_,
                   qos.c_str());
  }
  const std::int64_t period_ns = std::llround(period_ * 1e9);
  if (!wait_for_subscriber_.empty()) {
    // Recorded session: sample 0 only once the recorder listens, so the bag holds the whole scenario.
    const auto started = std::chrono::steady_clock::now();
    const std::vector<std::string> topics{getNodeHandle().resolveName("hw/state")};
    while (running_.load(std::memory_order_relaxed) && ros::ok() &&
           !nodeSubscribesAll(wait_for_subscriber_, topics)) {
      if (std::chrono::steady_clock::now() - started > std::chrono::seconds(60)) {
        NODELET_WARN("%s did not subscribe to hw/state within 60 s: starting anyway", wait_for_subscriber_.c_str());
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // The master lists a subscriber before its connection is up: give it a moment, or sample 0 is lost.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  // Absolute deadlines on the monotonic clock: a late wake-up does not shift the following ones.
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  control_queue_.callAvailable();
  drive_ = decideDrive();
  publishCurrent(ros::Time::now());
  while (running_.load(std::memory_order_relaxed) && ros::ok()) {
    addNanoseconds(next, period_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t late_ns = nanosecondsBetween(next, now);
    if (late_ns >= period_ns) {
      // Whole periods missed: skip those deadlines (counted) instead of bursting catch-up cycles.
      const std::int64_t missed = late_ns / period_ns;
      overruns_.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
      addNanoseconds(next, missed * period_ns);
    }
    if (late_ns > wake_max_ns_.load(std::memory_order_relaxed)) {
      wake_max_ns_.store(late_ns, std::memory_order_relaxed);
      wake_max_cycle_.store(cycle_, std::memory_order_relaxed);
    }
    wake_lateness_.record(late_ns);
    const double late_s = static_cast<double>(late_ns) * 1e-9;
    if (late_s > max_lateness_.load(std::memory_order_relaxed)) max_lateness_.store(late_s, std::memory_order_relaxed);
    control_queue_.callAvailable();  // hw/command and safety/verdict received since the last deadline
    stepAndPublish(ros::Time::now());
  }
}

// ---- lockstep ----------------------------------------------------------------------------------------

void HardwareNodelet::onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
  const double t = msg->clock.toSec();
  const long long k_signed = std::llround(t / period_);
  if (k_signed < 0) return;
  const auto k = static_cast<std::uint64_t>(k_signed);
  if (std::fabs(t - static_cast<double>(k) * period_) > 0.25 * period_)
    NODELET_WARN_THROTTLE(5.0, "/clock %.6f s is not a multiple of the period %.6f s: rate_hz mismatch?", t, period_);
  if (!started_) {
    started_ = true;
    drive_ = decideDrive();
    publishCurrent(stampForCycle(cycle_, period_));
  } else if (k == cycle_ && !have_pending_) {
    // Repeated tick (the clock re-sends t_k while waiting at start-up): re-send the same state.
    if (published_current_ && last_state_) state_pub_.publish(last_state_);
    return;
  }
  if (k <= cycle_) return;
  have_pending_ = true;
  pending_cycle_ = std::max(pending_cycle_, k);
  pending_deadline_ = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(lockstep_timeout_));
  tryProcessPending(false);
}

void HardwareNodelet::tryProcessPending(bool timed_out) {
  while (have_pending_ && cycle_ < pending_cycle_) {
    const std::uint64_t need = cycle_;
    // The monitor takes part too: no step past a state it has not judged, so the drive decision (and a trip's
    // latency, one cycle) does not depend on how fast the monitor ran.
    const bool answered = guard_->latestCommandCycle() >= static_cast<std::int64_t>(need) &&
                          verdict_cycle_.load(std::memory_order_acquire) >= static_cast<std::int64_t>(need);
    // Nobody can answer a state that was not published (stale-link fault): do not wait for it.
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

void HardwareNodelet::onLockstepTimer(const ros::WallTimerEvent&) {
  if (have_pending_ && std::chrono::steady_clock::now() >= pending_deadline_) tryProcessPending(true);
}

// ---- callbacks ---------------------------------------------------------------------------------------

void HardwareNodelet::warnRefusedInputs() {
  const std::uint64_t unauthorized = guard_->unauthorizedCount(), nonfinite = guard_->nonfiniteCount(),
                      verdicts = refused_verdicts_.load(std::memory_order_relaxed),
                      held = held_enable_refusals_.load(std::memory_order_relaxed);
  if (held > warned_held_)
    NODELET_WARN("drive enable refused: the yoke is held (|C_mes| above enable_torque_max = %.2f N.m; the start-up "
                 "enable is dropped too): release it, then call hw/enable true", config_.enable_torque_max);
  warned_held_ = held;
  if (unauthorized > warned_unauthorized_)
    NODELET_WARN("ignored %llu hw/command(s) not from the authorized controller '%s' (%llu so far; `rostopic info "
                 "hw/command` lists who publishes)", static_cast<unsigned long long>(unauthorized - warned_unauthorized_),
                 guard_->authorizedPublisher().c_str(), static_cast<unsigned long long>(unauthorized));
  if (nonfinite > warned_nonfinite_)
    NODELET_WARN("rejected %llu non-finite hw/command torque(s): zero torque applied instead (%llu so far)",
                 static_cast<unsigned long long>(nonfinite - warned_nonfinite_),
                 static_cast<unsigned long long>(nonfinite));
  if (verdicts > warned_verdicts_)
    NODELET_WARN("ignored %llu safety/verdict(s) not from the monitor '%s' (%llu so far)",
                 static_cast<unsigned long long>(verdicts - warned_verdicts_), monitor_->allowed().c_str(),
                 static_cast<unsigned long long>(verdicts));
  warned_unauthorized_ = unauthorized;
  warned_nonfinite_ = nonfinite;
  warned_verdicts_ = verdicts;
}

void HardwareNodelet::onCommand(const ros::MessageEvent<const MotorCommand>& event) {
  // Refused and non-finite commands are counted here and warned about from the diagnostics timer
  // (warnRefusedInputs): in real time this runs on the 1 kHz loop thread, where nothing may log.
  if (!guard_->onCommand(event)) return;
  if (!lockstep_) {
    // Latency of this command: from the publication of the state it answers (within the ring) to now.
    const std::uint64_t k = event.getConstMessage()->cycle;
    const std::uint64_t newest = sampled_cycle_.load(std::memory_order_acquire);
    if (k <= newest && newest - k < kSampleRing - 1) {
      const std::int64_t ns = static_cast<std::int64_t>(event.getReceiptTime().toNSec()) -
                              sample_ns_[k % kSampleRing].load(std::memory_order_relaxed);
      if (ns > latency_max_ns_.load(std::memory_order_relaxed)) {
        latency_max_ns_.store(ns, std::memory_order_relaxed);
        latency_max_cycle_.store(k, std::memory_order_relaxed);
      }
      command_latency_.record(ns);
      if (ns > std::llround(period_ * 1e9)) late_commands_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  if (lockstep_ && have_pending_) tryProcessPending(false);
}

void HardwareNodelet::onVerdict(const ros::MessageEvent<const SafetyVerdict>& event) {
  if (!monitor_->accepts(event.getPublisherName(), event.getConstMessage()->sender)) {
    refused_verdicts_.fetch_add(1, std::memory_order_relaxed);  // warned by warnRefusedInputs
    return;
  }
  const SafetyVerdict& v = *event.getConstMessage();
  // A trip counts from any verdict of the monitor; it stays latched here until a verdict shows a reset, so a
  // reloaded monitor's "not tripped" does not re-arm the drive (core/safety/trip_latch.h).
  if (v.tripped) {
    verdict_trip_cycle_.store(v.trip_cycle, std::memory_order_relaxed);
    trip_seen_.store(true, std::memory_order_release);
  }
  tripped_.store(trip_latch_.onVerdict(v.tripped, v.monitor_run, v.resets), std::memory_order_release);
  // Only a verdict on a state of this run that exists keeps the heartbeat fresh (core/safety/verdict_heartbeat.h).
  const VerdictTake take =
      takeVerdict(v.samples_judged, v.run_id, v.cycle, run_id_, last_cycle_shared_.load(std::memory_order_acquire));
  if (take == VerdictTake::kHeartbeat) {
    const auto judged = static_cast<std::int64_t>(v.cycle);
    if (judged > verdict_cycle_.load(std::memory_order_relaxed)) verdict_cycle_.store(judged, std::memory_order_release);
  } else if (take != VerdictTake::kNoSample) {
    unusable_verdicts_.fetch_add(1, std::memory_order_relaxed);
  }
  if (lockstep_ && have_pending_) tryProcessPending(false);
}

bool HardwareNodelet::onEnable(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  // Serialized with the hand-over: no enable request is stored while one is decided (hw/command_source).
  std::lock_guard<std::mutex> lock(handover_mutex_);
  const bool drive_fault = drive_fault_shared_.load(std::memory_order_acquire);
  const bool held = !(std::abs(torque_measured_shared_.load(std::memory_order_relaxed)) <= config_.enable_torque_max);
  const std::int64_t judged = verdict_cycle_.load(std::memory_order_acquire);
  const bool fresh = verdictFresh(judged, last_cycle_shared_.load(std::memory_order_relaxed), verdict_max_age_);
  const char* refusal = supervisor_.enableRefusal(tripped_.load(std::memory_order_acquire), drive_fault, held, fresh);
  if (req.data && refusal[0] != '\0') {
    res.success = false;
    res.message = refusal;
    return true;
  }
  enable_request_.store(static_cast<int>(req.data ? EnableRequest::kEnable : EnableRequest::kDisable),
                        std::memory_order_release);
  res.success = true;
  res.message = req.data ? "drive enable requested (takes effect next cycle)" : "drive disable requested";
  return true;
}

DriveView HardwareNodelet::driveView() const {
  // The order matters (seq_cst): with no enable request left to take (none can come: handover_mutex_), a cycle
  // that took one before this read is either still deciding, or has published its decision before deciding_
  // went false. A cycle deciding now is waited for (microseconds), never guessed.
  DriveView v;
  const int request = enable_request_.load();
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
  bool deciding = deciding_.load();
  while (deciding && std::chrono::steady_clock::now() < until) {
    std::this_thread::yield();
    deciding = deciding_.load();
  }
  v.state = static_cast<DriveState>(drive_state_shared_.load());
  v.enable_pending = request == static_cast<int>(EnableRequest::kEnable) || deciding || auto_enable_pending_.load();
  return v;
}

bool HardwareNodelet::onCommandSource(ros::ServiceEvent<CommandSource::Request, CommandSource::Response>& event) {
  const CommandSource::Request& req = event.getRequest();
  CommandSource::Response& res = event.getResponse();
  std::string requester = req.requester;
  if (!requester.empty() && requester.front() != '/')
    requester = ros::names::append(getNodeHandle().getNamespace(), requester);
  std::lock_guard<std::mutex> lock(handover_mutex_);
  const DriveView drive = driveView();
  const std::optional<std::string> refusal =
      req.stand_in ? authorization_->handOver(requester, drive) : authorization_->handBack(requester, drive);
  const bool was = holder_.load() == YokeState::COMMANDS_STAND_IN;
  if (!refusal) {
    const bool now = authorization_->standInHolds();
    if (now && !was) handover_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::steady_clock::now().time_since_epoch()).count();
    holder_.store(now ? YokeState::COMMANDS_STAND_IN : YokeState::COMMANDS_OWNER, std::memory_order_release);
    res.success = true;
    res.message = "the drive's commands are held by '" + authorization_->holder() + "' from the next state (asked by " +
                  event.getCallerName() + ")";
    if (now != was) NODELET_WARN("%s: %s", yoke_.c_str(), res.message.c_str());
  } else {
    res.success = false;
    res.message = *refusal;
    NODELET_WARN("%s: hw/command_source from %s: %s", yoke_.c_str(), event.getCallerName().c_str(), refusal->c_str());
  }
  res.holder = authorization_->holder();
  return true;
}

void HardwareNodelet::onHandoverTimer(const ros::WallTimerEvent&) {
  // The owner reclaims the commands from a stand-in that went silent (died, hung, or never started), once no
  // torque can flow: while the drive was enabled, the monitor's deadline (and the command watchdog) already
  // stopped it. The drive stays disabled: an explicit hw/enable puts the controller back in charge.
  if (holder_.load(std::memory_order_acquire) != YokeState::COMMANDS_STAND_IN) return;
  std::lock_guard<std::mutex> lock(handover_mutex_);
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::steady_clock::now().time_since_epoch()).count();
  const std::int64_t last = std::max(handover_ns_, guard_->lastStandInCommandNs());
  if (static_cast<double>(now - last) * 1e-9 < handover_timeout_) return;
  const DriveView drive = driveView();
  if (authorization_->handBack(authorization_->owner(), drive)) return;  // enabled: not yet (a trip will come)
  holder_.store(YokeState::COMMANDS_OWNER, std::memory_order_release);
  reclaims_.fetch_add(1, std::memory_order_relaxed);
  NODELET_WARN("%s: the stand-in '%s' sent no command for %.2f s (wall): the drive's commands are back with '%s'; "
               "the drive stays disabled (hw/enable true to resume)", yoke_.c_str(),
               authorization_->standIn().c_str(), handover_timeout_, authorization_->owner().c_str());
}

void HardwareNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const auto now = std::chrono::steady_clock::now();
  const std::uint64_t cycles = cycles_.load();
  const double dt = std::chrono::duration<double>(now - diag_last_time_).count();
  const double rate = dt > 0.0 ? static_cast<double>(cycles - diag_last_cycles_) / dt : 0.0;
  diag_last_cycles_ = cycles;
  diag_last_time_ = now;
  const double max_late = max_lateness_.exchange(0.0);
  const auto drive = static_cast<DriveState>(drive_state_shared_.load());

  if (drive == DriveState::kFault)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "drive fault");
  else if (drive != DriveState::kEnabled)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   tripped_ ? "drive disabled (monitor tripped)" : "drive disabled");
  else if (!lockstep_ && rate < 0.9 / period_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "loop rate below 90 % of rate_hz");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  status.add("backend", backend_kind_);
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
  status.add("command holder", holder_.load() == YokeState::COMMANDS_STAND_IN ? guard_->standInPublisher()
                                                                               : guard_->authorizedPublisher());
  status.add("commands refused from the hand-over's other party (not the holder)", guard_->notHolderCount());
  status.add("commands reclaimed from a silent stand-in", reclaims_.load());
  if (!lockstep_) {
    status.add("command latency p99 [us] (state sampled -> command here)", command_latency_.percentileUs(0.99));
    status.add("command latency max [us]", command_latency_.maxUs());
    status.add("commands after the next cycle started", late_commands_.load());
    status.add("cycles that applied an older command", late_applied_.load());
    status.add("wake-up lateness p99 [us]", wake_lateness_.percentileUs(0.99));
  }
  status.add("commands dropped as older than one taken", guard_->olderCount());
  status.add("non-finite commands", guard_->nonfiniteCount());
  status.add("drive_state", drive == DriveState::kEnabled ? "ENABLED" : drive == DriveState::kFault ? "FAULT"
                                                                                                    : "DISABLED");
  status.add("monitor tripped", tripped_.load() ? "true" : "false");
  status.add("newest verdict judged cycle", verdict_cycle_.load());
  status.add("verdict timeout [cycles]", verdict_max_age_);
  status.add("refused verdicts (not the monitor)", refused_verdicts_.load());
  status.add("enables refused (yoke held)", held_enable_refusals_.load());
  status.add("verdicts on another run or a cycle not produced (no heartbeat)", unusable_verdicts_.load());
  status.add("commands for a cycle not produced (refused)", guard_->futureCount());
  status.add("last trip latency [cycles] (violating sample -> zero torque)", last_trip_latency_.load());
}

void HardwareNodelet::diagnoseCan(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const CanDiagnostics d = can_backend_->diagnostics();
  // The log says why, once per new cause (never from the cycle).
  if (d.fault_active && can_fault_logged_ != d.fault_text) {
    can_fault_logged_ = d.fault_text;
    NODELET_ERROR("%s: %s", yoke_.c_str(), d.fault_text);
  } else if (!d.fault_active) {
    can_fault_logged_.clear();
  }
  if (d.fault_active)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, d.fault_text);
  else if (d.load.load_worst > 0.7)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "bus load above 70 % (worst case)");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "CAN running");
  status.add("CiA 402 state", d.drive_state);
  status.add("last fault", d.fault_text);
  status.add("frames sent", d.transport.sent);
  status.add("frames received", d.transport.received);
  status.add("TPDOs in time", d.cycle.tpdos);
  status.add("TPDOs late", d.cycle.late);
  status.add("TPDOs missing (dropped)", d.cycle.missing);
  status.add("duplicate TPDOs", d.cycle.duplicates);
  status.add("malformed / unknown frames ignored", d.malformed_ignored);
  status.add("error frames", d.transport.error_frames);
  status.add("TX queue full", d.transport.tx_full);
  status.add("kernel RX drops", d.transport.rx_dropped);
  status.add("EMCY received", d.emcy);
  status.add("heartbeat losses", d.heartbeat_losses);
  status.add("loop stalls (watchdog)", d.loop_stalls);                  // issue 18
  status.add("foreign SYNCs", d.foreign_syncs);
  status.add("foreign NMT commands", d.foreign_nmt);
  status.add("conflicting TPDO copies", d.cycle.conflicting);
  status.add("master heartbeats refused by the bus", d.heartbeat_send_failures);
  if (d.heartbeat_priority_error != 0)
    status.add("heartbeat thread priority", std::string("refused: ") + std::strerror(d.heartbeat_priority_error));
  status.add("bus load worst case [%]", 100.0 * d.load.load_worst);
  status.add("bus load nominal [%]", 100.0 * d.load.load_nominal);
  status.add("bits per cycle worst case", d.load.bits_per_cycle_worst);
  status.add("bitrate [bit/s]", d.bitrate);
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::HardwareNodelet, nodelet::Nodelet)
