// The bench in a browser (issue 21): the Foxglove WebSocket bridge as a nodelet (active_yoke/Bridge) or a plain
// node (`bridge`). The protocol, the queues, the rates and who may do what are core/bridge's; this is the wiring:
//  - channels: the suite's topics with their message definitions (ros::message_traits), subscribed as
//    topic_tools::ShapeShifter only while some client subscribes; the serialized bytes are posted to the
//    bridge's I/O thread. The bridge runs apart from the yokes' manager at normal priority (launch/console.launch):
//    it never touches a real-time thread, and its death stops nothing.
//  - parameters: `<target>/<name>` for every dynamic_reconfigure server in ~reconfigure (the yokes' controllers,
//    /coupling): a set is a `<target>/set_parameters` call with only the named fields, the very request
//    `dynparam set` makes, so every check of the node applies; a value the node sent back unchanged is a refusal,
//    and its text (the node's ROS_ERROR, read from /rosout) goes to the client as an error status.
//  - services: each yoke's safety/reset (std_srvs/Trigger) and hw/enable (std_srvs/SetBool), and the bridge's own
//    ~record (std_srvs/SetBool: start / stop a recorded session, `rosbag record` of record.launch's topics into
//    ~record_dir; its state on ~recording).
// Every control action is logged with the client it came from. Calls to ROS (subscribe, services) run on a
// callback queue of their own, never on the bridge's I/O thread.
#pragma once

#include <atomic>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/Config.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <std_srvs/SetBool.h>

#include "active_yoke/core/bridge/session_recording.h"

#include "active_yoke/core/bridge/websocket_server.h"

namespace active_yoke {

class BridgeNodelet : public nodelet::Nodelet, public bridge::BridgeHandler {
 public:
  ~BridgeNodelet() override;

  // BridgeHandler (on the bridge's I/O thread: each hands its work to control_queue_).
  void onFirstSubscriber(uint32_t channel_id) override;
  void onLastUnsubscribed(uint32_t channel_id) override;
  void setParameters(bridge::ClientId client, const std::string& origin,
                     const std::vector<bridge::Parameter>& parameters, const std::string& request_id) override;
  void getParameters(bridge::ClientId client, const std::vector<std::string>& names,
                     const std::string& request_id) override;
  void callService(bridge::ClientId client, const std::string& origin, const bridge::Service& service,
                   uint32_t call_id, const std::string& encoding, const std::vector<uint8_t>& payload) override;

 private:
  struct Topic {
    std::string name, type;
    ros::Subscriber sub;
  };
  struct Target {  // a dynamic_reconfigure server
    std::string name;
    ros::Subscriber updates;
    dynamic_reconfigure::Config config;  // in force, as last published
    bool known = false;
  };

  void onInit() override;
  void defer(std::function<void()> fn);
  void subscribeTopic(uint32_t channel_id);
  void onConfig(const std::string& target, const dynamic_reconfigure::ConfigConstPtr& config);
  void onLog(const rosgraph_msgs::LogConstPtr& log);
  std::vector<bridge::Parameter> parametersOf(const std::string& target, const dynamic_reconfigure::Config& c) const;
  std::vector<bridge::Parameter> currentParameters(const std::vector<std::string>& names);
  std::string refusalText(const std::string& target, const ros::WallTime& since);
  bool onRecord(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void publishRecording();  // under recording_mutex_
  void serviceCall(bridge::ClientId client, const std::string& origin, const bridge::Service& service,
                   uint32_t call_id, const std::vector<uint8_t>& payload);

  std::unique_ptr<bridge::WebSocketServer> server_;
  ros::CallbackQueue control_queue_;
  std::unique_ptr<ros::AsyncSpinner> control_spinner_;
  ros::NodeHandle nh_;
  std::map<uint32_t, Topic> topics_;  // by channel id
  std::mutex targets_mutex_;          // the config callbacks (nodelet queue) against the control queue
  std::map<std::string, Target> targets_;
  ros::Subscriber log_sub_;
  std::mutex log_mutex_;
  std::deque<std::pair<ros::WallTime, rosgraph_msgs::Log>> recent_errors_;
  std::atomic<uint64_t> type_mismatches_{0};
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
  // ~record (std_srvs/SetBool) starts / stops one recorded session (core/bridge/session_recording.h); ~recording
  // (latched std_msgs/String) says the bag being written, "" when none.
  std::mutex recording_mutex_;  // the service (nodelet queue) against the reaping timer
  std::unique_ptr<bridge::SessionRecording> recording_;
  ros::ServiceServer record_srv_;
  ros::Publisher recording_pub_;
  ros::WallTimer recording_timer_;
};

}  // namespace active_yoke
