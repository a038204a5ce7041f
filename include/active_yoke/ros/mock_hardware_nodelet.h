// Mock hardware of one yoke (namespace <yoke>, nodelet name `hardware`): the core YokePlantSim behind the
// same topics/services the real CAN node will offer. Contract: docs/interfaces.md.
//
// Threads. Control subscriptions (hw/command, safety/state, /clock) and the lockstep timeout timer run on
// a dedicated callback queue served by one thread (tcpNoDelay, small queues). The plant and the drive
// cycle belong to exactly one thread: the absolute-deadline loop thread in realtime mode, that control
// callback thread in lockstep mode. hw/enable and diagnostics run on the nodelet's normal queue and talk
// to the cycle through atomics only.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/SetBool.h>

#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/config.h"
#include "active_yoke/core/yoke_plant_sim.h"
#include "active_yoke/ros/hardware_guard.h"
#include "active_yoke/ros/mock_hardware_faults.h"

namespace active_yoke {

class MockHardwareNodelet : public nodelet::Nodelet {
 public:
  MockHardwareNodelet() = default;
  ~MockHardwareNodelet() override;

 private:
  void onInit() override;
  void setup();

  // Cycle owner only.
  void publishCurrent(const ros::Time& stamp);  // measures sample k, publishes hw/state k (unless stale fault)
  void stepAndPublish(const ros::Time& stamp);  // applies the command for k, advances to k + 1, publishes
  void updateDriveState();                      // safety trip / enable requests, at the start of a cycle
  void realtimeLoop();

  // Lockstep (control queue thread).
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);
  void tryProcessPending(bool timed_out);
  void onLockstepTimer(const ros::WallTimerEvent&);

  // Control queue.
  void onCommand(const ros::MessageEvent<const MotorCommand>& event);
  void onSafety(const SafetyState::ConstPtr& msg);
  // Normal queue.
  bool onEnable(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  // Configuration.
  std::string yoke_;
  YokeConfig config_;
  bool lockstep_ = false;
  double lockstep_timeout_ = 1.5;  // [s] wall
  int command_delay_ = 1;          // drive pipeline [samples]
  double period_ = 1e-3;           // [s]
  int joint_state_divider_ = 10;
  int realtime_priority_ = 0;

  // Cycle state (cycle owner only).
  std::unique_ptr<YokePlantSim> plant_;
  std::unique_ptr<HardwareGuard> guard_;
  MockFaults faults_;
  std::vector<double> pipeline_;  // commands waiting in the drive, size command_delay (pre-sized)
  std::size_t pipeline_head_ = 0;
  double torque_now_ = 0.0;        // torque acting during the coming period [N.m]
  std::uint8_t drive_state_ = YokeState::DRIVE_DISABLED;
  std::uint32_t cycle_faults_ = 0;  // bits raised by the drive-state logic this cycle
  bool published_current_ = false;  // hw/state of the current plant sample went out
  YokeState::ConstPtr last_state_;

  // Lockstep pending tick (control queue thread).
  bool have_pending_ = false;
  std::uint64_t pending_cycle_ = 0;
  std::chrono::steady_clock::time_point pending_deadline_;
  bool started_ = false;

  // Cross-thread.
  std::atomic<bool> tripped_{false};
  std::atomic<int> enable_request_{-1};  // -1 none, 0 disable, 1 enable
  std::atomic<std::uint8_t> drive_state_shared_{YokeState::DRIVE_DISABLED};
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0}, lockstep_misses_{0}, published_{0};
  std::atomic<double> max_lateness_{0.0};  // [s] since the last diagnostics update
  std::atomic<bool> running_{false};
  std::string wait_for_subscriber_;
  std::thread loop_thread_;

  // ROS.
  ros::CallbackQueue control_queue_;
  std::unique_ptr<ros::AsyncSpinner> control_spinner_;
  ros::Publisher state_pub_, joint_pub_;
  ros::Subscriber command_sub_, safety_sub_, clock_sub_;
  ros::ServiceServer enable_srv_;
  ros::WallTimer lockstep_timer_, diagnostics_timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::uint64_t diag_last_cycles_ = 0;
  std::chrono::steady_clock::time_point diag_last_time_;
};

}  // namespace active_yoke
