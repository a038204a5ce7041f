// The controller's force feel (issue 20), the ROS side: ~profile at start-up, the input topics
// feel/{flight_state, autopilot, trim}, controller/feel_state (FeelState) at a telemetry rate, the service
// controller/set_feel_profile. The feel itself and every hand-off to the loop are core/feel/feel_runtime.h; this
// is the wiring. Only built when ~profile is set: without it the controller runs the linear admittance of the
// yoke config as before (the paper's feel, reconfigurable).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "active_yoke/FeelAutopilot.h"
#include "active_yoke/FeelFlightState.h"
#include "active_yoke/FeelState.h"
#include "active_yoke/FeelTrim.h"
#include "active_yoke/SetFeelProfile.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/feel/feel_runtime.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/ros/telemetry_publisher.h"

namespace active_yoke {

class ControllerFeel {
 public:
  // Reads ~profile (empty: returns nullptr), ~safe_profile, ~feel_flight_max_age, ~feel_autopilot_max_age,
  // ~feel_trim_max_age, ~feel_state_rate. Throws std::runtime_error naming the parameter, the profile's key,
  // value and range, or (safety on) the safety check's reason with the nearest safe value.
  // `safety` null: the profile is only validated (~safe_impedance_check false).
  static std::unique_ptr<ControllerFeel> load(const ros::NodeHandle& pnh, const YokeConfig& yoke,
                                              std::shared_ptr<const SafeImpedanceCheck> safety);

  const FeelProfile& startProfile() const { return start_; }
  FeelRuntime& runtime() { return *runtime_; }
  std::string describe() const;  // for controller/configuration and the start-up log

  // Subscribers on `input_queue` (the control queue in lockstep, so the order is deterministic), the service and
  // the telemetry publisher. nh: the yoke's namespace; pnh: the controller's.
  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh, ros::CallbackQueue* input_queue, bool lockstep, int cpu,
             int telemetry_priority, const std::string& thread_name);
  void stop();

  // The loop, each cycle after runtime().update(): FeelState every `decimation` cycles (no allocation).
  void publishState(const ros::Time& stamp, std::uint64_t cycle);

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const;

 private:
  ControllerFeel() = default;
  // Resolves, loads and safety-checks a profile; throws std::runtime_error with the reason.
  FeelProfile loadChecked(const std::string& name_or_path) const;
  bool onSetProfile(SetFeelProfile::Request& req, SetFeelProfile::Response& res);
  double stampOf(const std_msgs::Header& h) const;

  YokeConfig yoke_;
  std::shared_ptr<const SafeImpedanceCheck> safety_;
  std::string package_root_;
  std::string start_name_, safe_name_;
  std::string name_;  // for the log
  FeelProfile start_;
  std::unique_ptr<FeelRuntime> runtime_;
  std::uint64_t decimation_ = 20;  // cycles between two FeelState
  ros::Subscriber flight_sub_, autopilot_sub_, trim_sub_;
  ros::ServiceServer service_;
  ros::Publisher state_pub_;
  FeelState msg_;  // loop side, pre-sized strings
  TelemetryPublisher<FeelState> telemetry_;
  std::atomic<std::uint64_t> refused_switches_{0};
};

}  // namespace active_yoke
