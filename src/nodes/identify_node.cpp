// identify: the identification experiment of issue 19 run through the suite (docs/identification.md). It takes
// the controller's place on one yoke: the hardware accepts its hw/command (~authorized_publisher identify) and the
// monitor watches it (deadline, travel, speed, current, the oscillation detector) as it watches the controller;
// the drive is enabled by the usual path (the hardware's auto-enable, or hw/enable, which refuses a held yoke or
// a tripped monitor). The experiment itself is core/identify/experiment.h (the schedule, the hold, the stops);
// this node is wiring: hw/state in, hw/command out (one per state, in lockstep too), the fixture, the operator's
// stop (~stop, Ctrl-C), then identifyPlant, the robustness verdict and DIR/plant.yaml + the report. It ends by
// itself: exit status 0 when the shipped limits hold, 2 when the verdict names what no longer holds, 1 when the
// experiment stopped (the reason in DIR/report.txt and the log) or failed.
// ~suite running (identify.launch suite:=running): on a running suite the yoke's controller holds the drive's commands;
// the node disables the drive (hw/enable false), takes the commands (hw/command_source, granted only while the
// drive is disabled), runs the experiment on the states that name it as the holder, and at the end or any stop
// disables the drive and gives the commands back; after a completed experiment it re-enables the drive for the
// controller if it found it enabled (the usual hw/enable, refused while held or tripped).
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "active_yoke/CommandSource.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/identify/experiment.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/core/util/realtime_priority.h"
#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/param_helpers.h"
#include "../tools/yoke_identify_report.h"
#include "../tools/yoke_identify_verdict.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_sigint{false};
void onSigint(int) { g_sigint = true; }

// How the blocked-yoke fixture gets mounted: by the operator (~fixture_mounted), by the sim backend's
// hw/sim/fixture service, or by a file the virtual CAN bench watches (--fixture-file).
enum class FixtureMount { kOperator, kSimService, kFile };

class IdentifyNode {
 public:
  IdentifyNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    ay::params::ConfigSource source;
    yoke_config_ = ay::params::loadYokeConfigParam(pnh, &source);
    config_where_ = source.plant_overlay.empty() ? source.where : source.where + " + " + source.plant_overlay;
    yoke_ = ay::params::getString(pnh, "yoke", ros::names::parentNamespace(ros::this_node::getName()).substr(1));
    lockstep_ = ay::params::lockstepMode(nh);
    output_ = ay::params::getString(pnh, "output", "");
    if (output_.empty()) output_ = "output/identify/" + yoke_;
    controllers_dir_ = ay::params::resolvePackagePath(
        ay::params::getString(pnh, "controllers_dir", ay::params::packageDir() + "/config/controllers"));
    bag_ = ay::params::getString(pnh, "bag", "");
    {
      // An earlier run's results must not pass for this one's (a stopped run writes no plant.yaml).
      std::error_code ec;
      fs::create_directories(output_, ec);
      if (ec) throw ay::params::ParamError(pnh.resolveName("output") + " = '" + output_ + "': " + ec.message());
      for (const char* f : {"plant.yaml", "report.txt", "identify.png"}) fs::remove(fs::path(output_) / f, ec);
    }

    ay::IdentExperimentSpec spec;
    spec.realizations = ay::params::getInt(pnh, "realizations", spec.realizations, 2, 100, "per set-up, the last one held out");
    spec.periods = ay::params::getInt(pnh, "periods", spec.periods, 2, 100, "per realization, the first one a transient");
    spec.multisine.peak = ay::params::getDouble(pnh, "peak", spec.multisine.peak, 0.1, yoke_config_.torque_limit, "N.m");
    spec.multisine.seed = static_cast<std::uint64_t>(ay::params::getInt(pnh, "seed", 1, 0, 1000000, "multisine phases")) * 1000;
    spec.multisine.rms_max = yoke_config_.safety.continuous_current * yoke_config_.plant.gear_ratio * yoke_config_.motor_kt;
    spec.ramp_amplitude = ay::params::getDouble(pnh, "ramp_amplitude", spec.ramp_amplitude, 0.1, yoke_config_.torque_limit, "N.m");
    spec.ramp_time = ay::params::getDouble(pnh, "ramp_time", spec.ramp_time, 0.1, 100.0, "s, 0 to the ramp's peak");
    spec.torque_limit = yoke_config_.torque_limit;
    spec.theta_max = yoke_config_.safety.theta_max;
    spec.omega_max = yoke_config_.safety.omega_max;
    ay::IdentifyScheduleOptions opt;
    opt.rate_hz = yoke_config_.rate_hz;
    opt.hand_threshold = ay::params::getDouble(pnh, "hand_threshold", yoke_config_.enable_torque_max, 1e-3, 100.0,
                                               "N.m, |C_mes| above it before the excitation = a hand on the yoke");
    opt.enable_timeout = ay::params::getDouble(pnh, "enable_timeout", 5.0, 0.01, 600.0, "s");
    const std::string setups = ay::params::getString(pnh, "setups", "both");
    if (setups != "both" && setups != "free" && setups != "blocked")
      throw ay::params::ParamError(pnh.resolveName("setups") + " = '" + setups + "': must be one of both, free, blocked");
    opt.free_setup = setups != "blocked";
    opt.blocked_setup = setups != "free";
    const std::string fixture = ay::params::getString(pnh, "fixture", "operator");
    if (fixture == "operator") {
      fixture_mount_ = FixtureMount::kOperator;
    } else if (fixture == "sim_service") {
      fixture_mount_ = FixtureMount::kSimService;
    } else if (fixture.rfind("file:", 0) == 0 && fixture.size() > 5) {
      fixture_mount_ = FixtureMount::kFile;
      fixture_file_ = fixture.substr(5);
      std::error_code ec;
      fs::remove(fixture_file_, ec);  // a file left by an earlier run would hold the yoke from the start
    } else {
      throw ay::params::ParamError(pnh.resolveName("fixture") + " = '" + fixture +
                                   "': must be operator, sim_service or file:PATH");
    }
    request_enable_ = ay::params::getBool(pnh, "request_enable", true);
    const std::string suite = ay::params::getString(pnh, "suite", "own");
    if (suite != "own" && suite != "running")
      throw ay::params::ParamError(pnh.resolveName("suite") + " = '" + suite + "': must be one of own, running");
    attach_ = suite == "running";
    attach_delay_ = ay::params::getDouble(pnh, "attach_delay", 0.5, 0.0, 60.0,
                                          "s of the suite's cycles after the first state seen before the hand-over "
                                          "(a suite starting up takes its start-up enable meanwhile)");
    try {
      experiment_ = std::make_unique<ay::IdentifyExperiment>(spec, opt);
    } catch (const std::invalid_argument& e) {
      throw ay::params::ParamError(pnh.getNamespace() + ": " + e.what());
    }

    sender_ = ay::senderId(ros::this_node::getName());
    command_pub_ = nh.advertise<ay::MotorCommand>("hw/command", 16);
    status_pub_ = pnh.advertise<std_msgs::String>("status", 4, /*latch=*/true);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    safety_sub_ = nh.subscribe("safety/state", 16, &IdentifyNode::onSafety, this, hints);
    state_sub_ = nh.subscribe("hw/state", 1000, &IdentifyNode::onState, this, hints);
    stop_srv_ = pnh.advertiseService("stop", &IdentifyNode::onStop, this);
    mounted_srv_ = pnh.advertiseService("fixture_mounted", &IdentifyNode::onFixtureMounted, this);
    ROS_INFO("identify: yoke '%s', configuration %s, %d realizations x %d periods per set-up (%s), multisine peak "
             "%.2f N.m, fixture %s, %s, output %s (about %.1f s of experiment)",
             yoke_.c_str(), config_where_.c_str(), spec.realizations, spec.periods, setups.c_str(),
             spec.multisine.peak, fixture.c_str(), lockstep_ ? "lockstep" : "real time", output_.c_str(),
             experiment_->samplesPlanned() / opt.rate_hz);
    publishStatus("waiting for the hardware");
  }

  // The main thread: services the node calls (never from the state callback in real time), the end.
  int run() {
    if (attach_) {
      const std::string why = attach();
      if (!why.empty()) return reportAttachFailure(why);
    }
    while (ros::ok()) {
      if (g_sigint.exchange(false)) requestStop("operator stop (Ctrl-C)");
      if (enable_wanted_.exchange(false)) enableDrive(true);
      if (fixture_wanted_.exchange(false)) mountFixture();
      if (finished_.load(std::memory_order_acquire)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!finished_.load(std::memory_order_acquire)) {  // ros shut down under us (roslaunch ended)
      requestStop("the node was shut down");
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
      while (!finished_.load(std::memory_order_acquire) && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    enableDrive(false);  // an orderly end: the drive off before the analysis (the state callback sends zero)
    removeFixtureFile();
    if (attach_) release();
    if (!finished_.load(std::memory_order_acquire) || experiment_->stopped()) return reportStop();
    return analyse();
  }

 private:
  void publishStatus(const std::string& text) {
    std_msgs::String m;
    m.data = text;
    status_pub_.publish(m);
  }

  void requestStop(const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(stop_mutex_);
      stop_why_ = why;
    }
    stop_requested_.store(true, std::memory_order_release);
  }

  bool onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    requestStop("operator stop (the ~stop service)");
    res.success = true;
    res.message = "identification stopping: zero torque from the next cycle";
    return true;
  }

  bool onFixtureMounted(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    mounted_flag_.store(true, std::memory_order_release);
    res.success = true;
    res.message = "fixture mounted: the blocked-yoke set-up starts after the settle time";
    return true;
  }

  void onSafety(const ay::SafetyState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(safety_mutex_);
    if (m->tripped) trip_detail_ = m->detail;
  }

  // ---- a running suite (~suite running): the hand-over of the drive's commands ----

  // Waits for a state that satisfies `ok` (arrived after the call), at most `seconds` of wall time.
  template <class Pred>
  bool waitForState(Pred ok, double seconds) {
    const std::uint64_t after = states_seen_.load(std::memory_order_acquire);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (ros::ok() && std::chrono::steady_clock::now() < end) {
      if (states_seen_.load(std::memory_order_acquire) > after && ok()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }

  // hw/command_source; "" when granted, else the reason.
  std::string commandSource(bool stand_in) {
    const std::string service = nh_.resolveName("hw/command_source");
    ay::CommandSource srv;
    srv.request.requester = ros::this_node::getName();
    srv.request.stand_in = stand_in;
    if (!ros::service::waitForService(service, ros::Duration(2.0)) || !ros::service::call(service, srv))
      return service + " could not be called (a hardware node without the hand-over?)";
    return srv.response.success ? std::string() : srv.response.message;
  }

  // Takes the drive's commands from the running suite's controller: the drive disabled first (torque never
  // changes hands while it can flow). "" on success, else why not.
  std::string attach() {
    publishStatus("attaching to the running suite");
    if (!waitForState([] { return true; }, 60.0)) return "no hw/state from the running suite within 60 s (wall)";
    const std::uint64_t first = newest_cycle_.load(std::memory_order_acquire);
    const auto delay = static_cast<std::uint64_t>(std::llround(attach_delay_ * yoke_config_.rate_hz));
    if (!waitForState([&] { return newest_cycle_.load(std::memory_order_acquire) >= first + delay; },
                      60.0 + 10.0 * attach_delay_))
      return "the running suite's cycles did not advance";
    if (named_.load(std::memory_order_acquire)) {  // already ours (an earlier run's, not given back)
      holding_.store(true, std::memory_order_release);
      return "";
    }
    enabled_at_attach_ = state_enabled_.load(std::memory_order_acquire);
    if (enabled_at_attach_) {
      ROS_INFO("identify: disabling the %s drive to take its commands from the controller", yoke_.c_str());
      if (!callEnable(false).empty() ||
          !waitForState([this] { return !state_enabled_.load(std::memory_order_acquire); }, 5.0))
        return "the drive could not be disabled for the hand-over";
    }
    const std::string refusal = commandSource(true);
    if (!refusal.empty()) return "the hand-over of the drive's commands was refused: " + refusal;
    holding_.store(true, std::memory_order_release);
    ROS_INFO("identify: the %s drive's commands are ours; the controller pauses", yoke_.c_str());
    publishStatus("holding the drive's commands");
    return "";
  }

  // At the end or a stop: the drive disabled (run() asked it), the commands back to the controller, and after a
  // completed experiment the drive enabled again for it if it was enabled when we came.
  void release() {
    if (!holding_.load(std::memory_order_acquire)) return;
    waitForState([this] { return !state_enabled_.load(std::memory_order_acquire); }, 5.0);
    std::string refusal;
    for (int attempt = 0; attempt < 5; ++attempt) {
      refusal = commandSource(false);
      if (refusal.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (!refusal.empty()) {
      ROS_ERROR("identify: the drive's commands could not be given back: %s (the hardware gives them back by itself "
                "after ~handover_timeout without a command from this node)", refusal.c_str());
      return;
    }
    holding_.store(false, std::memory_order_release);
    const bool completed = finished_.load(std::memory_order_acquire) && !experiment_->stopped();
    if (enabled_at_attach_ && completed) {
      // The controller tares C_mes when its law starts: right after the excitation the sensor still rings (the
      // free resonance decays within ~0.1 s, the coasting yoke within ~(Jm + Jy) / f ~ 0.1 s), and a tare of that
      // transient is a torque the admittance then integrates (identify_running.test saw a 0.85 N.m tare walk the
      // yoke to -1.1 rad at Ka = 1). So the drive is re-enabled on a yoke at rest: kResumeSettle of cycles, then
      // |omega_y| below kResumeOmega.
      constexpr double kResumeSettle = 0.5, kResumeOmega = 0.05;  // [s], [rad/s]
      const std::uint64_t from = newest_cycle_.load(std::memory_order_acquire);
      const auto settle = static_cast<std::uint64_t>(std::llround(kResumeSettle * yoke_config_.rate_hz));
      waitForState([&] { return newest_cycle_.load(std::memory_order_acquire) >= from + settle; }, 60.0);
      if (!waitForState([&] { return std::abs(omega_y_.load(std::memory_order_acquire)) < kResumeOmega; }, 10.0))
        ROS_WARN("identify: the %s yoke is not at rest (|omega_y| >= %.2f rad/s) %.1f s after the experiment: "
                 "enabling it for the controller anyway", yoke_.c_str(), kResumeOmega, kResumeSettle);
      const std::string why = callEnable(true);
      if (why.empty())
        ROS_INFO("identify: the commands are back with the %s controller, its drive enabled again", yoke_.c_str());
      else
        ROS_WARN("identify: the commands are back with the %s controller; enabling its drive was refused: %s",
                 yoke_.c_str(), why.c_str());
    } else {
      ROS_WARN("identify: the commands are back with the %s controller, its drive left disabled%s (call "
               "hw/enable true to resume)", yoke_.c_str(), completed ? "" : " after the stop");
    }
  }

  int reportAttachFailure(const std::string& why) {
    if (enabled_at_attach_ && !holding_.load()) callEnable(true);  // leave the suite as we found it
    publishStatus("stopped: " + why);
    fs::create_directories(output_);
    std::ofstream o(output_ + "/report.txt");
    o << "identify: " << yoke_ << ": STOPPED, no plant identified\n" << why << "\n";
    ROS_ERROR("identify: %s (nothing identified; %s/report.txt)", why.c_str(), output_.c_str());
    return 1;
  }

  // hw/enable; "" when taken, else the refusal.
  std::string callEnable(bool on) {
    const std::string service = nh_.resolveName("hw/enable");
    std_srvs::SetBool srv;
    srv.request.data = on;
    if (!ros::service::waitForService(service, ros::Duration(2.0)) || !ros::service::call(service, srv))
      return service + " could not be called";
    return srv.response.success ? std::string() : srv.response.message;
  }

  // One command per state, answering its cycle (the hardware and the lockstep clock wait for it). On a running
  // suite only the states that name this node as the commands' holder are answered (the controller answers the
  // others), and only they drive the experiment.
  void onState(const ay::YokeState::ConstPtr& m) {
    const bool named = m->command_holder == ay::YokeState::COMMANDS_STAND_IN;
    named_.store(named, std::memory_order_release);
    state_enabled_.store(m->drive_state == ay::YokeState::DRIVE_ENABLED, std::memory_order_release);
    newest_cycle_.store(m->cycle, std::memory_order_release);
    omega_y_.store(m->omega_y, std::memory_order_release);
    states_seen_.fetch_add(1, std::memory_order_acq_rel);
    if (attach_ && !named) return;
    ay::IdentifySample s;
    s.cycle = m->cycle;
    s.theta_y = m->theta_y;
    s.theta_m = m->theta_m;
    s.omega_y = m->omega_y;
    s.omega_m = m->omega_m;
    s.torque_measured = m->torque_measured;
    s.drive_enabled = m->drive_state == ay::YokeState::DRIVE_ENABLED;
    constexpr std::uint32_t kStopBits =
        ay::YokeState::FAULT_SAFETY_TRIP | ay::YokeState::FAULT_SENSOR | ay::YokeState::FAULT_DRIVE;
    if ((m->fault_bits & kStopBits) != 0 && !experiment_->finished()) {
      s.fault = true;
      std::lock_guard<std::mutex> lock(safety_mutex_);
      s.fault_text = (m->fault_bits & ay::YokeState::FAULT_SAFETY_TRIP)
                         ? "the monitor tripped" + (trip_detail_.empty() ? std::string() : ": " + trip_detail_)
                     : (m->fault_bits & ay::YokeState::FAULT_SENSOR) ? std::string("the hardware flags a sensor fault")
                                                                      : std::string("the drive reports a fault");
    }
    if (stop_requested_.load(std::memory_order_acquire)) {
      std::lock_guard<std::mutex> lock(stop_mutex_);
      experiment_->stop(stop_why_);
    }
    if (mounted_flag_.exchange(false, std::memory_order_acq_rel)) experiment_->fixtureMounted();
    const ay::IdentifyPhase before = experiment_->phase();
    if (before == ay::IdentifyPhase::kWaitEnable && !s.drive_enabled && request_enable_ && !enable_asked_ &&
        !s.fault) {
      enable_asked_ = true;  // the usual enable path, once: hw/enable refuses a held yoke or a tripped monitor
      if (lockstep_)
        enableDrive(true);  // the hardware waits for this cycle's command: the enable's cycle is exact
      else
        enable_wanted_ = true;  // real time: from the main thread
    }
    double torque = experiment_->step(s);
    if (experiment_->fixtureRequested() && !fixture_asked_) {
      fixture_asked_ = true;
      if (fixture_mount_ == FixtureMount::kFile) {
        std::ofstream(fixture_file_) << "identify: the blocked-yoke fixture\n";
        experiment_->fixtureMounted();
      } else if (fixture_mount_ == FixtureMount::kSimService && lockstep_) {
        mountFixture();  // in lockstep the hardware waits for this cycle's command: the fixture's cycle is exact
        experiment_->fixtureMounted();
      } else if (fixture_mount_ == FixtureMount::kSimService) {
        fixture_wanted_ = true;  // real time: from the main thread, the hold runs meanwhile
      } else {
        ROS_WARN("identify: the free yoke is done. MOUNT THE FIXTURE on the %s yoke (it holds the yoke where it "
                 "is), then call %s", yoke_.c_str(), ros::names::resolve("~fixture_mounted").c_str());
      }
    }
    if (experiment_->phase() != before) publishStatus(std::string("phase: ") + ay::identifyPhaseName(experiment_->phase()));
    ay::MotorCommand c;
    c.header.stamp = m->header.stamp;
    c.cycle = m->cycle;
    c.torque = torque;
    c.sender = sender_;
    command_pub_.publish(c);
    if (experiment_->finished() && !finished_.load(std::memory_order_relaxed)) {
      if (experiment_->stopped()) ROS_ERROR("identify: %s", experiment_->stopReason().c_str());
      finished_.store(true, std::memory_order_release);
    }
  }

  void enableDrive(bool on) {
    const std::string service = nh_.resolveName("hw/enable");
    std_srvs::SetBool srv;
    srv.request.data = on;
    if (!ros::service::waitForService(service, ros::Duration(on ? 2.0 : 0.5)) || !ros::service::call(service, srv)) {
      if (on) requestStop("hw/enable true could not be called (" + service + ")");
      return;
    }
    if (on && !srv.response.success) requestStop("the drive enable was refused: " + srv.response.message);
  }

  void mountFixture() {
    const std::string service = nh_.resolveName("hw/sim/fixture");
    std_srvs::SetBool srv;
    srv.request.data = true;
    if (!ros::service::call(service, srv) || !srv.response.success) {
      requestStop("the simulated fixture could not be mounted (" + service + ": the sim backend only)");
      return;
    }
    if (!lockstep_) mounted_flag_ = true;
  }

  void removeFixtureFile() {
    if (fixture_file_.empty()) return;
    std::error_code ec;
    fs::remove(fixture_file_, ec);
  }

  int reportStop() {
    const std::string why = experiment_->stopped() ? experiment_->stopReason() : "identification did not finish";
    publishStatus("stopped: " + why);
    fs::create_directories(output_);
    std::ofstream o(output_ + "/report.txt");
    o << "identify: " << yoke_ << ": STOPPED, no plant identified\n" << why << "\n";
    if (!bag_.empty()) o << "session: " << bag_ << "\n";
    ROS_ERROR("identify: %s (nothing identified; %s/report.txt)", why.c_str(), output_.c_str());
    return 1;
  }

  int analyse() {
    publishStatus("identifying");
    ay::IdentificationOptions io;
    io.rate_hz = yoke_config_.rate_hz;
    io.delay = yoke_config_.command_delay;
    io.configured_motor_kt = yoke_config_.motor_kt;
    io.ramp_cycles = experiment_->spec().ramp_cycles;
    ay::TwoMassParams start;
    start.k = yoke_config_.plant.k;
    start.f = yoke_config_.plant.f;
    start.Jm = yoke_config_.plant.Jm;
    start.Jy = yoke_config_.plant.Jy;
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const ay::IdentifiedPlant id = ay::identifyPlant(experiment_->recordings(), start, io);
      const double identify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ay::VerdictOptions vo;
      vo.plant_file = output_ + "/plant.yaml";
      const ay::RobustnessVerdict verdict =
          ay::checkIdentifiedPlant(yoke_config_, id, ay::loadControllerDirectory(controllers_dir_), vo);
      ay::IdentifyReportInfo info;
      info.producer = "the identify node";
      info.yoke = yoke_;
      info.config_file = config_where_;
      info.run_note = std::string(lockstep_ ? "lockstep" : "real time") + " through the suite" +
                      (bag_.empty() ? std::string() : ", session " + bag_);
      info.identify_seconds = identify_s;
      ay::writeIdentifyReport(output_, yoke_config_, id, verdict, info);
      ROS_INFO("identify: identified in %.3f s: %s", identify_s, ay::identifiedSummary(id).c_str());
      for (const auto& l : verdict.lines) ROS_INFO("identify: verdict: %s", l.c_str());
      ROS_INFO("identify: wrote %s/plant.yaml and the report (load it with plant_overlay:=%s/plant.yaml)",
               output_.c_str(), fs::absolute(output_).c_str());
      publishStatus(verdict.all_hold ? "done: the shipped limits hold" : "done: the verdict names what no longer holds");
      if (plot_) ay::plotIdentifyReport(ay::params::packageDir(), output_);
      return verdict.all_hold ? 0 : 2;
    } catch (const std::exception& e) {
      ROS_ERROR("identify: the identification failed: %s", e.what());
      publishStatus(std::string("failed: ") + e.what());
      return 1;
    }
  }

 public:
  bool plot_ = true;

 private:
  ros::NodeHandle nh_;
  ay::YokeConfig yoke_config_;
  std::string config_where_, yoke_, output_, controllers_dir_, bag_, fixture_file_;
  bool lockstep_ = false, request_enable_ = true, attach_ = false;
  bool enabled_at_attach_ = false;  // ~suite running: the drive was enabled when the node came (main thread)
  std::atomic<bool> named_{false}, state_enabled_{false}, holding_{false};  // the newest state; the hand-over done
  std::atomic<std::uint64_t> states_seen_{0}, newest_cycle_{0};
  double attach_delay_ = 0.5;  // [s]
  std::atomic<double> omega_y_{0.0};  // [rad/s] of the newest state
  FixtureMount fixture_mount_ = FixtureMount::kOperator;
  std::unique_ptr<ay::IdentifyExperiment> experiment_;  // the state callback's only (one spinner thread)
  std::uint32_t sender_ = 0;
  ros::Publisher command_pub_, status_pub_;
  ros::Subscriber state_sub_, safety_sub_;
  ros::ServiceServer stop_srv_, mounted_srv_;
  std::mutex stop_mutex_, safety_mutex_;
  std::string stop_why_, trip_detail_;
  std::atomic<bool> stop_requested_{false}, finished_{false}, enable_wanted_{false}, fixture_wanted_{false},
      mounted_flag_{false};
  bool enable_asked_ = false, fixture_asked_ = false;
};

}  // namespace

// ~suite running in real time: this process answers every hw/state within the monitor's deadline, as the yoke's
// own controller does, so it runs as the yoke's nodes do: one below the hardware's SCHED_FIFO priority, on its CPU.
// identify.launch cannot know the running suite's mode; its parameters say it (/active_yoke/lockstep, the
// hardware's ~realtime_priority and ~cpu). Before the first NodeHandle, so roscpp's threads inherit it. Nothing in
// lockstep or at normal scheduling (own mode: identify.launch's chrt/taskset prefix).
static void followTheRunningSuitesScheduling() {
  std::string suite;
  if (!ros::param::get("~suite", suite) || suite != "running") return;
  bool lockstep = false;
  ros::param::get("/active_yoke/lockstep", lockstep);
  const std::string hw = ros::names::resolve("hardware");
  int priority = 0, cpu = -1;
  ros::param::get(hw + "/realtime_priority", priority);
  ros::param::get(hw + "/cpu", cpu);
  if (lockstep || priority <= 1) return;
  std::string refused = ay::setRealtimePriority(std::min(99, priority) - 1);
  if (refused.empty()) refused = ay::pinThisThread(cpu);
  if (!refused.empty()) {
    ROS_WARN("identify: the running suite is real time (%s SCHED_FIFO %d), this process cannot follow it: %s "
             "(normal scheduling: on a busy machine its answers may miss the monitor's deadline)",
             hw.c_str(), priority, refused.c_str());
  } else {
    ROS_INFO("identify: following the running suite: SCHED_FIFO %d on CPU %d (%s at %d)", priority - 1, cpu,
             hw.c_str(), priority);
  }
}

int main(int argc, char** argv) {
  ros::init(argc, argv, "identify", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSigint);
  followTheRunningSuitesScheduling();
  ros::NodeHandle nh, pnh("~");
  int rc = 1;
  try {
    IdentifyNode node(nh, pnh);
    node.plot_ = ay::params::getBool(pnh, "plot", true);
    ros::AsyncSpinner spinner(1);  // one thread: the state callback owns the experiment
    spinner.start();
    rc = node.run();
    spinner.stop();
  } catch (const std::exception& e) {
    ay::params::reportFatal(ros::this_node::getName(), e);
    rc = 1;
  }
  ros::shutdown();
  return rc;
}
