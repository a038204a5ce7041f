// The hardware node of one yoke (namespace <yoke>, node name `hardware`), the same over every backend
// (~backend: `sim`, the simulated plant; `can`, the CiA 402 drive on CAN). Contract: docs/interfaces.md.
//
// What is shared by every backend lives here and in the core (core/hardware/): the drive state (DriveSupervisor),
// the command guard (authorized publisher, NaN rejection, watchdog, hard clamp), the yoke-rate estimate, hw/state
// assembly, /joint_states decimation, the recorder gate and diagnostics. A backend only measures and actuates.
//
// Where the tick comes from: the node's own absolute-deadline loop (real time; clock_nanosleep on CLOCK_MONOTONIC),
// or /clock (lockstep). Threads: control subscriptions (hw/command, safety/verdict, /clock) and the lockstep timeout
// timer run on a dedicated callback queue, served in real time by the loop thread at each deadline, in lockstep
// by one thread of its own. The backend and the cycle belong to exactly one
// thread: the deadline loop in real time, that control thread in lockstep. hw/enable and diagnostics run on the
// nodelet's normal queue and talk to the cycle through atomics only.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "active_yoke/CommandSource.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/can_hardware/can_drive_backend.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/hardware/command_authorization.h"
#include "active_yoke/core/hardware/drive_supervisor.h"
#include "active_yoke/core/safety/trip_latch.h"
#include "active_yoke/core/safety/verdict_heartbeat.h"
#include "active_yoke/core/hardware/hardware_backend.h"
#include "active_yoke/core/hardware/latency_histogram.h"
#include "active_yoke/core/hardware/loop_stall_injection.h"
#include "active_yoke/core/hardware/rate_estimator.h"
#include "active_yoke/core/safety/sender_identity.h"
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/JointState.h>

#include "active_yoke/ros/hardware_guard.h"
#include "active_yoke/core/util/message_pool.h"
#include "active_yoke/core/util/realtime_priority.h"
#include "active_yoke/ros/realtime_queue_thread.h"
#include "active_yoke/ros/telemetry_publisher.h"

namespace active_yoke {

class HardwareNodelet : public nodelet::Nodelet {
 public:
  HardwareNodelet() = default;
  ~HardwareNodelet() override;

 private:
  void onInit() override;
  void setup();
  std::unique_ptr<HardwareBackend> makeBackend(const std::string& kind);

  // Cycle owner only.
  void publishCurrent(const ros::Time& stamp);  // measures sample k, publishes hw/state k (unless suppressed)
  void stepAndPublish(const ros::Time& stamp);  // applies the command for k, advances to k + 1, publishes
  DriveDecision decideDrive();                  // safety verdict / enable requests, at the start of a cycle
  void realtimeLoop();

  // Lockstep (control queue thread).
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);
  void tryProcessPending(bool timed_out);
  void onLockstepTimer(const ros::WallTimerEvent&);
  // Diagnostics timer: warns about refused or non-finite commands and refused verdicts counted since the last call.
  void warnRefusedInputs();

  // Control queue.
  void onCommand(const ros::MessageEvent<const MotorCommand>& event);
  void onVerdict(const ros::MessageEvent<const SafetyVerdict>& event);
  // Normal queue.
  bool onEnable(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  // Issue 19: hw/command_source, the hand-over of the drive's commands to the stand-in and back
  // (core/hardware/command_authorization.h), and the owner's reclaim after a silent stand-in (onHandoverTimer).
  bool onCommandSource(ros::ServiceEvent<CommandSource::Request, CommandSource::Response>& event);
  void onHandoverTimer(const ros::WallTimerEvent&);
  DriveView driveView() const;  // for a hand-over decision; handover_mutex_ held (no enable request can come)
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseCan(diagnostic_updater::DiagnosticStatusWrapper& status);

  // Configuration.
  std::string yoke_;
  std::string backend_kind_;
  YokeConfig config_;
  YokeConfig physical_config_;  // config_ without a plant overlay: what the sim backend simulates (issue 19)
  bool lockstep_ = false;
  double lockstep_timeout_ = 1.5;  // [s] wall
  double period_ = 1e-3;           // [s]
  int joint_state_divider_ = 10;
  int realtime_priority_ = 0;
  int cpu_ = -1;  // ~cpu in real time with SCHED_FIFO, else -1 (params::realtimeCpu)
  int cpu_dma_latency_ = 0;  // ~cpu_dma_latency [us], -1 = the system's setting
  CpuLatencyRequest cpu_latency_;  // held while the real-time loop runs

  // Cycle state (cycle owner only).
  std::unique_ptr<HardwareBackend> backend_;
  CanDriveBackend* can_backend_ = nullptr;  // backend_ when it is the CAN one (diagnostics)
  class SimulatedDrive* sim_backend_ = nullptr;  // backend_ when it is the simulated one (hw/sim/fixture)
  std::atomic<int> fixture_request_{-1};         // hw/sim/fixture: -1 none, 0 remove, 1 mount (issue 19)
  std::string can_fault_logged_;          // the last CAN fault cause written to the log (diagnostics thread)
  std::unique_ptr<HardwareGuard> guard_;
  std::unique_ptr<YokeRateEstimator> rate_;
  DriveSupervisor supervisor_;
  DriveDecision drive_;
  std::uint64_t cycle_ = 0;         // the sample the node is at
  bool published_current_ = false;  // hw/state of the current sample went out
  YokeState::ConstPtr last_state_;

  // Lockstep pending tick (control queue thread).
  bool have_pending_ = false;
  std::uint64_t pending_cycle_ = 0;
  std::chrono::steady_clock::time_point pending_deadline_;
  bool started_ = false;

  // Cross-thread.
  std::atomic<bool> tripped_{false};     // the newest verdict
  std::atomic<std::int64_t> verdict_cycle_{-1};  // cycle judged by the newest verdict (-1: none that judged a sample)
  std::atomic<std::uint64_t> verdict_trip_cycle_{0}, refused_verdicts_{0};
  std::atomic<std::uint64_t> held_enable_refusals_{0};
  std::atomic<std::uint64_t> unusable_verdicts_{0};  // the monitor's, but on another run or a cycle not produced
  std::uint32_t run_id_ = 0;  // YokeState.run_id of this start (core/safety/verdict_heartbeat.h)
  TripLatch trip_latch_;      // control queue thread: a trip kept until a verdict shows a reset  // enables (the start-up one included) refused: yoke held
  std::uint64_t verdict_max_age_ = 20;   // [cycles] safety.verdict_timeout / T
  std::unique_ptr<SenderIdentity> monitor_;  // the only monitor whose safety/verdict counts (open = any, warned)
  bool trip_applied_ = false;            // cycle owner: the trip was already applied (latency measured once)
  std::atomic<std::int64_t> last_trip_latency_{-1};  // [cycles] from the violating sample to zero torque
  std::atomic<bool> trip_seen_{false};   // a trip was read since the last cycle (latched: a trip and a reset both
                                         // read within one cycle still disable the drive)
  std::atomic<int> enable_request_{-1};  // EnableRequest
  // Issue 19: who holds the drive's commands (YokeState.command_holder; written under handover_mutex_, read by the
  // cycle at each publication), the rule that changes it, and the state of decideDrive for a hand-over decision.
  std::atomic<std::uint8_t> holder_{0};
  std::unique_ptr<CommandAuthorization> authorization_;  // handover_mutex_
  std::mutex handover_mutex_;  // hw/enable, hw/command_source and the reclaim timer (never the cycle)
  std::atomic<bool> deciding_{false};             // decideDrive between taking a request and publishing the state
  std::atomic<bool> auto_enable_pending_{false};  // the start-up enable not yet taken
  double handover_timeout_ = 1.0;                 // [s] wall: a silent stand-in's commands go back to the owner
  std::int64_t handover_ns_ = 0;                  // steady [ns] of the last hand-over (handover_mutex_)
  std::atomic<std::uint64_t> reclaims_{0};
  std::atomic<std::uint8_t> drive_state_shared_{0};
  std::atomic<bool> drive_fault_shared_{false};
  std::atomic<double> torque_measured_shared_{0.0};
  std::atomic<std::uint64_t> last_cycle_shared_{0};  // C_mes of the newest sample [N.m], for hw/enable  // the backend reports a drive fault in the newest sample
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0}, lockstep_misses_{0}, published_{0};
  std::atomic<double> max_lateness_{0.0};  // [s] since the last diagnostics update

  // Real-time figures of the loop (issue 11), measured here so the probe adds no hop of its own: the latency from
  // each state's sample instant to its command's arrival, the loop's wake-up lateness, commands that came after
  // the next cycle had started, and cycles that had to apply an older command (later than command_delay).
  void writeLatencyReport() const;
  static constexpr std::size_t kSampleRing = 1024;
  std::array<std::atomic<std::int64_t>, kSampleRing> sample_ns_{};  // wall clock [ns] of state k's publication
  LatencyHistogram command_latency_, wake_lateness_;
  std::atomic<std::uint64_t> late_commands_{0}, late_applied_{0}, sampled_cycle_{0};
  // When the worst latency and wake-up happened (start-up, shutdown or mid-run tell different stories).
  std::atomic<std::int64_t> latency_max_ns_{0}, wake_max_ns_{0};
  std::atomic<std::uint64_t> latency_max_cycle_{0}, wake_max_cycle_{0};
  std::string latency_report_;  // ~latency_report: JSON written here at shutdown ("" = none)
  std::atomic<bool> running_{false};
  std::string wait_for_subscriber_;
  std::thread loop_thread_;

  // ROS.
  ros::CallbackQueue control_queue_;
  RealtimeQueueThread control_thread_;  // lockstep: serves control_queue_ (real time: the loop thread does)
  ros::Publisher state_pub_, joint_pub_, wrench_pub_, configuration_pub_;
  // hw/state from a pool (no allocation per cycle; the monitor's queue may hold a second of states);
  // /joint_states and hw/wrench (for robot_state_publisher and RViz) from a normal-priority thread.
  MessagePool<YokeState> state_pool_{1100};
  TelemetryPublisher<sensor_msgs::JointState> joint_telemetry_;
  TelemetryPublisher<geometry_msgs::WrenchStamped> wrench_telemetry_;
  sensor_msgs::JointState joint_msg_;
  geometry_msgs::WrenchStamped wrench_msg_;
  ros::Subscriber command_sub_, verdict_sub_, clock_sub_;
  ros::ServiceServer enable_srv_, command_source_srv_;
  ros::WallTimer handover_timer_;
  ros::ServiceServer fixture_srv_;  // sim backend only: the identification fixture (issue 19)
  // ~fault_injection only (issue 18 item 1, test-only, refused on a real CAN interface): hw/fault/stall_loop
  // stops the cycle owner for ~loop_stall_duration inside its cycle (core/hardware/loop_stall_injection.h).
  bool fault_injection_ = false;
  std::unique_ptr<LoopStallInjector> loop_stall_;
  ros::ServiceServer stall_srv_;
  ros::WallTimer lockstep_timer_, diagnostics_timer_;
  std::uint64_t warned_unauthorized_ = 0, warned_nonfinite_ = 0, warned_verdicts_ = 0, warned_held_ = 0;  // diagnostics timer only
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::uint64_t diag_last_cycles_ = 0;
  std::chrono::steady_clock::time_point diag_last_time_;
};

}  // namespace active_yoke
