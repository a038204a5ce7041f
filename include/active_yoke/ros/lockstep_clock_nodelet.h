// The single /clock publisher of the lockstep simulation (node /lockstep_clock): the core LockstepGate decides
// when cycle k + 1 may follow; this nodelet subscribes the answers, asks the master whether the recorder
// listens, publishes /clock and logs. With ~publish_clock false it only ends the process after ~duration wall
// seconds (the real-time form of sim.launch's duration). Every callback runs on the nodelet's single-threaded
// queue.
//
// Params: ~yokes [list of namespaces, default [pilot, copilot]], ~rate_hz [Hz, default: rate_hz of
// ~config_file], ~gate_coupling [bool, false], ~timeout [s wall, 2], ~duration [s sim, 0 = forever:
// when reached it stops ticking and shuts down; launch it required="true" to end the launch],
// ~publish_clock [bool, true], ~wait_for_subscriber [node name, "" = none: cycle 0 is held until that node (the
// recorder) subscribes every yoke's hw/state, so a recording holds every cycle from 0],
// ~wait_for_subscriber_timeout [s wall, 60] after which it starts anyway with a warning, ~recorder_ack [topic,
// "" = none: std_msgs/UInt64, the last cycle the lockstep_recorder holds completely], ~recorder_window [cycles,
// 200], ~recorder_timeout [s wall, 10].
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include "active_yoke/core/sim/lockstep_gate.h"

namespace active_yoke {

class LockstepClockNodelet : public nodelet::Nodelet {
 public:
  LockstepClockNodelet() = default;

 private:
  void onInit() override;
  void startWallDuration();  // ~publish_clock false
  void onCheckTimer();
  void pollSubscriber(double now);
  void apply(const LockstepGate::Step& step);
  std::string missing() const;
  static double wallNow();

  std::vector<std::string> yokes_;
  double timeout_ = 2.0, duration_ = 0.0, recorder_timeout_ = 10.0;  // [s] wall, sim, wall
  std::string wait_for_, recorder_ack_;
  std::vector<std::string> wait_topics_;
  double wait_timeout_ = 60.0;
  double wait_started_ = 0.0, next_poll_ = 0.0, subscribed_at_ = -1.0;
  std::unique_ptr<LockstepGate> gate_;

  ros::Publisher clock_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer check_timer_, end_timer_;
};

}  // namespace active_yoke
