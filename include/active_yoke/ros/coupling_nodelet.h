// Coupling nodelet (root namespace, nodelet name `coupling`): the core CouplingLaw between /pilot and /copilot.
// Lockstep: computes once both yokes' hw/state of the same cycle k are in and publishes both coupling torques
// with cycle k. Realtime: computes on each state of the driving yoke (pilot, or copilot while the pilot is
// stale) from the latest states; a state older than ~stale_timeout is not fresh (link loss -> independent).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "active_yoke/CouplingConfig.h"
#include "active_yoke/CouplingState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/SetPriority.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/coupling/coupling_law.h"
#include "active_yoke/core/coupling/state_pairing.h"
#include "active_yoke/core/robust/coupled_pair_guard.h"
#include <dynamic_reconfigure/Config.h>
#include "active_yoke/core/util/message_pool.h"
#include "active_yoke/core/util/triple_buffer.h"
#include "active_yoke/ros/realtime_queue_thread.h"
#include "active_yoke/ros/telemetry_publisher.h"

namespace active_yoke {

class CouplingNodelet : public nodelet::Nodelet {
 public:
  CouplingNodelet() = default;
  ~CouplingNodelet() override;

 private:
  static constexpr int kPilot = StatePairing::kPilot, kCopilot = StatePairing::kCopilot;

  // Requests from reconfigure / the service to the loop (trivially copyable for TripleBuffer).
  struct Request {
    CouplingMode mode = CouplingMode::kIndependent;
    CouplingGains gains;
    // Why the coupling was dropped to independent by the pair check (a live impedance change); "" otherwise.
    std::array<char, 512> alert{};
  };
  struct PriorityRequest {
    Priority priority = Priority::kNone;
    std::uint64_t sequence = 0;  // every service call is applied, even when it repeats the last value
  };

  void onInit() override;

  // Loop thread (dedicated queue).
  void onState(int yoke, const YokeState::ConstPtr& state);
  void onWatchdog(const ros::WallTimerEvent&);
  void act(const StatePairing::Decision& decision, int yoke);  // yoke: whose state it was (-1: the watchdog)
  void compute(const std::array<bool, 2>& fresh);

  // Non-real-time side.
  void onReconfigure(CouplingConfig& config, uint32_t level);
  // A controller's live impedance as its reconfigure server publishes it (issue 18): the pair re-checked.
  void onImpedance(int yoke, const dynamic_reconfigure::ConfigConstPtr& config);
  bool onSetPriority(SetPriority::Request& req, SetPriority::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  void logEvents();
  // Why a requested coupling is unsafe for the pair (with the largest safe value); std::nullopt when safe or off.
  std::optional<std::string> checkPair(CouplingMode mode, const CouplingGains& gains);

  std::unique_ptr<CouplingLaw> law_;
  bool lockstep_ = false;
  double stale_timeout_ = 0.02;      // realtime: state older than this is stale [s]
  double lockstep_timeout_ = 0.5;    // lockstep: wall time to wait for the other yoke's state of a cycle [s]

  ros::CallbackQueue loop_queue_;
  RealtimeQueueThread loop_thread_;  // serves loop_queue_ (SCHED_FIFO ~realtime_priority in real time)
  int realtime_priority_ = 0;
  std::array<ros::Subscriber, 2> state_subs_;
  std::array<ros::Publisher, 2> torque_pubs_;
  ros::Publisher state_pub_;
  ros::ServiceServer priority_srv_;
  ros::WallTimer watchdog_;
  std::unique_ptr<StatePairing> pairing_;  // when the law runs and on which states
  bool was_healthy_ = false, was_dual_ = false;
  std::uint64_t applied_priority_sequence_ = 0;
  CouplingState state_msg_;
  TelemetryPublisher<CouplingState> state_telemetry_;  // /coupling/state off the loop thread (real time)
  std::array<CouplingTorque, 2> answered_{};  // last torque computed per yoke (filled here, published as a copy)
  // Published as pooled messages, never by reference (roscpp would serialize each one for the controllers in the
  // same process and wake its poll thread through a pipe); the last one is re-sent for a repeated cycle.
  std::array<MessagePool<CouplingTorque>, 2> torque_pools_{MessagePool<CouplingTorque>(2100),
                                                           MessagePool<CouplingTorque>(2100)};
  std::array<CouplingTorque::ConstPtr, 2> sent_{};

  TripleBuffer<Request> request_box_;
  TripleBuffer<PriorityRequest> priority_box_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<CouplingConfig>> reconfigure_;
  Request requested_;                 // last accepted (reconfigure side)
  std::uint64_t priority_sequence_ = 0;  // service side

  std::atomic<std::uint8_t> mode_in_force_{0}, priority_in_force_{0};
  std::atomic<bool> healthy_{false}, dual_{false};
  std::atomic<std::uint64_t> rejected_requests_{0};
  std::string last_refusal_;  // guarded by reconfigure_mutex_
  std::array<PartnerHealth, 2> partner_health_{{PartnerHealth::kHealthy, PartnerHealth::kHealthy}};  // loop thread
  std::array<std::atomic<std::uint8_t>, 2> partner_health_seen_{};  // for diagnostics
  TripleBuffer<CouplingOutput::Alert> alert_box_;  // the newest event's alert, loop -> diagnostics thread
  std::uint64_t logged_losses_ = 0, logged_duals_ = 0;  // nodelet queue (timers) only
  ros::WallTimer event_timer_;
  std::unique_ptr<CoupledPairGuard> pair_;  // reconfigure side (and start-up) only, under reconfigure_mutex_
  std::array<ros::Subscriber, 2> impedance_subs_;  // <yoke>/controller/parameter_updates
  std::array<char, 512> pair_alert_{};  // loop thread: the pair check's drop to independent, for coupling/state
  std::array<char, 704> alert_text_{};  // loop thread: pair_alert_ and the law's alert together
  std::atomic<std::uint64_t> pair_drops_{0};
  bool pair_check_enabled_ = true;
  std::atomic<std::uint64_t> updates_{0}, link_losses_{0}, dual_events_{0}, lockstep_timeouts_{0};
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace active_yoke
