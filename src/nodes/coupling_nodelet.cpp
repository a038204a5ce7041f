// Coupling nodelet: see include/active_yoke/ros/coupling_nodelet.h and docs/architecture.md.
//
// Threads: both hw/state subscriptions and the watchdog run on loop_queue_ with one thread, so the law and the
// pairing state are single-threaded. Reconfigure, /coupling/set_priority and diagnostics run on the nodelet's
// queue and reach the loop only through TripleBuffer (requests) and atomics (diagnostics).
// Messages: coupling torques are fresh boost::shared_ptr (zero copy into controller nodelets of the same
// process); /coupling/state is a pre-built member published by const reference.
#include "active_yoke/ros/coupling_nodelet.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <pluginlib/class_list_macros.hpp>

#include "active_yoke/core/control/coupling_torque_input.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/safety/sender_identity.h"
#include "active_yoke/ros/config_params.h"
#include "active_yoke/ros/param_helpers.h"
#include "active_yoke/ros/topic_queues.h"

namespace active_yoke {

namespace {
constexpr double kWatchdogPeriod = 0.005;  // wall [s]
const char* const kYokeNames[2] = {"pilot", "copilot"};

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Range checks here only catch type errors and non-finite values; the law's own checks name the real ranges.
void readDouble(ros::NodeHandle& pnh, const char* name, double& value) {
  value = params::getDouble(pnh, name, value, -1e9, 1e9, "SI, see Coupling.cfg");
}

// ~mode as a name ("spring") or as the Coupling.cfg integer.
CouplingMode readMode(ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam("mode", v)) return CouplingMode::kIndependent;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    if (auto m = couplingModeFromInt(static_cast<int>(v))) return *m;
    throw std::runtime_error("~mode = " + std::to_string(static_cast<int>(v)) +
                             ": must be 0..3 (independent, rigid, spring, priority)");
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string name = static_cast<std::string>(v);
    for (int i = 0; i <= 3; ++i) {
      const CouplingMode m = *couplingModeFromInt(i);
      if (name == couplingModeName(m)) return m;
    }
    throw std::runtime_error("~mode = '" + name + "': must be independent, rigid, spring or priority");
  }
  throw std::runtime_error("~mode: must be a mode name or an integer 0..3");
}

void gainsToConfig(const CouplingGains& g, CouplingConfig& c) {
  c.sync_stiffness = g.sync_stiffness;
  c.sync_damping = g.sync_damping;
  c.Kc = g.Kc;
  c.Dc = g.Dc;
  c.follow_stiffness = g.follow_stiffness;
  c.follow_torque_max = g.follow_torque_max;
  c.dual_input_threshold = g.dual_input_threshold;
}
// One yoke's loop as the pair check models it: its yoke config, its controller's position controller and
// start-up impedance (~Ja/~Da/~Ka of <yoke>/controller, else the yoke config's), all read from the parameter
// server where yoke.launch put them.
YokeLoopSpec yokeLoop(ros::NodeHandle& nh, const char* yoke, PilotEnvelope& envelope) {
  ros::NodeHandle controller_nh(nh, std::string(yoke) + "/controller");
  const YokeConfig config = params::loadYokeConfigParam(controller_nh);
  const ControllerConfig controller = params::loadControllerConfigParam(controller_nh);
  YokeLoopSpec loop = safeImpedanceLoop(config, controller);
  loop.admittance.Ja = params::getDouble(controller_nh, "Ja", loop.admittance.Ja, 1e-6, 1e3, "kg.m^2");
  loop.admittance.Da = params::getDouble(controller_nh, "Da", loop.admittance.Da, 0.0, 1e3, "N.m.s/rad");
  loop.admittance.Ka = params::getDouble(controller_nh, "Ka", loop.admittance.Ka, 0.0, 1e3, "N.m/rad");
  envelope = config.pilot_envelope;
  return loop;
}
}  // namespace

std::optional<std::string> CouplingNodelet::checkPair(CouplingMode mode, const CouplingGains& g) {
  if (!pair_) return std::nullopt;
  return pair_->check(mode, g);  // against both controllers' live impedance (CoupledPairGuard)
}

CouplingNodelet::~CouplingNodelet() {
  loop_thread_.stop();
  state_telemetry_.stop();
  watchdog_.stop();
  diagnostics_timer_.stop();
  event_timer_.stop();
  for (auto& s : state_subs_) s.shutdown();
}

void CouplingNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    const YokeConfig yoke = params::loadYokeConfigParam(pnh);
    CouplingLawConfig cfg;
    cfg.sample_time = yoke.samplePeriod();
    CouplingGains& g = cfg.gains;
    readDouble(pnh, "sync_stiffness", g.sync_stiffness);
    readDouble(pnh, "sync_damping", g.sync_damping);
    readDouble(pnh, "Kc", g.Kc);
    readDouble(pnh, "Dc", g.Dc);
    readDouble(pnh, "follow_stiffness", g.follow_stiffness);
    readDouble(pnh, "follow_torque_max", g.follow_torque_max);
    readDouble(pnh, "dual_input_threshold", g.dual_input_threshold);
    readDouble(pnh, "dual_input_time", cfg.dual_input_time);
    readDouble(pnh, "dual_input_release_ratio", cfg.dual_input_release_ratio);
    readDouble(pnh, "takeover_threshold", cfg.takeover_threshold);
    readDouble(pnh, "takeover_time", cfg.takeover_time);
    readDouble(pnh, "link_recovery_time", cfg.link_recovery_time);
    readDouble(pnh, "engage_time", cfg.engage_time);
    readDouble(pnh, "release_time", cfg.release_time);
    readDouble(pnh, "gain_smoothing_time", cfg.gain_smoothing_time);
    // The coupling torque's own bound: at most the controllers' torque_limit unless set lower (CouplingLaw checks
    // (0, 40] N.m and names the key).
    cfg.torque_max = yoke.torque_limit;
    readDouble(pnh, "torque_max", cfg.torque_max);
    if (auto why = checkCouplingGains(g)) throw std::runtime_error("coupling gains: " + *why);
    law_ = std::make_unique<CouplingLaw>(cfg);  // throws naming the bad field (and the takeover rule)
    requested_.mode = readMode(pnh);
    requested_.gains = g;
    law_->setMode(requested_.mode);

    // The coupled pair's stability (core/robust/coupled_pair_stability.h) for the pilot envelope on both yokes:
    // an unsafe start-up coupling is fatal, an unsafe live one refused. ~pair_stability_check false switches it
    // off (the monitors still trip an unstable loop).
    pair_check_enabled_ = params::getBool(pnh, "pair_stability_check", true);
    lockstep_ = params::getBool(nh, "/active_yoke/lockstep", false);
    if (pair_check_enabled_) {
      CoupledPairSpec spec;
      PilotEnvelope envelope_pilot, envelope_copilot;
      spec.pilot = yokeLoop(nh, "pilot", envelope_pilot);
      spec.copilot = yokeLoop(nh, "copilot", envelope_copilot);
      spec.rate_filter_hz = params::getDouble(pnh, "rate_filter_hz", 100.0, 1e-3, 0.5 * yoke.rate_hz,
                                              "Hz, the hardware's yoke-rate estimate cutoff");
      // The coupling delay the controllers accept: exactly one cycle in lockstep; in real time the latest torque
      // up to kRealtimeMaxAge cycles old, so every delay up to it is checked.
      spec.max_coupling_delay = lockstep_ ? 1 : static_cast<int>(CouplingTorqueInput::kRealtimeMaxAge);
      pair_ = std::make_unique<CoupledPairGuard>(spec, envelope_pilot);
      for (CouplingMode m : {requested_.mode}) {
        if (auto why = checkPair(m, g))
          throw std::runtime_error("unsafe start-up coupling: " + *why +
                                   " (choose a safe gain, or set ~pair_stability_check false to run it anyway under "
                                   "the monitors' protection)");
      }
    }

    stale_timeout_ = params::getDouble(pnh, "stale_timeout", 0.02, 1e-4, 10.0, "s");
    realtime_priority_ = params::getInt(pnh, "realtime_priority", 0, 0, 99, "SCHED_FIFO priority, 0 = off");
    lockstep_timeout_ = params::getDouble(pnh, "lockstep_timeout", 0.5, 1e-3, 10.0, "s, wall clock");
    pairing_ = std::make_unique<StatePairing>(lockstep_, stale_timeout_, lockstep_timeout_);
    const std::string initial_priority = params::getString(pnh, "priority", "");
    if (!initial_priority.empty()) {
      const auto p = parsePriority(initial_priority);
      if (!p) throw std::runtime_error("~priority = '" + initial_priority + "': must be pilot, copilot or none");
      law_->setPriority(*p);
    }
  } catch (const std::exception& e) {
    params::reportFatal(getName(), e);
    throw;
  }
  request_box_.write(requested_);
  mode_in_force_ = static_cast<std::uint8_t>(law_->modeInForce());
  priority_in_force_ = static_cast<std::uint8_t>(law_->priority());

  for (int i : {kPilot, kCopilot}) {
    torque_pubs_[i] = nh.advertise<CouplingTorque>(std::string(kYokeNames[i]) + "/coupling/torque", kCycleTopicQueue);
    answered_[i].sender = senderId(getName());  // the controller's check when both share a manager
  }
  state_pub_ = nh.advertise<CouplingState>("coupling/state", kCycleTopicQueue);
  state_telemetry_.setThreadName("coupling/t");
  state_telemetry_.start(state_pub_, lockstep_, 1024, state_msg_, publisherPriority(realtime_priority_));

  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<CouplingConfig>>(reconfigure_mutex_, pnh);
  {
    CouplingConfig initial;
    {
      boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
      reconfigure_->getConfigDefault(initial);
    }
    initial.mode = static_cast<int>(requested_.mode);
    gainsToConfig(requested_.gains, initial);
    reconfigure_->updateConfig(initial);
  }
  reconfigure_->setCallback([this](CouplingConfig& c, uint32_t level) { onReconfigure(c, level); });
  // The service name is absolute-in-root by design: /coupling/set_priority.
  priority_srv_ = nh.advertiseService("coupling/set_priority", &CouplingNodelet::onSetPriority, this);
  // Each controller's reconfigure server publishes the impedance it accepted: the pair is re-checked on each.
  if (pair_)
    for (int i : {kPilot, kCopilot}) {
      const boost::function<void(const dynamic_reconfigure::ConfigConstPtr&)> cb =
          [this, i](const dynamic_reconfigure::ConfigConstPtr& c) { onImpedance(i, c); };
      impedance_subs_[i] = nh.subscribe<dynamic_reconfigure::Config>(
          std::string(kYokeNames[i]) + "/controller/parameter_updates", 4, cb);
    }

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("pilot/copilot coupling");
  updater_->add("coupling", this, &CouplingNodelet::diagnose);
  diagnostics_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_->force_update(); });
  // The one caller of logEvents() (its counters are not shared with another thread).
  event_timer_ = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) { logEvents(); });

  ros::NodeHandle loop_nh(nh);
  loop_nh.setCallbackQueue(&loop_queue_);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  for (int i : {kPilot, kCopilot}) {
    const boost::function<void(const YokeState::ConstPtr&)> cb = [this, i](const YokeState::ConstPtr& s) {
      onState(i, s);
    };
    state_subs_[i] = loop_nh.subscribe<YokeState>(std::string(kYokeNames[i]) + "/hw/state", 4, cb,
                                                  ros::VoidConstPtr(), hints);
  }
  watchdog_ = loop_nh.createWallTimer(ros::WallDuration(kWatchdogPeriod), &CouplingNodelet::onWatchdog, this);
  // A late coupling torque is held and faded by the controllers: the coupling loop runs above the machine's
  // normal load but below the yokes' own loops.
  const int priority = lockstep_ ? 0 : std::max(0, realtime_priority_ - 1);
  loop_thread_.start(&loop_queue_, priority, [this, priority](const std::string& why) {
    NODELET_WARN("%s: cannot get SCHED_FIFO priority %d / locked memory: %s (running at normal priority)",
                 getName().c_str(), priority, why.c_str());
  }, std::string("coupling"));

  NODELET_INFO_STREAM(getName() << ": mode " << couplingModeName(requested_.mode) << ", "
                                << (lockstep_ ? "lockstep (pairs states by cycle)" : "realtime (latest states)")
                                << ", stale_timeout " << stale_timeout_ << " s, lockstep_timeout "
                                << lockstep_timeout_ << " s (wall)");
}

// ---------------------------------------------------------------- loop thread

void CouplingNodelet::onState(int yoke, const YokeState::ConstPtr& s) {
  CouplingYokeInput input;
  input.theta_y = s->theta_y;
  input.omega_y = s->omega_y;
  input.torque_measured = s->torque_measured;
  // A tripped, disabled or faulted yoke is no partner: the healthy one must not be driven by its limp twin.
  // The law treats it as a lost link (the same fade and alert); diagnostics report it (no logging here).
  // Any fault bit (FAULT_SENSOR included) makes it no partner (core/coupling/coupling_law.h partnerHealthOf).
  PartnerStatus status;
  status.drive_enabled = s->drive_state == YokeState::DRIVE_ENABLED;
  status.drive_fault = s->drive_state == YokeState::DRIVE_FAULT;
  status.fault_bits = s->fault_bits;
  const PartnerHealth health = partnerHealthOf(status);
  partner_health_[yoke] = health;
  partner_health_seen_[yoke].store(static_cast<std::uint8_t>(health), std::memory_order_relaxed);
  act(pairing_->onState(yoke, s->cycle, s->header.stamp.toSec(), input, ros::Time::now().toSec(), steadySeconds()),
      yoke);
}

void CouplingNodelet::onWatchdog(const ros::WallTimerEvent&) {
  act(pairing_->onWatchdog(ros::Time::now().toSec(), steadySeconds()), -1);
}

void CouplingNodelet::act(const StatePairing::Decision& d, int yoke) {
  switch (d.action) {
    case StatePairing::Decision::Action::kNone:
      return;
    case StatePairing::Decision::Action::kResend:
      if (sent_[yoke])
        torque_pubs_[yoke].publish(sent_[yoke]);
      else
        torque_pubs_[yoke].publish(answered_[yoke]);
      return;
    case StatePairing::Decision::Action::kCompute:
      compute(d.fresh);
      return;
  }
}

void CouplingNodelet::compute(const std::array<bool, 2>& fresh) {
  Request r;
  if (request_box_.read(r)) {
    law_->setMode(r.mode);
    law_->setGains(r.gains);  // validated by the reconfigure callback
    pair_alert_ = r.alert;
  }
  PriorityRequest p;
  if (priority_box_.read(p) && p.sequence != applied_priority_sequence_) {
    applied_priority_sequence_ = p.sequence;
    law_->setPriority(p.priority);
  }

  CouplingYokeInput in[2] = {pairing_->slot(kPilot).input, pairing_->slot(kCopilot).input};
  in[kPilot].fresh = fresh[kPilot];
  in[kCopilot].fresh = fresh[kCopilot];
  in[kPilot].health = partner_health_[kPilot];
  in[kCopilot].health = partner_health_[kCopilot];
  const CouplingOutput out = law_->update(in[kPilot], in[kCopilot]);
  if (pairing_->lockstep()) lockstep_timeouts_.store(pairing_->lockstepTimeouts(), std::memory_order_relaxed);

  std::array<StatePairing::Answer, 2> answers;
  const double stamp = pairing_->computed(fresh, steadySeconds(), answers);
  const double torques[2] = {out.torque_pilot, out.torque_copilot};
  for (int i : {kPilot, kCopilot}) {
    if (!answers[i].have) continue;
    CouplingTorque& msg = answered_[i];
    msg.header.stamp.fromSec(answers[i].stamp);
    msg.cycle = answers[i].cycle;
    msg.torque = torques[i];
    msg.mode = static_cast<std::uint8_t>(out.mode);
    const CouplingTorque::Ptr pooled = torque_pools_[i].acquire();
    *pooled = msg;
    sent_[i] = pooled;
    if (answers[i].publish) torque_pubs_[i].publish(pooled);
  }

  state_msg_.header.stamp = stamp > 0.0 ? ros::Time(stamp) : ros::Time::now();
  state_msg_.mode = static_cast<std::uint8_t>(out.mode);
  state_msg_.requested_mode = static_cast<std::uint8_t>(out.requested_mode);
  state_msg_.priority = priorityName(out.priority);
  state_msg_.dual_input = out.dual_input;
  state_msg_.link_healthy = out.link_healthy;
  if (pair_alert_[0] == '\0') {
    state_msg_.alert = out.alert.data();
  } else {  // the pair check's drop first, then the law's own alert (dual input, link lost), if any
    std::snprintf(alert_text_.data(), alert_text_.size(), "%s%s%s", pair_alert_.data(), out.alert[0] ? "; " : "",
                  out.alert.data());
    state_msg_.alert = alert_text_.data();
  }
  state_msg_.torque_pilot = in[kPilot].torque_measured;
  state_msg_.torque_copilot = in[kCopilot].torque_measured;
  state_telemetry_.publish(state_msg_);

  // Events (not per cycle), counted here and logged from the diagnostics thread (no logging in the loop).
  if (was_healthy_ && !out.link_healthy) {
    link_losses_.fetch_add(1, std::memory_order_relaxed);
    alert_box_.write(out.alert);
  }
  if (out.dual_input && !was_dual_) {
    dual_events_.fetch_add(1, std::memory_order_relaxed);
    alert_box_.write(out.alert);
  }
  was_healthy_ = out.link_healthy;
  was_dual_ = out.dual_input;

  updates_.fetch_add(1, std::memory_order_relaxed);
  mode_in_force_.store(static_cast<std::uint8_t>(out.mode), std::memory_order_relaxed);
  priority_in_force_.store(static_cast<std::uint8_t>(out.priority), std::memory_order_relaxed);
  healthy_.store(out.link_healthy, std::memory_order_relaxed);
  dual_.store(out.dual_input, std::memory_order_relaxed);
}

// ---------------------------------------------------------------- non-real-time side

void CouplingNodelet::onImpedance(int yoke, const dynamic_reconfigure::ConfigConstPtr& config) {
  AdmittanceParams a;
  int found = 0;
  for (const auto& d : config->doubles) {
    if (d.name == "Ja") a.Ja = d.value, ++found;
    if (d.name == "Da") a.Da = d.value, ++found;
    if (d.name == "Ka") a.Ka = d.value, ++found;
  }
  if (found != 3) return;  // not a controller's impedance (a group-only update)
  boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
  if (!pair_) return;
  std::optional<std::string> why;
  try {
    why = pair_->onImpedance(yoke, a, requested_.mode, requested_.gains);
  } catch (const std::exception& e) {
    why = std::string("the pair check failed on the live impedance of the ") + kYokeNames[yoke] + " yoke: " +
          e.what() + ": coupling dropped to independent";
  }
  if (!why) return;
  // The coupling yields (core/robust/coupled_pair_guard.h): independent, faded out like a lost link, with the alert.
  requested_.mode = CouplingMode::kIndependent;
  std::snprintf(requested_.alert.data(), requested_.alert.size(), "%s", why->c_str());
  request_box_.write(requested_);
  pair_drops_.fetch_add(1, std::memory_order_relaxed);
  last_refusal_ = *why;
  NODELET_ERROR_STREAM(getName() << ": " << *why);
  CouplingConfig shown;
  reconfigure_->getConfigDefault(shown);
  shown.mode = static_cast<int>(requested_.mode);
  gainsToConfig(requested_.gains, shown);
  reconfigure_->updateConfig(shown);  // rqt shows the mode in force
}

void CouplingNodelet::onReconfigure(CouplingConfig& config, uint32_t /*level*/) {
  // `config` is already clamped to the .cfg bounds, which are wider than anything accepted here.
  Request next = requested_;
  next.alert[0] = '\0';  // the operator's request replaces a drop to independent by the pair check
  bool refused = false;
  std::string why_refused;
  if (auto mode = couplingModeFromInt(config.mode)) {
    next.mode = *mode;
  } else {
    refused = true;
    why_refused = "mode = " + std::to_string(config.mode) + " refused (allowed 0..3), keeping " +
                  couplingModeName(requested_.mode);
    NODELET_ERROR("%s: %s", getName().c_str(), why_refused.c_str());
  }
  CouplingGains g = requested_.gains;
  g.sync_stiffness = config.sync_stiffness;
  g.sync_damping = config.sync_damping;
  g.Kc = config.Kc;
  g.Dc = config.Dc;
  g.follow_stiffness = config.follow_stiffness;
  g.follow_torque_max = config.follow_torque_max;
  g.dual_input_threshold = config.dual_input_threshold;
  auto why = checkCouplingGains(g);
  if (!why) why = checkCouplingRules(g, law_->config().takeover_threshold);
  if (why) {
    refused = true;
    why_refused += (why_refused.empty() ? "" : "; ") + std::string("coupling gains refused, old values kept: ") + *why;
    NODELET_ERROR_STREAM(getName() << ": coupling gains refused, old values kept: " << *why);
  } else {
    next.gains = g;
  }
  // The requested coupling (mode and gains together) against the stability of the pair: refused as a whole.
  if (auto unsafe = checkPair(next.mode, next.gains)) {
    refused = true;
    why_refused += (why_refused.empty() ? "" : "; ") + std::string("coupling refused, old values kept: ") + *unsafe;
    NODELET_ERROR_STREAM(getName() << ": coupling refused, old values kept: " << *unsafe);
    next = requested_;
  }
  if (refused) {
    rejected_requests_.fetch_add(1, std::memory_order_relaxed);
    last_refusal_ = why_refused;  // under reconfigure_mutex_, held by the server around this callback
  }
  requested_ = next;
  config.mode = static_cast<int>(requested_.mode);
  gainsToConfig(requested_.gains, config);  // the server publishes what is really in force
  request_box_.write(requested_);
}

void CouplingNodelet::logEvents() {
  // The loop counts link losses and dual-input onsets and hands over the newest alert; they are logged here.
  const std::uint64_t losses = link_losses_.load(), duals = dual_events_.load();
  CouplingOutput::Alert alert{};
  const bool have_alert = alert_box_.read(alert);
  if (losses != logged_losses_)
    NODELET_WARN("%s: %s -> coupling falls back to independent (%llu link losses)", getName().c_str(),
                 have_alert && alert[0] ? alert.data() : "link lost", static_cast<unsigned long long>(losses));
  else if (duals != logged_duals_)
    NODELET_WARN("%s: DUAL INPUT: %s", getName().c_str(), have_alert ? alert.data() : "");
  logged_losses_ = losses;
  logged_duals_ = duals;
}

bool CouplingNodelet::onSetPriority(SetPriority::Request& req, SetPriority::Response& res) {
  const auto p = parsePriority(req.yoke);
  if (!p) {
    res.success = false;
    res.message = "yoke = '" + req.yoke + "': must be pilot, copilot or none";
    return true;
  }
  PriorityRequest r;
  r.priority = *p;
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    r.sequence = ++priority_sequence_;
    res.message = std::string("priority ") + (*p == Priority::kNone ? "released" : "given to " + req.yoke);
    if (requested_.mode != CouplingMode::kPriority) {
      res.message += " (takes effect in priority mode; requested mode is " +
                     std::string(couplingModeName(requested_.mode)) + ")";
    }
  }
  priority_box_.write(r);
  res.success = true;
  NODELET_INFO_STREAM(getName() << ": " << res.message);
  return true;
}

void CouplingNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const bool healthy = healthy_.load();
  const auto mode = static_cast<CouplingMode>(mode_in_force_.load());
  if (!healthy) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "link lost or not yet up: independent");
  } else if (dual_.load()) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "dual input");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, couplingModeName(mode));
  }
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    status.add("requested mode", couplingModeName(requested_.mode));
    status.add("sync_stiffness requested [N.m/rad]", requested_.gains.sync_stiffness);
    status.add("sync_damping requested [N.m.s/rad]", requested_.gains.sync_damping);
    status.add("Kc [N.m/rad]", requested_.gains.Kc);
    status.add("Dc [N.m.s/rad]", requested_.gains.Dc);
    status.add("follow_stiffness requested [N.m/rad]", requested_.gains.follow_stiffness);
    status.add("follow_torque_max requested [N.m]", requested_.gains.follow_torque_max);
    status.add("last refused request", last_refusal_);
    status.add("couplings dropped to independent by a live impedance", pair_drops_.load());
  }
  status.add("mode in force", couplingModeName(mode));
  status.add("priority", priorityName(static_cast<Priority>(priority_in_force_.load())));
  status.add("link healthy", healthy);
  status.add("dual input", dual_.load());
  status.add("updates", updates_.load());
  status.add("link losses", link_losses_.load());
  status.add("dual-input events", dual_events_.load());
  status.add("lockstep pair timeouts", lockstep_timeouts_.load());
  status.add("refused reconfigure requests", rejected_requests_.load());
  status.add("pair stability check", pair_check_enabled_);
  status.add("pilot yoke", partnerHealthName(static_cast<PartnerHealth>(partner_health_seen_[kPilot].load())));
  status.add("copilot yoke", partnerHealthName(static_cast<PartnerHealth>(partner_health_seen_[kCopilot].load())));
  status.add("release time [s]", law_->config().release_time);
  status.add("gain smoothing time [s]", law_->config().gain_smoothing_time);
  status.add("clock", lockstep_ ? "lockstep" : "realtime");
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::CouplingNodelet, nodelet::Nodelet)
