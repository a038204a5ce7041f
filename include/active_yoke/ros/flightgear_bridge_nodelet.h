// Node `flightgear_bridge` (nodelet active_yoke/FlightGearBridge): the bench as FlightGear's control loading.
// Wiring only; what it decides is core/flightgear (FlightGearBridge, FlightLink).
//
// Params: ~config_file [path of config/flightgear/<aircraft>.yaml, required], ~protocol_dir [default: the
// package's flightgear/Protocol], ~yokes [namespaces that get the force-feel inputs, default [pilot, copilot]],
// ~elevator_yoke [whose theta_y is sent as the elevator, default pilot], ~yoke_state_timeout [s, default 0.1: an
// older hw/state sends nothing].
// Publishes, while the link is live (FlightGear sending, not paused): /<yoke>/feel/flight_state
// (FeelFlightState), /<yoke>/feel/autopilot (FeelAutopilot); /<yoke>/feel/trim (FeelTrim) when FlightGear's trim
// moves; /flightgear/attitude (geometry_msgs/Vector3Stamped: x roll, y pitch [rad]) for the record. While it
// is not, nothing: the feel's staleness checks fade it to its safe profile and stop every cue.
// Subscribes: /<elevator_yoke>/hw/state (theta_y), /<yoke>/controller/feel_state (an "overridden" autopilot:
// the pilot's force disengaged it, so FlightGear's autopilot lock is sent off).
// Timers on the node's clock (sim time in lockstep), off every real-time thread; /diagnostics: the link's status
// and the datagram counters. It never enables a drive.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include "active_yoke/FeelState.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/config/flightgear_config.h"
#include "active_yoke/core/flightgear/flightgear_bridge.h"

namespace active_yoke {

class FlightGearBridgeNodelet : public nodelet::Nodelet {
 public:
  FlightGearBridgeNodelet() = default;

 private:
  void onInit() override;
  void onPublishTimer(const ros::TimerEvent& e);
  void onSendTimer(const ros::TimerEvent& e);
  void onYokeState(const YokeState::ConstPtr& m);
  void onFeelState(std::size_t yoke, const FeelState::ConstPtr& m);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  FlightGearConfig config_;
  std::unique_ptr<flightgear::FlightGearBridge> bridge_;
  std::vector<std::string> yokes_;
  struct YokeIo {
    ros::Publisher flight_state, autopilot, trim;
    ros::Subscriber feel_state;
    bool overridden = false;
  };
  std::vector<YokeIo> io_;
  ros::Subscriber yoke_state_sub_;
  ros::Publisher attitude_pub_;
  ros::Timer publish_timer_, send_timer_;
  double theta_y_ = 0.0;
  ros::Time theta_stamp_;
  double yoke_state_timeout_ = 0.1;
  double last_trim_theta_ = 0.0;
  bool trim_published_ = false;
  flightgear::FeelInputs last_inputs_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
};

}  // namespace active_yoke
