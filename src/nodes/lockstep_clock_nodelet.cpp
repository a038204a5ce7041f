// Lockstep clock nodelet: see include/active_yoke/ros/lockstep_clock_nodelet.h and core/sim/lockstep_gate.h.
#include "active_yoke/ros/lockstep_clock_nodelet.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/SetBool.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/UInt64.h>

#include "active_yoke/CouplingTorque.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/ros/topic_queues.h"
#include "active_yoke/ros/wait_for_subscriber.h"

namespace active_yoke {

namespace {
// The master lists a subscriber before its connections are up: give them a moment.
constexpr double kConnectionSettle = 0.5;  // [s] wall
constexpr double kSubscriberPoll = 0.1;    // [s] wall

std::vector<std::string> readYokes(ros::NodeHandle& pnh) {
  std::vector<std::string> yokes;
  if (pnh.getParam("yokes", yokes)) return yokes;
  std::string text;  // `rosrun ... _yokes:=pilot,copilot` arrives as a string
  if (pnh.getParam("yokes", text)) {
    for (char& c : text)
      if (c == ',' || c == '[' || c == ']') c = ' ';
    std::istringstream words(text);
    for (std::string w; words >> w;) yokes.push_back(w);
    return yokes;
  }
  if (pnh.hasParam("yokes"))
    throw params::ParamError(pnh.resolveName("yokes") + ": must be a list of strings (or \"pilot,copilot\")");
  return {"pilot", "copilot"};
}
}  // namespace

double LockstepClockNodelet::wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void LockstepClockNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  LockstepGate::Config gate;
  bool publish_clock = true;
  try {
    yokes_ = readYokes(pnh);
    if (yokes_.empty()) throw params::ParamError(pnh.resolveName("yokes") + ": must not be empty");
    double default_rate = 1000.0;
    if (!pnh.hasParam("rate_hz")) default_rate = params::loadYokeConfigParam(pnh).rate_hz;
    const double rate = params::getDouble(pnh, "rate_hz", default_rate, 1.0, 100000.0, "Hz");
    gate.participants = yokes_.size();
    gate.period_ns = static_cast<std::uint64_t>(std::llround(1e9 / rate));
    gate.gate_coupling = params::getBool(pnh, "gate_coupling", false);
    timeout_ = gate.timeout = params::getDouble(pnh, "timeout", 2.0, 1e-3, 3600.0, "s");
    duration_ = gate.duration = params::getDouble(pnh, "duration", 0.0, 0.0, 1e9, "s");
    publish_clock = params::getBool(pnh, "publish_clock", true);
    wait_for_ = params::getString(pnh, "wait_for_subscriber", "");
    wait_timeout_ = params::getDouble(pnh, "wait_for_subscriber_timeout", 60.0, 0.0, 3600.0, "s");
    recorder_ack_ = params::getString(pnh, "recorder_ack", "");
    gate.gate_recorder = !recorder_ack_.empty();
    gate.recorder_window =
        static_cast<std::uint64_t>(params::getInt(pnh, "recorder_window", 200, 1, 100000, "cycles"));
    recorder_timeout_ = gate.recorder_timeout = params::getDouble(pnh, "recorder_timeout", 10.0, 0.1, 3600.0, "s");
    if (publish_clock) gate_ = std::make_unique<LockstepGate>(gate, !wait_for_.empty());
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;
  }
  for (const auto& y : yokes_) wait_topics_.push_back("/" + y + "/hw/state");

  if (!publish_clock) {
    if (duration_ <= 0.0) return;
    if (wait_for_.empty()) {
      startWallDuration();
      return;
    }
    // The real-time mocks wait for the recorder too: count the duration from when it listens.
    wait_started_ = wallNow();
    check_timer_ = nh.createWallTimer(ros::WallDuration(kSubscriberPoll), [this](const ros::WallTimerEvent&) {
      const bool timed_out = wallNow() - wait_started_ > wait_timeout_;
      if (!nodeSubscribesAll(wait_for_, wait_topics_) && !timed_out) return;
      check_timer_.stop();
      startWallDuration();
    });
    return;
  }

  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", kCycleTopicQueue);
  // Everything the callbacks read is set before the first of them can run: onInit runs on the manager's thread,
  // the callbacks on this nodelet's queue from the moment a subscriber or the check timer exists. (The wait for
  // the recorder used to start after the check timer: an expiry run before it saw a wait started at 0 s, a
  // timeout, and released cycle 0 without the recorder; feel_test_wrong_bench lost its first cycles once on a
  // loaded machine, and test/ros/feel_test_clock_wait.cpp reproduces the interleaving.)
  const bool held = gate_->held();
  if (held) wait_started_ = wallNow();
  // rosbag record (like any node under use_sim_time) subscribes only once the time is valid (non-zero): hence
  // t_0 = 1 ns. When held, cycle 0 stays until the recorder listens, and is re-sent once (pollSubscriber). Nobody
  // is connected yet: t_0 is re-sent until every participant answered it (LockstepGate).
  apply(gate_->start(wallNow()));
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  for (std::size_t i = 0; i < yokes_.size(); ++i) {
    subs_.push_back(nh.subscribe<MotorCommand>(
        ros::names::append(yokes_[i], "hw/command"), 8,
        [this, i](const MotorCommand::ConstPtr& m) { apply(gate_->onCommand(i, m->cycle, wallNow())); },
        ros::VoidConstPtr(), hints));
    if (gate.gate_coupling)
      subs_.push_back(nh.subscribe<CouplingTorque>(
          ros::names::append(yokes_[i], "coupling/torque"), 8,
          [this, i](const CouplingTorque::ConstPtr& m) { apply(gate_->onCoupling(i, m->cycle, wallNow())); },
          ros::VoidConstPtr(), hints));
  }
  if (gate.gate_recorder) {
    subs_.push_back(nh.subscribe<std_msgs::UInt64>(
        recorder_ack_, 16,
        [this](const std_msgs::UInt64::ConstPtr& m) { apply(gate_->onRecorderAck(m->data, wallNow())); },
        ros::VoidConstPtr(), hints));
  }
  check_timer_ = nh.createWallTimer(ros::WallDuration(std::min(0.01, timeout_ / 4.0)),
                                    [this](const ros::WallTimerEvent&) { onCheckTimer(); });
  // From here on the callbacks may run: onInit only logs what it read above.
  std::string list;
  for (const auto& y : yokes_) list += " " + y;
  NODELET_INFO("lockstep_clock: T = %.6f s, yokes:%s, gate_coupling %s, timeout %.3f s, duration %.3f s%s",
               gate.period_ns * 1e-9, list.c_str(), gate.gate_coupling ? "on" : "off", timeout_, duration_,
               gate.gate_recorder ? (", at most " + std::to_string(gate.recorder_window) + " cycles ahead of " +
                                     recorder_ack_).c_str()
                                  : "");
  if (held) NODELET_INFO("lockstep_clock: waiting for %s to subscribe before cycle 0", wait_for_.c_str());
}

void LockstepClockNodelet::startWallDuration() {
  end_timer_ = getNodeHandle().createWallTimer(
      ros::WallDuration(duration_),
      [this](const ros::WallTimerEvent&) {
        // An orderly end: the drives go to zero torque first, so the nodes' shutdown in any order is not a
        // controller that stopped answering an enabled drive (which the monitor would rightly trip on).
        for (const auto& y : yokes_) {
          std_srvs::SetBool disable;
          disable.request.data = false;
          const std::string service = ros::names::append("/" + y, "hw/enable");
          if (!ros::service::exists(service, false) || !ros::service::call(service, disable))
            NODELET_WARN("lockstep_clock: could not disable %s before shutting down", service.c_str());
        }
        ros::WallDuration(0.05).sleep();  // a few cycles with the drives disabled
        NODELET_INFO("lockstep_clock: duration %.3f s (wall) reached: drives disabled, shutting down", duration_);
        ros::requestShutdown();
      },
      true);
}

void LockstepClockNodelet::onCheckTimer() {
  const double now = wallNow();
  if (gate_->held()) {
    pollSubscriber(now);
    return;
  }
  apply(gate_->onTimer(now));
}

void LockstepClockNodelet::pollSubscriber(double now) {
  if (now < next_poll_) return;
  next_poll_ = now + kSubscriberPoll;
  if (subscribed_at_ < 0.0) {
    const bool timed_out = now - wait_started_ > wait_timeout_;
    if (!nodeSubscribesAll(wait_for_, wait_topics_) && !timed_out) return;
    if (timed_out)
      NODELET_WARN("lockstep_clock: %s did not subscribe within %.0f s: starting anyway", wait_for_.c_str(),
                   wait_timeout_);
    subscribed_at_ = now;
    return;
  }
  if (now - subscribed_at_ < kConnectionSettle) return;
  apply(gate_->release(now));  // cycle 0 again, now recorded
}

std::string LockstepClockNodelet::missing() const {
  std::string text;
  for (std::size_t i = 0; i < yokes_.size(); ++i) {
    if (gate_->missingCommand(i)) text += " /" + yokes_[i] + "/hw/command";
    if (gate_->missingCoupling(i)) text += " /" + yokes_[i] + "/coupling/torque";
  }
  return text;
}

void LockstepClockNodelet::apply(const LockstepGate::Step& step) {
  if (step.resent_first)
    NODELET_INFO_THROTTLE(5.0, "lockstep_clock: waiting for the first cycle from:%s", missing().c_str());
  if (step.timed_out)
    NODELET_WARN_THROTTLE(2.0, "lockstep_clock: cycle %llu timed out after %.3f s (wall) waiting for:%s (%llu timeouts)",
                          static_cast<unsigned long long>(gate_->cycle() - (step.tick ? 1 : 0)), timeout_,
                          missing().c_str(), static_cast<unsigned long long>(gate_->timeouts()));
  if (step.recorder_given_up)
    NODELET_ERROR("lockstep_clock: no recorder acknowledgement for %.1f s (wall) at cycle %llu (last acknowledged "
                  "%llu): no longer waiting for the recorder, the bag may miss cycles from here",
                  recorder_timeout_, static_cast<unsigned long long>(gate_->cycle() - 1),
                  static_cast<unsigned long long>(gate_->recorderAcked()));
  if (step.finished) {
    NODELET_INFO("lockstep_clock: duration %.3f s (sim) reached after %llu cycles (%llu timeouts): shutting down",
                 duration_, static_cast<unsigned long long>(gate_->cycle()),
                 static_cast<unsigned long long>(gate_->timeouts()));
    ros::requestShutdown();
  }
  if (step.tick) {
    rosgraph_msgs::Clock msg;
    msg.clock.fromNSec(gate_->clockNs());
    clock_pub_.publish(msg);
  }
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::LockstepClockNodelet, nodelet::Nodelet)
