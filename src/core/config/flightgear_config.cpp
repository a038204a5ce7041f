#include "active_yoke/core/config/flightgear_config.h"

#include "active_yoke/core/config/config_error.h"
#include "config_reader.h"

namespace active_yoke {

using config_detail::closed;
using config_detail::loadYamlFile;
using config_detail::Section;

namespace {

std::string resolve(const std::string& name, const std::string& dir) {
  if (name.empty() || name.front() == '/') return name;
  return dir + "/" + name;
}

FlightGearConfig parse(const YAML::Node& root, const std::string& source, const std::string& protocol_dir) {
  const Section top(root, source, "", {"flightgear"});
  top.requireKey("flightgear", "the FlightGear link's settings");
  const Section s = top.child("flightgear", {"protocol", "properties", "network", "link", "axis", "rates"});
  FlightGearConfig c;
  flightgear::FlightGearBridgeConfig& b = c.bridge;

  const Section p = s.child("protocol", {"output", "input", "autopilot"});
  b.output_protocol = resolve(p.string("output", "active_yoke-out.xml"), protocol_dir);
  b.input_protocol = resolve(p.string("input", "active_yoke-in.xml"), protocol_dir);
  b.autopilot_protocol = resolve(p.string("autopilot", "active_yoke-in-ap.xml"), protocol_dir);

  flightgear::FlightProperties& pr = b.properties;
  const Section ps = s.child("properties", {"airspeed_kt", "qbar_psf", "stall_warning", "ap_pitch_engaged",
                                            "ap_roll_engaged", "elevator", "aileron", "elevator_trim", "on_ground",
                                            "paused", "pitch_deg", "roll_deg"});
  pr.airspeed_kt = ps.string("airspeed_kt", pr.airspeed_kt);
  if (pr.airspeed_kt.empty()) ps.failValue("airspeed_kt", "a property path (the airspeed is required)");
  pr.qbar_psf = ps.string("qbar_psf", pr.qbar_psf);
  pr.stall_warning = ps.string("stall_warning", pr.stall_warning);
  pr.ap_pitch_engaged = ps.string("ap_pitch_engaged", pr.ap_pitch_engaged);
  pr.ap_roll_engaged = ps.string("ap_roll_engaged", pr.ap_roll_engaged);
  pr.elevator = ps.string("elevator", pr.elevator);
  if (pr.elevator.empty()) ps.failValue("elevator", "a property path (the yoke is sent as the elevator)");
  pr.aileron = ps.string("aileron", pr.aileron);
  pr.elevator_trim = ps.string("elevator_trim", pr.elevator_trim);
  pr.on_ground = ps.string("on_ground", pr.on_ground);
  pr.paused = ps.string("paused", pr.paused);
  pr.pitch_deg = ps.string("pitch_deg", pr.pitch_deg);
  pr.roll_deg = ps.string("roll_deg", pr.roll_deg);

  const Section n = s.child("network", {"listen_host", "listen_port", "flightgear_host", "elevator_port",
                                        "autopilot_port"});
  b.listen_host = n.string("listen_host", b.listen_host);
  b.listen_port = static_cast<int>(n.integer("listen_port", 1, 65535, "", b.listen_port));
  b.flightgear_host = n.string("flightgear_host", b.flightgear_host);
  b.elevator_port = static_cast<int>(n.integer("elevator_port", 1, 65535, "", b.elevator_port));
  b.autopilot_port = static_cast<int>(n.integer("autopilot_port", 1, 65535, "", b.autopilot_port));

  const Section l = s.child("link", {"stale_time", "smoothing_time", "override_release_time",
                                        "override_hold_time"});
  b.link.stale_time = l.number("stale_time", closed(0.05, 30.0), "s", b.link.stale_time);
  b.link.smoothing_time = l.number("smoothing_time", closed(0.0, 10.0), "s", b.link.smoothing_time);
  b.link.override_release_time =
      l.number("override_release_time", closed(0.05, 10.0), "s", b.link.override_release_time);
  b.link.override_hold_time = l.number("override_hold_time", closed(0.0, 30.0), "s", b.link.override_hold_time);

  const Section a = s.child("axis", {"travel", "pull_sign"});
  b.link.axis.travel = a.number("travel", closed(0.01, 1.6), "rad", b.link.axis.travel);
  b.link.axis.pull_sign = static_cast<double>(a.integer("pull_sign", -1, 1, "", 1));
  if (b.link.axis.pull_sign == 0.0) a.failValue("pull_sign", "1 or -1");

  const Section r = s.child("rates", {"publish", "send"});
  c.publish_rate = r.number("publish", closed(1.0, 1000.0), "Hz", c.publish_rate);
  c.send_rate = r.number("send", closed(1.0, 200.0), "Hz", c.send_rate);

  const std::string link_error = flightgear::validateFlightLinkConfig(b.link);
  if (!link_error.empty()) s.fail(link_error);
  return c;
}

}  // namespace

FlightGearConfig loadFlightGearConfig(const std::string& path, const std::string& protocol_dir) {
  return parse(loadYamlFile(path), path, protocol_dir);
}

FlightGearConfig parseFlightGearConfigText(const std::string& yaml_text, const std::string& source,
                                           const std::string& protocol_dir) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": YAML syntax error: " + e.what());
  }
  return parse(n, source, protocol_dir);
}

}  // namespace active_yoke
