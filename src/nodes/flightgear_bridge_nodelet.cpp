#include "active_yoke/ros/flightgear_bridge_nodelet.h"

#include <cmath>
#include <limits>

#include <pluginlib/class_list_macros.hpp>
#include <geometry_msgs/Vector3Stamped.h>
#include <ros/package.h>

#include "active_yoke/FeelAutopilot.h"
#include "active_yoke/FeelFlightState.h"
#include "active_yoke/FeelTrim.h"
#include "active_yoke/core/config/config_error.h"

namespace active_yoke {

namespace {
constexpr double kTrimPublishStep = 1e-4;  // [rad] FlightGear's trim moved: tell the feel
}

void FlightGearBridgeNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::string config_file;
  if (!pnh.getParam("config_file", config_file)) {
    NODELET_FATAL("flightgear_bridge: ~config_file is required (config/flightgear/<aircraft>.yaml)");
    throw std::runtime_error("flightgear_bridge: ~config_file is required");
  }
  const std::string protocol_dir =
      pnh.param<std::string>("protocol_dir", ros::package::getPath("active_yoke") + "/flightgear/Protocol");
  try {
    config_ = loadFlightGearConfig(config_file, protocol_dir);
    bridge_ = std::make_unique<flightgear::FlightGearBridge>(config_.bridge);
  } catch (const std::exception& e) {
    NODELET_FATAL("flightgear_bridge: %s", e.what());
    throw;
  }
  yokes_ = pnh.param<std::vector<std::string>>("yokes", {"pilot", "copilot"});
  const std::string elevator_yoke = pnh.param<std::string>("elevator_yoke", "pilot");
  yoke_state_timeout_ = pnh.param("yoke_state_timeout", 0.1);
  if (!(yoke_state_timeout_ > 0.0 && yoke_state_timeout_ <= 10.0)) {
    NODELET_FATAL("flightgear_bridge: ~yoke_state_timeout = %g: must be a finite number in (0, 10] [s]",
                  yoke_state_timeout_);
    throw std::runtime_error("flightgear_bridge: ~yoke_state_timeout out of range");
  }

  // Everything the callbacks use exists before the first subscriber or timer: the loader's worker threads serve
  // this nodelet's queue while onInit still runs (the publish timer once called diagnostics_->update() on a null
  // pointer when the Updater's parameter reads took longer than a timer period, at the start of a loaded flight).
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID("flightgear " + config_.bridge.flightgear_host);
  diagnostics_->add("flightgear link", this, &FlightGearBridgeNodelet::diagnose);

  io_.resize(yokes_.size());
  for (std::size_t i = 0; i < yokes_.size(); ++i) {
    const std::string ns = "/" + yokes_[i];
    io_[i].flight_state = nh.advertise<FeelFlightState>(ns + "/feel/flight_state", 10);
    io_[i].autopilot = nh.advertise<FeelAutopilot>(ns + "/feel/autopilot", 10);
    io_[i].trim = nh.advertise<FeelTrim>(ns + "/feel/trim", 10);
    io_[i].feel_state = nh.subscribe<FeelState>(ns + "/controller/feel_state", 5,
                                                [this, i](const FeelState::ConstPtr& m) { onFeelState(i, m); });
  }
  attitude_pub_ = nh.advertise<geometry_msgs::Vector3Stamped>("/flightgear/attitude", 10);
  yoke_state_sub_ = nh.subscribe("/" + elevator_yoke + "/hw/state", 1, &FlightGearBridgeNodelet::onYokeState, this,
                                 ros::TransportHints().tcpNoDelay());
  publish_timer_ = nh.createTimer(ros::Duration(1.0 / config_.publish_rate), &FlightGearBridgeNodelet::onPublishTimer,
                                  this);
  send_timer_ = nh.createTimer(ros::Duration(1.0 / config_.send_rate), &FlightGearBridgeNodelet::onSendTimer, this);

  NODELET_INFO("flightgear_bridge: listening on udp %s:%d (%s), sending the elevator of %s to %s:%d, the autopilot "
               "release to %s:%d; inputs to %zu yoke(s)",
               config_.bridge.listen_host.c_str(), bridge_->listenPort(), config_.bridge.output_protocol.c_str(),
               elevator_yoke.c_str(), config_.bridge.flightgear_host.c_str(), config_.bridge.elevator_port,
               config_.bridge.flightgear_host.c_str(), config_.bridge.autopilot_port, yokes_.size());
}

void FlightGearBridgeNodelet::onYokeState(const YokeState::ConstPtr& m) {
  theta_y_ = m->theta_y;
  theta_stamp_ = ros::Time::now();
}

void FlightGearBridgeNodelet::onFeelState(std::size_t yoke, const FeelState::ConstPtr& m) {
  const bool overridden = m->autopilot == "overridden";
  if (overridden && !io_[yoke].overridden) {
    bridge_->onPilotOverride(ros::Time::now().toSec());
    NODELET_INFO("flightgear_bridge: the pilot overrode the autopilot on %s: sending FlightGear's pitch lock off",
                 yokes_[yoke].c_str());
  }
  io_[yoke].overridden = overridden;
}

void FlightGearBridgeNodelet::onPublishTimer(const ros::TimerEvent&) {
  const ros::Time now = ros::Time::now();
  bridge_->receive(now.toSec());
  const flightgear::FeelInputs in = bridge_->update(now.toSec());
  if (in.status != last_inputs_.status) {
    NODELET_INFO("flightgear_bridge: link %s", flightgear::linkStatusName(in.status));
  }
  last_inputs_ = in;
  if (in.status == flightgear::LinkStatus::kLive) {
    const bool publish_trim = !trim_published_ || std::fabs(in.trim_theta - last_trim_theta_) > kTrimPublishStep;
    for (YokeIo& io : io_) {
      FeelFlightState f;
      f.header.stamp = now;
      f.dynamic_pressure = in.q;
      f.airspeed = in.airspeed;
      f.stall_warning = in.stall_warning >= 0.5;
      f.on_ground = in.on_ground;
      f.buffet = 0.0;       // FlightGear's generic output carries no buffet or runway intensity
      f.ground_roll = 0.0;
      io.flight_state.publish(f);
      FeelAutopilot a;
      a.header.stamp = now;
      a.engaged = in.ap_pitch;
      a.position = in.ap_theta;
      io.autopilot.publish(a);
      if (publish_trim) {
        FeelTrim t;
        t.header.stamp = now;
        t.command = FeelTrim::NONE;
        t.has_target = true;
        t.target = in.trim_theta;
        io.trim.publish(t);
      }
    }
    const flightgear::FlightState& s = bridge_->link().last();
    if (s.has_attitude) {
      geometry_msgs::Vector3Stamped a;
      a.header.stamp = now;
      a.vector.x = s.roll;
      a.vector.y = s.pitch;
      attitude_pub_.publish(a);
    }
    if (publish_trim) {
      last_trim_theta_ = in.trim_theta;
      trim_published_ = true;
    }
  }
  diagnostics_->update();
}

void FlightGearBridgeNodelet::onSendTimer(const ros::TimerEvent&) {
  const ros::Time now = ros::Time::now();
  const bool fresh = !theta_stamp_.isZero() && (now - theta_stamp_).toSec() <= yoke_state_timeout_;
  // A stale yoke sends nothing: FlightGear keeps the last elevator rather than a jump to a guess.
  bridge_->send(now.toSec(), fresh ? theta_y_ : std::numeric_limits<double>::quiet_NaN());
}

void FlightGearBridgeNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const flightgear::BridgeCounters& c = bridge_->counters();
  const flightgear::LinkCounters& l = bridge_->link().counters();
  const flightgear::LinkStatus s = last_inputs_.status;
  using diagnostic_msgs::DiagnosticStatus;
  stat.summaryf(s == flightgear::LinkStatus::kLive ? DiagnosticStatus::OK : DiagnosticStatus::WARN,
                "FlightGear link %s", flightgear::linkStatusName(s));
  stat.add("datagrams received", c.received);
  stat.add("valid flight states", l.states);
  stat.add("malformed (ignored)", c.malformed);
  stat.add("implausible (ignored)", c.out_of_range);
  stat.add("oversized (ignored)", c.oversize);
  stat.add("last refusal", std::string(c.last_refusal));
  stat.add("stale events", l.stale_events);
  stat.add("elevator datagrams sent", c.elevator_sent);
  stat.add("autopilot releases sent", c.release_sent);
  stat.add("pilot overrides", l.overrides);
  stat.add("autopilot re-assertions released", l.reassertions);
  stat.add("socket errors", c.socket_errors);
  stat.add("q [Pa]", last_inputs_.q);
  stat.add("autopilot owns pitch", last_inputs_.ap_pitch);
}

}  // namespace active_yoke

PLUGINLIB_EXPORT_CLASS(active_yoke::FlightGearBridgeNodelet, nodelet::Nodelet)
