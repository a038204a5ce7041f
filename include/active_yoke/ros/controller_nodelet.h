// Controller nodelet of one yoke (namespace <yoke>, nodelet name `controller`): the core YokeControlLaw driven
// by hw/state, one hw/command per state, live impedance through dynamic_reconfigure, diagnostics.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "active_yoke/ControllerReconfigureConfig.h"
#include "active_yoke/ControllerState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/core/safety/verdict_heartbeat.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/factories.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/control/control_law.h"
#include "active_yoke/core/control/coupling_torque_input.h"
#include "active_yoke/core/control/impedance_request.h"
#include "active_yoke/core/util/triple_buffer.h"
#include "active_yoke/core/util/message_pool.h"
#include "active_yoke/ros/controller_feel.h"
#include "active_yoke/ros/realtime_queue_thread.h"
#include "active_yoke/ros/telemetry_publisher.h"

namespace active_yoke {

class ControllerNodelet : public nodelet::Nodelet {
 public:
  ControllerNodelet() = default;
  ~ControllerNodelet() override;

  // Hook for the "safe live impedance" feature (robust margin check): an extra veto on every live request that
  // passed the physical and admittance_limits checks. Runs in the reconfigure callback, never in the loop.
  // Empty (no extra check) by default. Thread-safe.
  void setAdditionalImpedanceCheck(AdditionalImpedanceCheck additionalImpedanceCheck);

 private:
  void onInit() override;
  void loadConfiguration();  // throws std::runtime_error with the loader's message

  // Control thread (dedicated callback queue).
  void onState(const YokeState::ConstPtr& state);
  void onCoupling(const ros::MessageEvent<const CouplingTorque>& event);
  void onVerdict(const ros::MessageEvent<const SafetyVerdict>& event);
  void onDeferralTimer(const ros::WallTimerEvent&);
  void process(const YokeState& state, double coupling_torque);

  // Non-real-time side.
  void onReconfigure(ControllerReconfigureConfig& config, uint32_t level);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  // Configuration.
  YokeConfig yoke_;
  std::string configuration_text_;  // what ran, for controller/configuration (latched)
  std::string controller_name_;
  bool wait_for_coupling_ = false;
  bool safe_impedance_check_enabled_ = true;  // ~safe_impedance_check: the hook is a SafeImpedanceCheck
  // ~profile set: the force feel (its FeelRuntime is the control law's force law); null: the linear admittance.
  // Declared before law_, so it outlives the law that points at it.
  std::unique_ptr<ControllerFeel> feel_;
  double feel_Ja_ = -1.0;  // the Ja last handed to the law from the feel (control thread)
  std::unique_ptr<YokeControlLaw> law_;

  // Control-thread state (only ever touched from the control queue's single thread).
  ros::CallbackQueue control_queue_;
  // Real time: coupling/torque and safety/verdict wait here and are taken at each state, so they do not wake the
  // control thread again each cycle (a context switch costs more than the whole law on a virtual machine).
  ros::CallbackQueue side_queue_;
  bool use_side_queue_ = false;
  RealtimeQueueThread control_thread_;  // serves control_queue_ (SCHED_FIFO with ~realtime_priority)
  int realtime_priority_ = 0;
  int cpu_ = -1;  // ~cpu in real time with SCHED_FIFO, else -1 (params::realtimeCpu)
  ros::Subscriber state_sub_, coupling_sub_, safety_sub_;
  ros::Publisher command_pub_, state_pub_, configuration_pub_;
  ros::WallTimer deferral_timer_;
  std::unique_ptr<CouplingTorqueInput> coupling_input_;  // which torque each state uses, and when
  YokeState::ConstPtr pending_;  // the state coupling_input_ holds for its coupling torque (lockstep)
  MotorCommand::ConstPtr last_command_;  // re-sent for a repeated state
  bool tripped_ = false;               // the newest verdict (control thread)
  std::int64_t verdict_cycle_ = -1;    // cycle judged by the newest verdict; -1 none that judged a sample
  std::uint32_t verdict_run_ = 0;      // YokeState.run_id that verdict judged
  std::uint32_t state_run_ = 0;        // YokeState.run_id of the newest state
  std::uint64_t verdict_max_age_ = 20;  // [cycles] safety.verdict_timeout / T
  std::unique_ptr<SenderIdentity> monitor_;  // the only monitor whose verdicts count (open = any)
  std::uint32_t sender_id_ = 0;               // senderId(getName()), stamped on every hw/command
  bool have_state_cycle_ = false;
  std::uint64_t last_state_cycle_ = 0;
  StartResult last_start_ = StartResult::kStarted;
  std::atomic<std::uint64_t> state_gaps_{0}, stale_verdict_cycles_{0}, refused_verdicts_{0};
  std::atomic<std::uint64_t> paused_cycles_{0};  // states naming a stand-in as the commands' holder (issue 19)
  ControllerState state_msg_;  // pre-built, handed to state_telemetry_
  TelemetryPublisher<ControllerState> state_telemetry_;  // controller/state off the control thread (real time)
  MessagePool<MotorCommand> command_pool_{1100};  // hw/command without an allocation per cycle

  // Reconfigure -> loop hand-off (non-blocking for the loop).
  TripleBuffer<ImpedanceSettings> target_box_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ControllerReconfigureConfig>> reconfigure_;
  ImpedanceSettings requested_;  // last accepted values (reconfigure side, under reconfigure_mutex_)
  std::mutex check_mutex_;
  AdditionalImpedanceCheck additional_impedance_check_;

  // Loop -> diagnostics (relaxed atomics: each value is coherent on its own, which is all diagnostics need).
  std::atomic<double> in_force_Ja_{0.0}, in_force_Da_{0.0}, in_force_Ka_{0.0};
  bool compensated_ = false;  // admittance.compensate_yoke in force: every Ja is the felt inertia (set at load)
  std::atomic<std::uint64_t> cycles_{0}, saturations_{0}, rejected_inputs_{0}, coupling_timeouts_{0};
  std::atomic<std::uint64_t> late_couplings_{0}, refused_couplings_{0};
  std::atomic<double> coupling_weight_{1.0};
  std::uint64_t diag_last_late_ = 0, diag_last_refused_couplings_ = 0;  // diagnostics thread
  std::string coupling_publisher_;  // the only node whose coupling/torque is taken ("" = any)
  std::unique_ptr<SenderIdentity> coupling_;  // coupling_publisher_ as a rule: publisher and sender hash
  std::atomic<std::uint64_t> rejected_requests_{0};
  std::atomic<bool> active_{false};
  std::uint64_t diag_last_rejected_ = 0, diag_last_timeouts_ = 0;  // diagnostics thread only
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace active_yoke
