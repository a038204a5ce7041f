// Monitor nodelet of one yoke (namespace <yoke>, nodelet name `monitor`): the core SafetyMonitor fed by
// hw/state and hw/command, a sim-time stale watchdog, latched safety/state, safety/reset, diagnostics.
#pragma once

#include <chrono>

#include <cstdint>
#include <memory>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "active_yoke/MotorCommand.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/SafetyVerdict.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/safety/deadline_judge.h"
#include "active_yoke/core/safety/safety_monitor.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/core/util/message_pool.h"
#include "active_yoke/ros/realtime_queue_thread.h"
#include "active_yoke/core/safety/awake_silence.h"

namespace active_yoke {

// Every callback (subscriptions, timers, service, diagnostics) runs on the monitor's own queue served by one
// thread (SCHED_FIFO one below ~realtime_priority in real time: a monitor delayed by the machine's load is a
// stale verdict, which disables the drive), so the SafetyMonitor is only ever touched by one thread at a time
// and needs no locking.
class MonitorNodelet : public nodelet::Nodelet {
 public:
  MonitorNodelet() = default;
  ~MonitorNodelet() override;

 private:
  void onInit() override;

  void onState(const YokeState::ConstPtr& state);
  void onCommand(const ros::MessageEvent<const MotorCommand>& event);
  void onStaleTimer(double due);  // `due`: the check's due time on now()'s clock [s]
  void onHeartbeat(const ros::TimerEvent&);
  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  // The monitor's clock: sim time in lockstep (/clock), CLOCK_MONOTONIC in real time, so a step of the wall
  // clock (NTP, an operator's `date -s`) neither hides a stale hardware nor trips a live one.
  double now() const;

  void publishState();       // fills state_msg_ from the monitor and publishes it
  void publishVerdict();  // after every judged state and every change of the latch
  void publishIfChanged();   // immediately on trip or re-arm

  YokeConfig yoke_;
  std::unique_ptr<SafetyMonitor> monitor_;
  SafetyVerdict verdict_msg_;  // filled here, published as a copy from verdict_pool_
  // Published as pooled messages, never by reference: roscpp serializes a message published by reference even for
  // subscribers in the same process, and wakes its poll thread through a pipe for each (docs/performance.md).
  // Room for what the hardware, controller and recorder queues may hold.
  MessagePool<SafetyVerdict> verdict_pool_{2100};
  std::uint64_t samples_judged_ = 0;
  std::uint32_t hw_run_ = 0;       // YokeState.run_id of the states judged: a new one is a restarted hardware
  std::uint64_t hw_restarts_ = 0;  // run changes seen (diagnostics)
  double startup_grace_ = 2.0;  // [s] before a never-seen hardware counts as stale
  double start_time_ = 0.0;  // [s] now() at start-up
  bool grace_over_ = false;

  std::unique_ptr<DeadlineJudge> deadline_;
  bool lockstep_ = false;
  double lockstep_stale_wall_ = 0.5;  // [s] wall: lockstep staleness also needs this long awake without a state
  // Lockstep: the wall time this monitor was awake without a state. Ticked by awake_timer_ and each stale check;
  // a tick counts at most 0.1 s, so the monitor's own stop (SIGSTOP, starvation) is not the hardware's
  // silence: after SIGCONT its stale check may run before the states of the stop are read from the socket.
  AwakeSilence awake_silence_{0.1};
  std::uint64_t states_ = 0;
  bool last_state_enabled_ = false;  // the newest state showed the drive enabled
  std::unique_ptr<SenderIdentity> controller_;  // the only controller whose hw/command counts (open = any)
  // Issue 19: while the newest state names the stand-in (YokeState.command_holder), its commands count instead,
  // so the deadline and every limit stay in force during a hand-over (e.g. the identify node of a running suite).
  std::unique_ptr<SenderIdentity> stand_in_;  // ~handover_publisher (allowed() empty: none)
  bool stand_in_holds_ = false;               // the newest state's command_holder
  std::uint64_t not_holder_commands_ = 0;     // the hand-over's other party, refused silently
  std::uint64_t refused_commands_ = 0;

  std::uint64_t verdict_every_ = 1;  // [cycles] an unchanged verdict is published for every this many states
  bool published_tripped_ = false;
  std::int64_t latency_cycles_ = -1;  // the current trip's latency reported by the hardware (-1 unknown)
  SafetyState state_msg_;

  // Declared before what posts to it, so it outlives them.
  ros::CallbackQueue queue_;
  // Real time: hw/command waits here and is taken before each state is judged (a command is only judged missing
  // several states later), so a command does not wake the monitor's thread a second time per cycle.
  ros::CallbackQueue command_queue_;
  RealtimeQueueThread thread_;
  ros::Subscriber state_sub_, command_sub_;
  ros::Publisher safety_pub_, verdict_pub_;
  ros::ServiceServer reset_srv_;
  ros::Timer stale_timer_, heartbeat_timer_;
  ros::SteadyTimer stale_steady_timer_;  // real time: the stale check on CLOCK_MONOTONIC
  ros::SteadyTimer awake_timer_;         // lockstep: awake_silence_'s ticks
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
  // The I2t state on the parameter server (~thermal_state/energy [A^2.s], ~thermal_state/wall_time [s since the
  // epoch]), written once a second, so a reloaded monitor resumes it cooled over the time between (issue 18 item 11).
  ros::WallTimer thermal_timer_;
  bool thermal_restored_ = false;  // from a persisted state; else worst case if the run was judged before
  void persistThermalState();
};

}  // namespace active_yoke
