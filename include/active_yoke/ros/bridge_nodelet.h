// The bench in a browser (issue 21): the Foxglove WebSocket bridge as a nodelet (active_yoke/Bridge) or a plain
// node (`bridge`). The protocol, the queues, the rates and who may do what are core/bridge's; this is the wiring:
//  - channels: the suite's topics with their message definitions (ros::message_traits), subscribed with their own
//    message types only while some client subscribes. Loaded into the yokes' manager (/yokes_manager,
//    console.launch's default in sim.launch / bench.launch), roscpp hands it the publishers' messages by pointer:
//    nothing of a 1 kHz topic is serialized or sent over TCP for it. A SourceGate per channel (core/bridge/
//    decimator.h, the periods the clients asked) thins them where they arrive; only what some client takes is
//    serialized and posted to the bridge's I/O thread. As a plain node (`bridge`) the same runs over TCP.
//  - threads: none of the manager's. The data thread (subscriptions, the gate, the ~record service, the
//    diagnostics) runs at ~realtime_priority - 2 like the recorder's writer, because taking messages from roscpp's
//    queues holds locks the 1 kHz publishers take too; it only gates and serializes. The control thread (parameter
//    sets, service calls: they wait for the suite) and the websocket I/O thread run at normal priority.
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
#include <thread>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/Config.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <std_srvs/SetBool.h>

#include "active_yoke/core/bridge/decimator.h"
#include "active_yoke/core/bridge/session_recording.h"
#include "active_yoke/core/bridge/websocket_server.h"

namespace active_yoke {

class BridgeNodelet : public nodelet::Nodelet, public bridge::BridgeHandler {
 public:
  ~BridgeNodelet() override;

  // BridgeHandler (on the bridge's I/O thread: each hands its work to the data or the control thread).
  void onFirstSubscriber(uint32_t channel_id) override;
  void onLastUnsubscribed(uint32_t channel_id) override;
  void onChannelPeriods(uint32_t channel_id, const std::vector<uint64_t>& periods_ns) override;
  void setParameters(bridge::ClientId client, const std::string& origin,
                     const std::vector<bridge::Parameter>& parameters, const std::string& request_id) override;
  void getParameters(bridge::ClientId client, const std::vector<std::string>& names,
                     const std::string& request_id) override;
  void callService(bridge::ClientId client, const std::string& origin, const bridge::Service& service,
                   uint32_t call_id, const std::string& encoding, const std::vector<uint8_t>& payload) override;

 private:
  struct Topic {
    std::string name, type;
    std::function<ros::Subscriber()> subscribe;  // typed, on data_queue_
    ros::Subscriber sub;
    bridge::SourceGate gate;  // the data thread's
  };
  struct Target {  // a dynamic_reconfigure server
    std::string name;
    ros::Subscriber updates;
    dynamic_reconfigure::Config config;  // in force, as last published
    bool known = false;
  };

  void onInit() override;
  void defer(std::function<void()> fn);      // on the control thread
  void onData(std::function<void()> fn);     // on the data thread
  template <class M>
  void addChannel(uint32_t id, const std::string& topic, std::vector<bridge::Channel>& channels);
  void subscribeTopic(uint32_t channel_id);
  void publishSubscribed();  // ~subscribed: every yoke's hw/state subscribed (lockstep_clock's wait_for_subscriber)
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
  ros::CallbackQueue control_queue_, data_queue_;
  std::atomic<bool> running_{false};
  std::thread control_thread_, data_thread_;
  int data_priority_ = 0;
  ros::NodeHandle nh_;       // on data_queue_
  ros::NodeHandle pnh_;      // private, on data_queue_
  std::vector<std::string> yokes_;
  bool subscribed_ = false;
  std::map<uint32_t, Topic> topics_;  // by channel id
  std::mutex targets_mutex_;          // the config callbacks (data thread) against the control thread
  std::map<std::string, Target> targets_;
  ros::Subscriber log_sub_;
  std::mutex log_mutex_;
  std::deque<std::pair<ros::WallTime, rosgraph_msgs::Log>> recent_errors_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
  // ~record (std_srvs/SetBool) starts / stops one recorded session (core/bridge/session_recording.h); ~recording
  // (latched std_msgs/String) says the bag being written, "" when none.
  std::mutex recording_mutex_;  // the service against the reaping timer (both on the data thread today)
  std::unique_ptr<bridge::SessionRecording> recording_;
  ros::ServiceServer record_srv_;
  ros::Publisher recording_pub_;
  ros::WallTimer recording_timer_;
};

}  // namespace active_yoke
