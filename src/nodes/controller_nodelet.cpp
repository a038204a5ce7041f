// Controller nodelet: see include/active_yoke/ros/controller_nodelet.h and docs/architecture.md.
//
// Threads: hw/state, coupling/torque and safety/state are served by one dedicated thread on control_queue_,
// so all loop state is single-threaded. Reconfigure, diagnostics and timers other than the deferral one run
// on the nodelet's own queue; they talk to the loop only through target_box_ (to it) and atomics (from it).
// Messages: hw/command comes from a pool of preallocated messages (zero copy into the hardware nodelet in the
// same manager, no allocation per cycle); controller/state is handed to a telemetry thread (real time), so its
// serialization and socket writes for a recorder are not on the control thread.
#include "active_yoke/ros/controller_nodelet.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <pluginlib/class_list_macros.hpp>
#include <ros/names.h>
#include <std_msgs/String.h>

#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/ros/topic_queues.h"
#include "active_yoke/ros/sender_param.h"

namespace active_yoke {

namespace {
constexpr double kDeferralCheckPeriod = 0.005;  // wall [s]

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ImpedanceSettings settingsFrom(const ControllerReconfigureConfig& c) {
  return ImpedanceSettings{AdmittanceParams{c.Ja, c.Da, c.Ka}, c.smoothing_time};
}
void writeSettings(const ImpedanceSettings& s, ControllerReconfigureConfig& c) {
  c.Ja = s.impedance.Ja;
  c.Da = s.impedance.Da;
  c.Ka = s.impedance.Ka;
  c.smoothing_time = s.smoothing_time;
}
}  // namespace

ControllerNodelet::~ControllerNodelet() {
  // The control thread must be gone before the members it uses.
  control_thread_.stop();
  if (feel_) feel_->stop();
  state_telemetry_.stop();
  deferral_timer_.stop();
  diagnostics_timer_.stop();
  state_sub_.shutdown();
  coupling_sub_.shutdown();
  safety_sub_.shutdown();
}

void ControllerNodelet::setAdditionalImpedanceCheck(AdditionalImpedanceCheck check) {
  std::lock_guard<std::mutex> lock(check_mutex_);
  additional_impedance_check_ = std::move(check);
}

void ControllerNodelet::loadConfiguration() {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  // ~config_file through the core loader; the launch overrides ~Ja ~Da ~Ka are applied and checked against
  // admittance_limits there (a bad start-up value is fatal).
  params::ConfigSource yoke_source, controller_source;
  yoke_ = params::loadYokeConfigParam(pnh, &yoke_source);
  const ControllerConfig controller = params::loadControllerConfigParam(pnh, &controller_source);
  controller_name_ = controller.name;

  // The same range as yoke.yaml's smoothing_time and a live request's floor: a start-up 0 is refused (issue 18).
  const double smoothing =
      params::getDouble(pnh, "smoothing_time", yoke_.smoothing_time, kMinLiveSmoothingTime, 10.0, "s");
  wait_for_coupling_ = params::getBool(pnh, "wait_for_coupling", false);
  verdict_max_age_ = static_cast<std::uint64_t>(std::llround(yoke_.safety.verdict_timeout * yoke_.rate_hz));
  monitor_ = std::make_unique<SenderIdentity>(
      params::senderIdentityParam(pnh, getNodeHandle().getNamespace(), "monitor_publisher"));
  sender_id_ = senderId(getName());
  realtime_priority_ = params::getInt(pnh, "realtime_priority", 0, 0, 99, "SCHED_FIFO priority, 0 = off");
  cpu_ = params::realtimeCpu(pnh, realtime_priority_, params::lockstepMode(getNodeHandle()));
  const double coupling_timeout = params::getDouble(pnh, "coupling_timeout", 1.0, 1e-3, 10.0, "s, wall clock");
  // A late coupling torque is held and faded over this time, never dropped at once (coupling_torque_input.h).
  const double coupling_fade_time = params::getDouble(pnh, "coupling_fade_time", 0.1, 0.01, 1.0, "s");
  const auto fade_cycles = static_cast<std::uint64_t>(std::max(1LL, std::llround(coupling_fade_time * yoke_.rate_hz)));
  coupling_input_ = std::make_unique<CouplingTorqueInput>(wait_for_coupling_, coupling_timeout, fade_cycles);
  // Who may speak: coupling/torque only from the coupling node. A relative name is resolved in the namespace
  // that holds the yoke's group, where the coupling node runs (/coupling, /<pair>/coupling); "" accepts any.
  coupling_publisher_ = params::getString(pnh, "coupling_publisher", "");
  if (!coupling_publisher_.empty() && coupling_publisher_.front() != '/')
    coupling_publisher_ =
        ros::names::append(ros::names::parentNamespace(getNodeHandle().getNamespace()), coupling_publisher_);
  // By publisher and sender hash (core/safety/sender_identity.h): the coupling nodelet may share this manager.
  coupling_ = std::make_unique<SenderIdentity>(coupling_publisher_, ros::this_node::getName());

  // Safe live impedance (robust/safe_impedance.h): the start-up values are checked like every later request, and
  // an unsafe start-up is fatal. ~safe_impedance_check false switches the check off (e.g. to reproduce Fig. 7
  // on purpose); the monitor still trips an unstable loop.
  safe_impedance_check_enabled_ = params::getBool(pnh, "safe_impedance_check", true);
  std::shared_ptr<const SafeImpedanceCheck> safe;
  if (safe_impedance_check_enabled_) safe = std::make_shared<const SafeImpedanceCheck>(yoke_, controller);
  // Issue 19: with an identified plant loaded, every refusal says which plant it was judged on.
  const std::string plant_note =
      yoke_source.plant_overlay.empty() ? "" : " [judged on the identified plant of " + yoke_source.plant_overlay + "]";
  // ~profile: the force feel (issue 20). Its profile is validated and (with the check on) safety-checked over the
  // whole force law at load (a bad or unsafe one is fatal here); its Ja is the start-up Ja.
  feel_ = ControllerFeel::load(pnh, yoke_, safe);
  AdmittanceParams start = yoke_.admittance;
  if (feel_) start.Ja = feel_->startProfile().inertia;
  if (safe) {
    const std::optional<std::string> why = feel_ ? std::nullopt : safe->check(start);
    if (why) {
      throw std::runtime_error("unsafe start-up impedance: " + *why + plant_note +
                               " (choose a safe Ja, or set ~safe_impedance_check false / safe_impedance:=false to "
                               "run it anyway under the monitor's protection)");
    }
    setAdditionalImpedanceCheck([safe, plant_note](const AdmittanceParams& p) {
      auto why = safe->check(p);
      if (why) *why += plant_note;
      return why;
    });
  }

  ControlLawConfig law_config = makeControlLawConfig(yoke_);
  law_config.smoothing_time = smoothing;
  try {
    law_ = std::make_unique<YokeControlLaw>(makeController(controller, law_config.sample_time), start, law_config);
    if (feel_) law_->setForceLaw(&feel_->runtime().system());
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("controller '") + controller.name + "': " + e.what());
  }
  requested_ = ImpedanceSettings{start, smoothing};
  std::ostringstream doc;
  compensated_ = law_config.compensate_yoke;
  doc << "# start-up impedance (after the launch overrides): Ja = " << start.Ja << " kg.m^2 "
      << (compensated_ ? "(felt: yoke compensation on, the admittance model runs Ja - plant.Jy)"
                       : "(the admittance model's: yoke compensation off, the pilot feels about Ja + plant.Jy)")
      << ", Da = " << start.Da
      << " N.m.s/rad, Ka = " << start.Ka << " N.m/rad, smoothing_time = " << smoothing << " s\n"
      << "# " << (feel_ ? feel_->describe() : std::string("no feel profile: the linear admittance above")) << "\n"
      << "# position controller: " << controller_source.where << "\n"
      << controller_source.yaml_text << "\n";
  configuration_text_ = doc.str();
}

void ControllerNodelet::onInit() {
  try {
    loadConfiguration();
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;  // the node (main) or the launch file (required nodelet) stops the suite
  }

  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  const AdmittanceParams& start = requested_.impedance;
  in_force_Ja_ = start.Ja;
  in_force_Da_ = start.Da;
  in_force_Ka_ = start.Ka;
  target_box_.write(requested_);

  state_msg_.controller = controller_name_;
  state_msg_.Ja = start.Ja;
  state_msg_.Da = start.Da;
  state_msg_.Ka = start.Ka;
  state_msg_.yoke_compensated = law_->config().compensate_yoke;
  state_msg_.Ja_internal = law_->internalInForce().Ja;
  state_msg_.compensation_lead = law_->compensationLead();

  command_pub_ = nh.advertise<MotorCommand>("hw/command", kCycleTopicQueue);
  configuration_pub_ = nh.advertise<std_msgs::String>("controller/configuration", 1, /*latch=*/true);
  {
    std_msgs::String text;
    text.data = configuration_text_;
    configuration_pub_.publish(text);
  }
  state_pub_ = nh.advertise<ControllerState>("controller/state", kCycleTopicQueue);
  // Lockstep: published from the control thread, so a deterministic run records the same order every time.
  state_telemetry_.setThreadName(threadName(getName(), "t_state"));
  state_telemetry_.setCpu(cpu_);
  state_telemetry_.start(state_pub_, params::lockstepMode(nh), 1024, state_msg_, publisherPriority(realtime_priority_));

  // Reconfigure server in the private namespace (/<yoke>/controller), seeded with the values in force so rqt
  // shows the truth; the first callback (from setCallback) then just re-confirms them.
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<ControllerReconfigureConfig>>(reconfigure_mutex_, pnh);
  {
    ControllerReconfigureConfig initial;
    {
      boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
      reconfigure_->getConfigDefault(initial);
    }
    writeSettings(requested_, initial);
    reconfigure_->updateConfig(initial);
  }
  reconfigure_->setCallback([this](ControllerReconfigureConfig& c, uint32_t level) { onReconfigure(c, level); });

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID(nh.getNamespace() + " yoke");
  updater_->add("controller", this, &ControllerNodelet::diagnose);
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
    updater_->force_update();
  });

  // Control path: own queue and thread, no Nagle batching, small queues.
  ros::NodeHandle control_nh(nh);
  control_nh.setCallbackQueue(&control_queue_);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  // Lockstep: every message on the control queue, in arrival order (deterministic); a coupling torque may be what
  // releases a deferred state.
  use_side_queue_ = !params::lockstepMode(nh) && !wait_for_coupling_;
  ros::NodeHandle side_nh(nh);
  side_nh.setCallbackQueue(use_side_queue_ ? &side_queue_ : &control_queue_);
  safety_sub_ = side_nh.subscribe("safety/verdict", kCycleTopicQueue, &ControllerNodelet::onVerdict, this, hints);
  coupling_sub_ = side_nh.subscribe("coupling/torque", 4, &ControllerNodelet::onCoupling, this, hints);
  state_sub_ = control_nh.subscribe("hw/state", 4, &ControllerNodelet::onState, this, hints);
  // The feel's inputs: in lockstep on the control queue (arrival order, deterministic); in real time on the
  // nodelet's own queue (the hand-off to the loop is the FeelRuntime's triple buffers).
  if (feel_) {
    feel_->start(nh, pnh, params::lockstepMode(nh) ? &control_queue_ : nullptr, params::lockstepMode(nh), cpu_,
                 publisherPriority(realtime_priority_), threadName(getName(), "t_feel"));
  }
  if (wait_for_coupling_) {
    deferral_timer_ = control_nh.createWallTimer(ros::WallDuration(kDeferralCheckPeriod),
                                                 &ControllerNodelet::onDeferralTimer, this);
  }
  control_thread_.start(&control_queue_, realtime_priority_, [this](const std::string& why) {
    NODELET_WARN("%s: real-time setup (SCHED_FIFO %d, locked memory, ~cpu) partly refused: %s",
                 getName().c_str(), realtime_priority_, why.c_str());
  }, threadName(getName(), "ctrl"), cpu_);

  NODELET_INFO_STREAM(getName() << ": controller '" << controller_name_ << "' at " << yoke_.rate_hz
                                << " Hz, start-up Ja = " << start.Ja << " kg.m^2, Da = " << start.Da
                                << " N.m.s/rad, Ka = " << start.Ka << " N.m/rad, smoothing_time = "
                                << requested_.smoothing_time << " s, wait_for_coupling = "
                                << (wait_for_coupling_ ? "true" : "false") << ", safe_impedance_check = "
                                << (safe_impedance_check_enabled_ ? "true" : "false")
                                << (feel_ ? ", " + feel_->describe() : std::string()));
  if (!safe_impedance_check_enabled_) {
    NODELET_WARN_STREAM(getName() << ": ~safe_impedance_check is false: impedance requests are NOT checked against "
                                     "the pilot envelope; only the monitor guards against an unstable loop");
  }
}

// ---------------------------------------------------------------- control thread

void ControllerNodelet::onVerdict(const ros::MessageEvent<const SafetyVerdict>& event) {
  if (!monitor_->accepts(event.getPublisherName(), event.getConstMessage()->sender)) {
    refused_verdicts_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const SafetyVerdict& v = *event.getConstMessage();
  tripped_ = v.tripped;
  // The hardware's rule (core/safety/verdict_heartbeat.h): only a verdict on a state of the run this controller
  // sees counts, for a cycle at most the heartbeat window ahead of the newest state here (the monitor may have
  // judged states still queued for this controller); a verdict on a new run starts the count again.
  if (!have_state_cycle_ || v.samples_judged == 0) return;
  if (takeVerdict(v.samples_judged, v.run_id, v.cycle, state_run_, last_state_cycle_ + verdict_max_age_) !=
      VerdictTake::kHeartbeat)
    return;
  if (v.run_id != verdict_run_ || static_cast<std::int64_t>(v.cycle) > verdict_cycle_) {
    verdict_run_ = v.run_id;
    verdict_cycle_ = static_cast<std::int64_t>(v.cycle);
  }
}

void ControllerNodelet::onCoupling(const ros::MessageEvent<const CouplingTorque>& event) {
  if (!coupling_->accepts(event.getPublisherName(), event.getConstMessage()->sender)) {
    refused_couplings_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const CouplingTorque& msg = *event.getConstMessage();
  if (!std::isfinite(msg.torque)) {  // a non-finite torque is no torque: the held one fades
    refused_couplings_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  double answer = 0.0;
  if (coupling_input_->onTorque(msg.cycle, msg.torque, answer)) {
    YokeState::ConstPtr state;
    state.swap(pending_);
    process(*state, answer);
  }
}

void ControllerNodelet::onState(const YokeState::ConstPtr& state) {
  using Action = CouplingTorqueInput::StateDecision::Action;
  if (use_side_queue_) side_queue_.callAvailable();  // the verdicts and coupling torques since the last state
  const CouplingTorqueInput::StateDecision d = coupling_input_->onState(state->cycle, steadySeconds());
  if (d.answer_pending_uncoupled) {
    YokeState::ConstPtr old;
    old.swap(pending_);
    coupling_timeouts_.store(coupling_input_->timeouts(), std::memory_order_relaxed);
    process(*old, d.pending_torque);
  }
  switch (d.action) {
    case Action::kResend:
      if (last_command_) command_pub_.publish(last_command_);
      return;
    case Action::kDefer:
      pending_ = state;
      return;
    case Action::kAnswer:
      process(*state, d.torque);
      return;
  }
}

void ControllerNodelet::onDeferralTimer(const ros::WallTimerEvent&) {
  const double now = steadySeconds();
  double answer = 0.0;
  if (!coupling_input_->onTimer(now, answer)) return;
  YokeState::ConstPtr state;
  state.swap(pending_);
  coupling_timeouts_.store(coupling_input_->timeouts(), std::memory_order_relaxed);
  process(*state, answer);  // the held torque, fading (reported in diagnostics, not logged from the loop)
}

void ControllerNodelet::process(const YokeState& s, double coupling_torque) {
  ImpedanceSettings target;
  if (target_box_.read(target)) {
    // Already validated by the reconfigure callback; the law re-checks physicality itself.
    law_->setTarget(target.impedance);
    law_->setSmoothingTime(target.smoothing_time);
  }

  if (feel_) {
    // The feel before the law's step (the step evaluates it): the newest inputs, a requested profile, the blend;
    // the law follows the blended Ja (it smooths it further with smoothing_time).
    FeelRuntime& feel = feel_->runtime();
    feel.update(s.header.stamp.toSec(), law_->admittance().theta(),
                law_->active() ? s.torque_measured - law_->tare() : 0.0);
    const double ja = feel.inertia();
    if (ja != feel_Ja_) {
      AdmittanceParams t = law_->target();
      t.Ja = ja;
      if (law_->setTarget(t)) feel_Ja_ = ja;
    }
  }

  // A dropped state is a cycle the law never saw: counted (diagnostics).
  if (have_state_cycle_ && s.cycle > last_state_cycle_ + 1) state_gaps_.fetch_add(1, std::memory_order_relaxed);
  have_state_cycle_ = true;
  last_state_cycle_ = s.cycle;
  state_run_ = s.run_id;
  // Issue 19: while a stand-in (the identify node of a running suite) holds the drive's commands, pause: the law
  // stopped (no wind-up; it starts again from the measured position when the drive is enabled for it) and no
  // command (the hardware and the monitor take the stand-in's).
  if (s.command_holder != YokeState::COMMANDS_OWNER) {
    if (law_->active()) law_->stop();
    last_command_.reset();
    active_.store(false, std::memory_order_relaxed);
    paused_cycles_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // The hardware's rule, applied here too: no command without a fresh verdict of the monitor on this run.
  const bool verdict_fresh = verdict_run_ == s.run_id && verdictFresh(verdict_cycle_, s.cycle, verdict_max_age_);
  if (!verdict_fresh) stale_verdict_cycles_.fetch_add(1, std::memory_order_relaxed);
  const bool enabled = s.drive_state == YokeState::DRIVE_ENABLED && !tripped_ && verdict_fresh &&
                       (s.fault_bits & (YokeState::FAULT_SAFETY_TRIP | YokeState::FAULT_VERDICT_STALE)) == 0;
  if (enabled && !law_->active()) {
    // Stays inactive on non-finite data or a held yoke: retried with the next state.
    last_start_ = law_->start(s.theta_y, s.theta_m, s.torque_measured);
  } else if (!enabled && law_->active()) {
    law_->stop();
  }

  ControlLawInput in;
  in.theta_y = s.theta_y;
  in.theta_m = s.theta_m;
  in.torque_measured = s.torque_measured;
  in.external_torque = coupling_torque;
  const ControlLawOutput out = law_->step(in);

  const MotorCommand::Ptr cmd = command_pool_.acquire();
  cmd->header.stamp = s.header.stamp;
  cmd->cycle = s.cycle;
  cmd->torque = out.active ? out.torque_command : 0.0;
  cmd->sender = sender_id_;
  command_pub_.publish(cmd);
  last_command_ = cmd;

  const AdmittanceParams& p = law_->inForce();
  state_msg_.header.stamp = s.header.stamp;
  state_msg_.cycle = s.cycle;
  state_msg_.enabled = out.active;
  state_msg_.fade = out.fade;
  state_msg_.theta_ref = out.theta_ref;
  state_msg_.omega_ref = out.omega_ref;
  state_msg_.tracking_error = out.tracking_error;
  state_msg_.torque_command = cmd->torque;
  state_msg_.saturated = out.saturated;
  state_msg_.torque_input = out.torque_input;
  state_msg_.external_torque = out.active ? coupling_torque : 0.0;
  state_msg_.Ja = p.Ja;
  state_msg_.Da = p.Da;
  state_msg_.Ka = p.Ka;
  state_msg_.Ja_internal = law_->internalInForce().Ja;
  state_telemetry_.publish(state_msg_);
  if (feel_) feel_->publishState(s.header.stamp, s.cycle);

  cycles_.fetch_add(1, std::memory_order_relaxed);
  late_couplings_.store(coupling_input_->lateAnswers(), std::memory_order_relaxed);
  coupling_weight_.store(coupling_input_->weight(), std::memory_order_relaxed);
  if (out.saturated) saturations_.fetch_add(1, std::memory_order_relaxed);
  if (out.input_rejected) rejected_inputs_.fetch_add(1, std::memory_order_relaxed);
  in_force_Ja_.store(p.Ja, std::memory_order_relaxed);
  in_force_Da_.store(p.Da, std::memory_order_relaxed);
  in_force_Ka_.store(p.Ka, std::memory_order_relaxed);
  active_.store(out.active, std::memory_order_relaxed);
}

// ---------------------------------------------------------------- non-real-time side

void ControllerNodelet::onReconfigure(ControllerReconfigureConfig& config, uint32_t /*level*/) {
  // Called with reconfigure_mutex_ held; `config` was already clamped to the .cfg bounds (+-1000), which are
  // wider than admittance_limits, so a clamped value is refused here rather than silently accepted.
  if (feel_) {
    // With a feel profile, Ja is the profile's and its force law replaces Da, Ka: a change is a profile switch.
    const ImpedanceSettings asked = settingsFrom(config);
    if (asked.impedance.Ja != requested_.impedance.Ja || asked.impedance.Da != requested_.impedance.Da ||
        asked.impedance.Ka != requested_.impedance.Ka || asked.smoothing_time != requested_.smoothing_time) {
      rejected_requests_.fetch_add(1, std::memory_order_relaxed);
      NODELET_ERROR_STREAM(getName() << ": reconfigure request refused, old values kept: a feel profile is in "
                                        "force (~profile): Ja is the profile's and its force law replaces Da, Ka; "
                                        "switch profiles with controller/set_feel_profile");
    }
    writeSettings(requested_, config);
    return;
  }
  AdditionalImpedanceCheck check;
  {
    std::lock_guard<std::mutex> lock(check_mutex_);
    check = additional_impedance_check_;
  }
  const ImpedanceDecision d =
      decideImpedanceRequest(requested_, settingsFrom(config), yoke_.admittance_limits, check);
  if (!d.accepted()) {
    rejected_requests_.fetch_add(1, std::memory_order_relaxed);
    NODELET_ERROR_STREAM(getName() << ": reconfigure request refused, old values kept: " << d.message);
  }
  const bool changed = d.values.impedance.Ja != requested_.impedance.Ja ||
                       d.values.impedance.Da != requested_.impedance.Da ||
                       d.values.impedance.Ka != requested_.impedance.Ka ||
                       d.values.smoothing_time != requested_.smoothing_time;
  requested_ = d.values;
  writeSettings(requested_, config);  // the server publishes (and rqt shows) what is really requested
  if (changed) {
    target_box_.write(requested_);
    NODELET_INFO_STREAM(getName() << ": impedance target Ja = " << requested_.impedance.Ja
                                  << (compensated_ ? " kg.m^2 (felt), Da = " : " kg.m^2 (admittance model's), Da = ")
                                  << requested_.impedance.Da << " N.m.s/rad, Ka = "
                                  << requested_.impedance.Ka << " N.m/rad, smoothing_time = "
                                  << requested_.smoothing_time << " s");
  }
}

void ControllerNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  // Warn when something went wrong since the previous report (counters only ever grow).
  const std::uint64_t rejected = rejected_inputs_.load(), timeouts = coupling_timeouts_.load();
  const std::uint64_t late = late_couplings_.load(), refused_couplings = refused_couplings_.load();
  const bool active = active_.load();
  if (rejected != diag_last_rejected_ || timeouts != diag_last_timeouts_ || late != diag_last_late_ ||
      refused_couplings != diag_last_refused_couplings_) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   rejected != diag_last_rejected_ ? "non-finite measurements rejected"
                   : late != diag_last_late_      ? "late coupling torques held and faded"
                   : timeouts != diag_last_timeouts_ ? "coupling torque timeouts"
                                                     : "coupling torques refused (not the coupling node)");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, active ? "active" : "holding (drive disabled or tripped)");
  }
  diag_last_rejected_ = rejected;
  diag_last_timeouts_ = timeouts;
  diag_last_late_ = late;
  diag_last_refused_couplings_ = refused_couplings;
  status.add("controller", controller_name_);
  status.add("active", active);
  status.add(compensated_ ? "Ja in force, felt (yoke compensated) [kg.m^2]"
                         : "Ja in force, admittance model's (no yoke compensation) [kg.m^2]",
             in_force_Ja_.load());
  status.add("Da in force [N.m.s/rad]", in_force_Da_.load());
  status.add("Ka in force [N.m/rad]", in_force_Ka_.load());
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    status.add(compensated_ ? "Ja requested, felt [kg.m^2]" : "Ja requested, admittance model's [kg.m^2]",
               requested_.impedance.Ja);
    status.add("Da requested [N.m.s/rad]", requested_.impedance.Da);
    status.add("Ka requested [N.m/rad]", requested_.impedance.Ka);
    status.add("smoothing_time [s]", requested_.smoothing_time);
  }
  status.add("cycles", cycles_.load());
  status.add("saturated cycles", saturations_.load());
  status.add("rejected inputs (non-finite)", rejected);
  status.add("coupling timeouts", timeouts);
  status.add("late coupling torques (held, faded)", late);
  status.add("coupling torque weight in force [-]", coupling_weight_.load());
  status.add("refused coupling torques (not the coupling node, non-finite)", refused_couplings);
  status.add("coupling publisher", coupling_publisher_.empty() ? std::string("any") : coupling_publisher_);
  status.add("refused reconfigure requests", rejected_requests_.load());
  status.add("safe impedance check", safe_impedance_check_enabled_);
  status.add("last start", startResultText(last_start_));
  status.add("gaps in the received states", state_gaps_.load());
  status.add("cycles paused (a stand-in held the commands)", paused_cycles_.load());
  status.add("cycles without a fresh monitor verdict", stale_verdict_cycles_.load());
  status.add("refused verdicts (not the monitor)", refused_verdicts_.load());
  if (feel_) feel_->diagnose(status);
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::ControllerNodelet, nodelet::Nodelet)
