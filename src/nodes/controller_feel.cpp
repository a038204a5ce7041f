// The controller's force feel, ROS side: see include/active_yoke/ros/controller_feel.h and docs/force_feel.md.
#include "active_yoke/ros/controller_feel.h"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include <ros/package.h>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/config/feel_profile_config.h"
#include "active_yoke/core/robust/feel_profile_check.h"
#include "active_yoke/ros/param_helpers.h"

namespace active_yoke {

namespace {
// FeelState's strings are assigned in place: sized once here, never grown in the loop.
void reserveStrings(FeelState& m) {
  m.profile.reserve(64);
  m.autopilot.reserve(16);
}
}  // namespace

std::unique_ptr<ControllerFeel> ControllerFeel::load(const ros::NodeHandle& pnh, const YokeConfig& yoke,
                                                     std::shared_ptr<const SafeImpedanceCheck> safety) {
  const std::string profile = params::getString(pnh, "profile", "");
  if (profile.empty()) return nullptr;
  std::unique_ptr<ControllerFeel> f(new ControllerFeel());
  f->yoke_ = yoke;
  f->safety_ = std::move(safety);
  f->package_root_ = ros::package::getPath("active_yoke");
  f->start_name_ = profile;
  f->safe_name_ = params::getString(pnh, "safe_profile", "");
  FeelSystemConfig fc;
  fc.sample_time = yoke.samplePeriod();
  fc.flight_max_age = params::getDouble(pnh, "feel_flight_max_age", 0.5, 1e-3, 10.0, "s");
  fc.autopilot_max_age = params::getDouble(pnh, "feel_autopilot_max_age", 0.5, 1e-3, 10.0, "s");
  fc.trim_max_age = params::getDouble(pnh, "feel_trim_max_age", 0.5, 1e-3, 10.0, "s");
  const double rate = params::getDouble(pnh, "feel_state_rate", 50.0, 1.0, yoke.rate_hz, "Hz");
  f->decimation_ = static_cast<std::uint64_t>(std::max(1LL, std::llround(yoke.rate_hz / rate)));
  fc.fallback_on_stale_link = !f->safe_name_.empty();
  try {
    f->start_ = f->loadChecked(profile);
  } catch (const std::exception& e) {
    throw std::runtime_error(pnh.resolveName("profile") + " = '" + profile + "': " + e.what());
  }
  FeelProfile safe = f->start_;
  if (!f->safe_name_.empty()) {
    try {
      safe = f->loadChecked(f->safe_name_);
    } catch (const std::exception& e) {
      throw std::runtime_error(pnh.resolveName("safe_profile") + " = '" + f->safe_name_ + "': " + e.what());
    }
  }
  f->runtime_ = std::make_unique<FeelRuntime>(f->start_, safe, fc);
  return f;
}

FeelProfile ControllerFeel::loadChecked(const std::string& name_or_path) const {
  const FeelProfile p = loadFeelProfile(resolveFeelProfile(name_or_path, package_root_), yoke_.samplePeriod());
  if (auto why = checkFeelProfile(p, yoke_.samplePeriod())) throw std::runtime_error(*why);
  if (safety_) {
    const FeelSafetyReport r =
        checkFeelProfileSafety(p, *safety_, yoke_.admittance_limits, yoke_.safety.oscillation);
    if (!r.safe) throw std::runtime_error("unsafe: " + r.summary());
  }
  return p;
}

std::string ControllerFeel::describe() const {
  std::ostringstream os;
  os << "feel profile '" << profileName(start_) << "' (" << start_name_ << "), Ja = " << start_.inertia
     << " kg.m^2, blend_time = " << start_.blend_time << " s, stale link: "
     << (safe_name_.empty() ? std::string("the profile's schedule.q_default, cues off")
                            : "blend to the safe profile '" + safe_name_ + "'");
  return os.str();
}

double ControllerFeel::stampOf(const std_msgs::Header& h) const {
  // A message without a stamp is as old as its arrival.
  return (h.stamp.isZero() ? ros::Time::now() : h.stamp).toSec();
}

void ControllerFeel::start(ros::NodeHandle& nh, ros::NodeHandle& pnh, ros::CallbackQueue* input_queue,
                           bool lockstep, int cpu, int telemetry_priority, const std::string& thread_name) {
  name_ = pnh.getNamespace();  // the nodelet's name (/<yoke>/controller), for the log
  ros::NodeHandle in_nh(nh);
  if (input_queue) in_nh.setCallbackQueue(input_queue);
  flight_sub_ = in_nh.subscribe<FeelFlightState>("feel/flight_state", 10, [this](const FeelFlightState::ConstPtr& m) {
    FlightStateSample s;
    s.stamp = stampOf(m->header);
    s.dynamic_pressure = m->dynamic_pressure;
    s.stall_warning = m->stall_warning;
    s.on_ground = m->on_ground;
    s.buffet = m->buffet;
    s.ground_roll = m->ground_roll;
    if (const char* why = runtime_->offerFlightState(s))
      ROS_WARN_THROTTLE(1.0, "%s: feel/flight_state refused (%s), the previous one stays and ages",
                        name_.c_str(), why);
  });
  autopilot_sub_ = in_nh.subscribe<FeelAutopilot>("feel/autopilot", 10, [this](const FeelAutopilot::ConstPtr& m) {
    AutopilotSample s;
    s.stamp = stampOf(m->header);
    s.engaged = m->engaged;
    s.position = m->position;
    if (const char* why = runtime_->offerAutopilot(s))
      ROS_WARN_THROTTLE(1.0, "%s: feel/autopilot refused (%s), the previous one stays and ages",
                        name_.c_str(), why);
  });
  trim_sub_ = in_nh.subscribe<FeelTrim>("feel/trim", 10, [this](const FeelTrim::ConstPtr& m) {
    TrimSample s;
    s.stamp = stampOf(m->header);
    s.trim.command = static_cast<TrimCommand>(m->command);
    s.trim.has_target = m->has_target;
    s.trim.target = m->target;
    s.trim.release = m->release;
    if (const char* why = runtime_->offerTrim(s))
      ROS_WARN_THROTTLE(1.0, "%s: feel/trim refused (%s), the previous one stays and ages",
                        name_.c_str(), why);
  });
  service_ = pnh.advertiseService("set_feel_profile", &ControllerFeel::onSetProfile, this);
  state_pub_ = nh.advertise<FeelState>("controller/feel_state", 10);
  reserveStrings(msg_);
  FeelState prototype;
  reserveStrings(prototype);
  prototype.profile.assign(63, ' ');
  prototype.autopilot.assign(15, ' ');
  telemetry_.setThreadName(thread_name);
  telemetry_.setCpu(cpu);
  telemetry_.start(state_pub_, lockstep, 64, prototype, telemetry_priority, 0.01);
}

void ControllerFeel::stop() {
  telemetry_.stop();
  flight_sub_.shutdown();
  autopilot_sub_.shutdown();
  trim_sub_.shutdown();
  service_.shutdown();
}

void ControllerFeel::publishState(const ros::Time& stamp, std::uint64_t cycle) {
  if (cycle % decimation_ != 0) return;
  const FeelStatus s = runtime_->status();
  msg_.header.stamp = stamp;
  msg_.profile.assign(s.profile, strnlen(s.profile, 63));
  msg_.on_safe_profile = s.on_safe_profile;
  msg_.blend = s.blend;
  const char* ap = autopilotStateText(s.autopilot);
  msg_.autopilot.assign(ap, strnlen(ap, 15));
  msg_.autopilot_weight = s.autopilot_weight;
  msg_.trim_neutral = s.trim_neutral;
  msg_.neutral = s.neutral;
  msg_.dynamic_pressure = s.q;
  msg_.gradient_scale = s.gradient_scale;
  msg_.damping_scale = s.damping_scale;
  msg_.cue_torque = s.cue_torque;
  msg_.shaker_level = s.shaker_level;
  msg_.buffet_level = s.buffet_level;
  msg_.ground_roll_level = s.ground_roll_level;
  msg_.flight_stale = s.flight_stale;
  msg_.autopilot_stale = s.autopilot_stale;
  msg_.trim_stale = s.trim_stale;
  telemetry_.publish(msg_);
}

bool ControllerFeel::onSetProfile(SetFeelProfile::Request& req, SetFeelProfile::Response& res) {
  try {
    const FeelProfile p = loadChecked(req.profile);
    runtime_->requestProfile(p);
    std::ostringstream os;
    os << "switching to '" << profileName(p) << "' (" << req.profile << "), blended over " << p.blend_time << " s";
    res.ok = true;
    res.message = os.str();
    ROS_INFO("%s: %s", name_.c_str(), res.message.c_str());
  } catch (const std::exception& e) {
    ++refused_switches_;
    res.ok = false;
    res.message = "profile '" + req.profile + "' refused, the old one kept: " + e.what();
    ROS_ERROR("%s: %s", name_.c_str(), res.message.c_str());
  }
  return true;  // the answer is in ok/message
}

void ControllerFeel::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const {
  status.add("feel profile at start-up", start_name_);
  status.add("feel safe profile", safe_name_.empty() ? std::string("(none: q_default, cues off)") : safe_name_);
  status.add("feel profile switches applied", runtime_->switchesApplied());
  status.add("feel profile switches refused (bad or unsafe)", refused_switches_.load());
  status.add("feel refused flight states (non-finite, out of range)", runtime_->refusedFlightStates());
  status.add("feel refused autopilot commands (non-finite)", runtime_->refusedAutopilots());
  status.add("feel refused trim commands (non-finite, bad command)", runtime_->refusedTrims());
  status.add("feel FeelState dropped (telemetry ring full)", telemetry_.dropped());
}

}  // namespace active_yoke
