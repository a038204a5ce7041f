// The single /clock publisher of the lockstep simulation (node /lockstep_clock).
//
// Cycle k: publish t_k = k T; tick k + 1 once every yoke's hw/command with cycle k (and, with
// ~gate_coupling, every yoke's coupling/torque with cycle k) has arrived, or after ~timeout wall seconds
// (throttled warning). At k = 0 it never times out forward: it re-sends t_0 every ~timeout until every yoke
// has answered, so nodes that start late still catch the first cycle. The suite is therefore deterministic
// whatever the CPU load. Everything runs in ros::spin()'s single thread.
//
// Params: ~yokes [list of namespaces, default [pilot, copilot]], ~rate_hz [Hz, default: rate_hz of
// ~config_file], ~gate_coupling [bool, false], ~timeout [s wall, 2], ~duration [s sim, 0 = forever:
// when reached it stops ticking and shuts down; launch it required="true" to end the launch],
// ~publish_clock [bool, true; false = only end the process after ~duration WALL seconds, the realtime
// form of sim.launch's duration], ~wait_for_subscriber [node name, "" = none: t_0 is not published before that
// node (the rosbag recorder) subscribes every yoke's hw/state, so a recording holds every cycle from 0;
// ~wait_for_subscriber_timeout [s wall, 60] after which it starts anyway with a warning], ~recorder_ack
// [topic, "" = none: std_msgs/UInt64, the last cycle the lockstep_recorder holds completely; the clock then
// never runs more than ~recorder_window cycles (default 200) ahead of it, so the bag misses no cycle however
// slow the recorder is; if it stays silent for ~recorder_timeout wall seconds (default 10) the clock stops
// waiting for it, with an error, rather than stall the simulation].
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <ros/ros.h>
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

class LockstepClock {
 public:
  explicit LockstepClock(ros::NodeHandle& pnh) {
    ros::NodeHandle nh;
    if (!pnh.getParam("yokes", yokes_)) {
      std::string text;  // `rosrun ... _yokes:=pilot,copilot` arrives as a string
      if (pnh.getParam("yokes", text)) {
        for (char& c : text)
          if (c == ',' || c == '[' || c == ']') c = ' ';
        std::istringstream words(text);
        for (std::string w; words >> w;) yokes_.push_back(w);
      } else if (pnh.hasParam("yokes")) {
        throw params::ParamError(pnh.resolveName("yokes") + ": must be a list of strings (or \"pilot,copilot\")");
      } else {
        yokes_ = {"pilot", "copilot"};
      }
    }
    if (yokes_.empty()) throw params::ParamError(pnh.resolveName("yokes") + ": must not be empty");
    double default_rate = 1000.0;
    if (!pnh.hasParam("rate_hz")) default_rate = params::loadYokeConfigParam(pnh).rate_hz;
    const double rate = params::getDouble(pnh, "rate_hz", default_rate, 1.0, 100000.0, "Hz");
    period_ns_ = static_cast<std::uint64_t>(std::llround(1e9 / rate));
    gate_coupling_ = params::getBool(pnh, "gate_coupling", false);
    timeout_ = params::getDouble(pnh, "timeout", 2.0, 1e-3, 3600.0, "s");
    duration_ = params::getDouble(pnh, "duration", 0.0, 0.0, 1e9, "s");
    publish_clock_ = params::getBool(pnh, "publish_clock", true);
    wait_for_ = params::getString(pnh, "wait_for_subscriber", "");
    wait_timeout_ = params::getDouble(pnh, "wait_for_subscriber_timeout", 60.0, 0.0, 3600.0, "s");
    const std::string recorder_ack = params::getString(pnh, "recorder_ack", "");
    recorder_window_ = static_cast<std::uint64_t>(params::getInt(pnh, "recorder_window", 200, 1, 100000, "cycles"));
    recorder_timeout_ = params::getDouble(pnh, "recorder_timeout", 10.0, 0.1, 3600.0, "s");

    if (!publish_clock_) {
      if (duration_ <= 0.0) return;
      auto start_end_timer = [this, nh]() mutable {
        end_timer_ = nh.createWallTimer(ros::WallDuration(duration_), [this](const ros::WallTimerEvent&) {
          ROS_INFO("lockstep_clock: duration %.3f s (wall) reached: shutting down", duration_);
          ros::shutdown();
        }, true);
      };
      if (wait_for_.empty()) {
        start_end_timer();
        return;
      }
      // The real-time mocks wait for the recorder too: count the duration from when it listens.
      for (const auto& y : yokes_) wait_topics_.push_back("/" + y + "/hw/state");
      wait_started_ = std::chrono::steady_clock::now();
      check_timer_ = nh.createWallTimer(ros::WallDuration(0.1), [this, start_end_timer](const ros::WallTimerEvent&) mutable {
        const bool timed_out =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wait_started_).count() > wait_timeout_;
        if (!nodeSubscribesAll(wait_for_, wait_topics_) && !timed_out) return;
        check_timer_.stop();
        start_end_timer();
      });
      return;
    }

    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", kCycleTopicQueue);
    have_command_.assign(yokes_.size(), false);
    have_coupling_.assign(yokes_.size(), false);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    for (std::size_t i = 0; i < yokes_.size(); ++i) {
      subs_.push_back(nh.subscribe<MotorCommand>(
          ros::names::append(yokes_[i], "hw/command"), 8,
          [this, i](const MotorCommand::ConstPtr& m) { mark(have_command_, i, m->cycle); }, ros::VoidConstPtr(), hints));
      if (gate_coupling_)
        subs_.push_back(nh.subscribe<CouplingTorque>(
            ros::names::append(yokes_[i], "coupling/torque"), 8,
            [this, i](const CouplingTorque::ConstPtr& m) { mark(have_coupling_, i, m->cycle); }, ros::VoidConstPtr(),
            hints));
    }
    if (!recorder_ack.empty()) {
      gate_recorder_ = true;
      subs_.push_back(nh.subscribe<std_msgs::UInt64>(recorder_ack, 16, [this](const std_msgs::UInt64::ConstPtr& m) {
        recorder_acked_ = std::max(recorder_acked_, m->data);
        have_recorder_ack_ = true;
        last_recorder_ack_ = std::chrono::steady_clock::now();
        if (blocked_on_recorder_ && recorderAllows(k_ + 1)) {
          blocked_on_recorder_ = false;
          ++k_;
          publishTick();
        }
      }, ros::VoidConstPtr(), hints));
    }
    check_timer_ = nh.createWallTimer(ros::WallDuration(std::min(0.01, timeout_ / 4.0)),
                                      [this](const ros::WallTimerEvent&) { checkTimeout(); });
    std::string list;
    for (const auto& y : yokes_) list += " " + y;
    ROS_INFO("lockstep_clock: T = %.6f s, yokes:%s, gate_coupling %s, timeout %.3f s, duration %.3f s%s",
             period_ns_ * 1e-9, list.c_str(), gate_coupling_ ? "on" : "off", timeout_, duration_,
             gate_recorder_ ? (", at most " + std::to_string(recorder_window_) + " cycles ahead of " + recorder_ack)
                                  .c_str()
                            : "");
    if (!wait_for_.empty()) {
      // rosbag record (like any node under use_sim_time) subscribes only once the time is valid (non-zero):
      // hence t_0 = 1 ns below. Cycle 0 is then held until the recorder listens, and re-sent once.
      for (const auto& y : yokes_) wait_topics_.push_back("/" + y + "/hw/state");
      waiting_ = true;
      wait_started_ = std::chrono::steady_clock::now();
      ROS_INFO("lockstep_clock: waiting for %s to subscribe before cycle 0", wait_for_.c_str());
    }
    publishTick();
  }

 private:
  void mark(std::vector<bool>& flags, std::size_t i, std::uint64_t cycle) {
    if (cycle < k_) return;  // an answer to an earlier tick (e.g. a repeated t_0)
    flags[i] = true;
    if (complete()) advance();
  }

  bool complete() const {
    for (std::size_t i = 0; i < yokes_.size(); ++i)
      if (!have_command_[i] || (gate_coupling_ && !have_coupling_[i])) return false;
    return true;
  }

  void advance() {
    if (waiting_) return;  // cycle 0 is held until the recorder listens
    if (duration_ > 0.0 && static_cast<double>((k_ + 1) * period_ns_) * 1e-9 > duration_ + 0.5e-9 * period_ns_) {
      if (!finished_) {
        finished_ = true;
        ROS_INFO("lockstep_clock: duration %.3f s (sim) reached after %llu cycles (%llu timeouts): shutting down",
                 duration_, static_cast<unsigned long long>(k_), static_cast<unsigned long long>(timeouts_));
        ros::shutdown();
      }
      return;
    }
    if (gate_recorder_ && !recorderAllows(k_ + 1)) {
      if (!blocked_on_recorder_) blocked_since_ = std::chrono::steady_clock::now();
      blocked_on_recorder_ = true;  // the next ack ticks
      return;
    }
    ++k_;
    publishTick();
  }

  bool recorderAllows(std::uint64_t k) const {
    return k <= recorder_window_ || (have_recorder_ack_ && recorder_acked_ + recorder_window_ >= k);
  }

  void publishTick() {
    std::fill(have_command_.begin(), have_command_.end(), false);
    std::fill(have_coupling_.begin(), have_coupling_.end(), false);
    rosgraph_msgs::Clock msg;
    msg.clock.fromNSec(k_ == 0 ? 1 : k_ * period_ns_);  // t = 0 would read as "no time yet" under use_sim_time
    clock_pub_.publish(msg);
    // t_0 is re-sent at most every 0.5 s, so late starters catch it quickly whatever ~timeout is.
    const double wait = k_ == 0 ? std::min(timeout_, 0.5) : timeout_;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(wait));
  }

  void checkTimeout() {
    if (waiting_) {
      const auto now = std::chrono::steady_clock::now();
      if (now < next_poll_) return;
      next_poll_ = now + std::chrono::milliseconds(100);
      const bool timed_out = std::chrono::duration<double>(now - wait_started_).count() > wait_timeout_;
      if (subscribed_at_ == std::chrono::steady_clock::time_point{}) {
        if (!nodeSubscribesAll(wait_for_, wait_topics_) && !timed_out) return;
        if (timed_out) ROS_WARN("lockstep_clock: %s did not subscribe within %.0f s: starting anyway", wait_for_.c_str(), wait_timeout_);
        subscribed_at_ = now;
        return;
      }
      // The master lists a subscriber before its connections are up: give them a moment.
      if (std::chrono::duration<double>(now - subscribed_at_).count() < 0.5) return;
      waiting_ = false;
      publishTick();  // cycle 0 again, now recorded
      return;
    }
    if (blocked_on_recorder_) {
      const auto now = std::chrono::steady_clock::now();
      const auto since = have_recorder_ack_ ? std::max(last_recorder_ack_, blocked_since_) : blocked_since_;
      if (std::chrono::duration<double>(now - since).count() < recorder_timeout_) return;
      ROS_ERROR("lockstep_clock: no recorder acknowledgement for %.1f s (wall) at cycle %llu (last acknowledged "
                "%llu): no longer waiting for the recorder, the bag may miss cycles from here",
                recorder_timeout_, static_cast<unsigned long long>(k_),
                static_cast<unsigned long long>(recorder_acked_));
      gate_recorder_ = false;
      blocked_on_recorder_ = false;
      ++k_;
      publishTick();
      return;
    }
    if (finished_ || std::chrono::steady_clock::now() < deadline_) return;
    std::string missing;
    for (std::size_t i = 0; i < yokes_.size(); ++i) {
      if (!have_command_[i]) missing += " /" + yokes_[i] + "/hw/command";
      if (gate_coupling_ && !have_coupling_[i]) missing += " /" + yokes_[i] + "/coupling/torque";
    }
    if (k_ == 0) {
      ROS_INFO_THROTTLE(5.0, "lockstep_clock: waiting for the first cycle from:%s", missing.c_str());
      const auto saved_command = have_command_, saved_coupling = have_coupling_;
      publishTick();  // re-send t_0, keep what already answered
      have_command_ = saved_command;
      have_coupling_ = saved_coupling;
      return;
    }
    ++timeouts_;
    ROS_WARN_THROTTLE(2.0, "lockstep_clock: cycle %llu timed out after %.3f s (wall) waiting for:%s (%llu timeouts)",
                      static_cast<unsigned long long>(k_), timeout_, missing.c_str(),
                      static_cast<unsigned long long>(timeouts_));
    advance();
  }

  std::vector<std::string> yokes_;
  std::uint64_t period_ns_ = 1000000;
  bool gate_coupling_ = false, publish_clock_ = true, finished_ = false;
  double timeout_ = 2.0, duration_ = 0.0;
  std::uint64_t k_ = 0, timeouts_ = 0;
  std::vector<bool> have_command_, have_coupling_;
  std::chrono::steady_clock::time_point deadline_, wait_started_, next_poll_, subscribed_at_;
  std::string wait_for_;
  std::vector<std::string> wait_topics_;
  double wait_timeout_ = 60.0;
  bool waiting_ = false;
  bool gate_recorder_ = false, blocked_on_recorder_ = false, have_recorder_ack_ = false;
  std::uint64_t recorder_acked_ = 0, recorder_window_ = 200;
  double recorder_timeout_ = 10.0;
  std::chrono::steady_clock::time_point last_recorder_ack_, blocked_since_;
  ros::Publisher clock_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer check_timer_, end_timer_;
};

}  // namespace
}  // namespace active_yoke

int main(int argc, char** argv) {
  ros::init(argc, argv, "lockstep_clock");
  ros::NodeHandle pnh("~");
  try {
    active_yoke::LockstepClock clock(pnh);
    ros::spin();
  } catch (const std::exception& e) {
    active_yoke::params::reportFatal(ros::this_node::getName(), e);
    ros::shutdown();
    return 1;
  }
  return 0;
}
