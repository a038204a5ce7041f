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
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <pluginlib/class_list_macros.hpp>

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
  c.Kc = g.Kc;
  c.Dc = g.Dc;
  c.follow_stiffness = g.follow_stiffness;
  c.follow_torque_max = g.follow_torque_max;
  c.dual_input_threshold = g.dual_input_threshold;
}
}  // namespace

CouplingNodelet::~CouplingNodelet() {
  if (loop_spinner_) loop_spinner_->stop();
  watchdog_.stop();
  diagnostics_timer_.stop();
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
    if (auto why = checkCouplingGains(g)) throw std::runtime_error("coupling gains: " + *why);
    law_ = std::make_unique<CouplingLaw>(cfg);  // throws naming the bad field
    requested_.mode = readMode(pnh);
    requested_.gains = g;
    law_->setMode(requested_.mode);

    stale_timeout_ = params::getDouble(pnh, "stale_timeout", 0.02, 1e-4, 10.0, "s");
    lockstep_timeout_ = params::getDouble(pnh, "lockstep_timeout", 0.5, 1e-3, 10.0, "s, wall clock");
    lockstep_ = params::getBool(nh, "/active_yoke/lockstep", false);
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
  }
  state_pub_ = nh.advertise<CouplingState>("coupling/state", kCycleTopicQueue);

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

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("pilot/copilot coupling");
  updater_->add("coupling", this, &CouplingNodelet::diagnose);
  diagnostics_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_->force_update(); });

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
  loop_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &loop_queue_);
  loop_spinner_->start();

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
  const bool healthy = s->drive_state == YokeState::DRIVE_ENABLED &&
                       (s->fault_bits & (YokeState::FAULT_SAFETY_TRIP | YokeState::FAULT_VERDICT_STALE |
                                         YokeState::FAULT_DRIVE)) == 0;
  if (partner_ok_[yoke] && !healthy)
    NODELET_WARN("%s: the %s yoke is %s: coupling falls back to independent", getName().c_str(), kYokeNames[yoke],
                 s->drive_state == YokeState::DRIVE_FAULT ? "faulted" : (s->fault_bits & YokeState::FAULT_SAFETY_TRIP) ? "tripped" : "disabled");
  partner_ok_[yoke] = healthy;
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
  }
  PriorityRequest p;
  if (priority_box_.read(p) && p.sequence != applied_priority_sequence_) {
    applied_priority_sequence_ = p.sequence;
    law_->setPriority(p.priority);
  }

  CouplingYokeInput in[2] = {pairing_->slot(kPilot).input, pairing_->slot(kCopilot).input};
  in[kPilot].fresh = fresh[kPilot] && partner_ok_[kPilot];
  in[kCopilot].fresh = fresh[kCopilot] && partner_ok_[kCopilot];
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
    if (answers[i].publish) torque_pubs_[i].publish(msg);
  }

  state_msg_.header.stamp = stamp > 0.0 ? ros::Time(stamp) : ros::Time::now();
  state_msg_.mode = static_cast<std::uint8_t>(out.mode);
  state_msg_.requested_mode = static_cast<std::uint8_t>(out.requested_mode);
  state_msg_.priority = priorityName(out.priority);
  state_msg_.dual_input = out.dual_input;
  state_msg_.link_healthy = out.link_healthy;
  state_msg_.alert = out.alert.data();
  state_msg_.torque_pilot = in[kPilot].torque_measured;
  state_msg_.torque_copilot = in[kCopilot].torque_measured;
  state_pub_.publish(state_msg_);

  // Events (not per cycle): link loss once per loss, dual input once per onset.
  if (was_healthy_ && !out.link_healthy) {
    link_losses_.fetch_add(1, std::memory_order_relaxed);
    NODELET_WARN("%s: %s -> coupling falls back to independent", getName().c_str(),
                 out.alert[0] ? out.alert.data() : "link lost");
  } else if (!was_healthy_ && out.link_healthy && link_losses_.load(std::memory_order_relaxed) > 0) {
    NODELET_INFO("%s: link restored, requested mode %s returns", getName().c_str(),
                 couplingModeName(out.requested_mode));
  }
  if (out.dual_input && !was_dual_) {
    dual_events_.fetch_add(1, std::memory_order_relaxed);
    NODELET_WARN("%s: DUAL INPUT: pilot %.2f N.m and copilot %.2f N.m push against each other",
                 getName().c_str(), in[kPilot].torque_measured, in[kCopilot].torque_measured);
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

void CouplingNodelet::onReconfigure(CouplingConfig& config, uint32_t /*level*/) {
  // `config` is already clamped to the .cfg bounds, which are wider than anything accepted here.
  Request next = requested_;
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
  g.Kc = config.Kc;
  g.Dc = config.Dc;
  g.follow_stiffness = config.follow_stiffness;
  g.follow_torque_max = config.follow_torque_max;
  g.dual_input_threshold = config.dual_input_threshold;
  if (auto why = checkCouplingGains(g)) {
    refused = true;
    why_refused += (why_refused.empty() ? "" : "; ") + std::string("coupling gains refused, old values kept: ") + *why;
    NODELET_ERROR_STREAM(getName() << ": coupling gains refused, old values kept: " << *why);
  } else {
    next.gains = g;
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
    status.add("Kc [N.m/rad]", requested_.gains.Kc);
    status.add("Dc [N.m.s/rad]", requested_.gains.Dc);
    status.add("last refused request", last_refusal_);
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
  status.add("clock", lockstep_ ? "lockstep" : "realtime");
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::CouplingNodelet, nodelet::Nodelet)
