#include "active_yoke/core/config/feel_profile_config.h"

#include <algorithm>
#include <dirent.h>
#include <sys/stat.h>

#include "active_yoke/core/config/config_error.h"
#include "config_reader.h"

namespace active_yoke {
namespace {
using namespace config_detail;

GradientSide readSide(const Section& g, const std::string& key, double sign, double fallback_slope) {
  GradientSide side;
  const std::vector<Section> segs = g.list(key, {"to", "slope"});
  if (segs.empty()) {
    side.count = 1;
    side.segments[0] = {sign, fallback_slope};
    return side;
  }
  if (segs.size() > kMaxGradientSegments)
    g.failValue(key, "a list of at most " + std::to_string(kMaxGradientSegments) + " segments");
  side.count = segs.size();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Bound b = sign > 0 ? Bound{0.0, 3.2, true, false} : Bound{-3.2, 0.0, false, true};
    side.segments[i].to = segs[i].requiredNumber("to", b, "rad");
    side.segments[i].slope = segs[i].requiredNumber("slope", closed(0.0, 500.0), "N.m/rad");
  }
  return side;
}

ForceGradientSpec readGradient(const Section& f) {
  // `gradient: 5.0` is a linear spring; a mapping gives each side its segments.
  const YAML::Node n = f.node()["gradient"];
  if (n && n.IsScalar()) return linearGradient(f.number("gradient", closed(0.0, 500.0), "N.m/rad", 1.0));
  const Section g = f.child("gradient", {"positive", "negative", "slope"});
  const double slope = g.number("slope", closed(0.0, 500.0), "N.m/rad", 1.0);
  ForceGradientSpec s;
  s.positive = readSide(g, "positive", 1.0, slope);
  s.negative = readSide(g, "negative", -1.0, slope);
  return s;
}

CuePhase readPhase(const Section& s, CuePhase fallback) {
  const std::string p = s.choice("phase", {"any", "air", "ground"}, cuePhaseText(fallback));
  return *cuePhaseFromString(p);
}

VibrationConfig readVibration(const Section& s, VibrationConfig v, double T) {
  v.enabled = s.boolean("enabled", v.enabled);
  v.center_hz = s.number("center_hz", Bound{0.0, 0.45 / T, true, true}, "Hz", v.center_hz);
  v.bandwidth_hz = s.number("bandwidth_hz", Bound{0.0, 0.45 / T, true, true}, "Hz", v.bandwidth_hz);
  v.rms = s.number("rms", closed(0.0, 5.0), "N.m", v.rms);
  v.attack_time = s.number("attack_time", Bound{0.0, 10.0, true, false}, "s", v.attack_time);
  v.release_time = s.number("release_time", Bound{0.0, 10.0, true, false}, "s", v.release_time);
  v.phase = readPhase(s, v.phase);
  v.seed = static_cast<std::uint64_t>(s.integer("seed", 1, 1LL << 62, "-", static_cast<long long>(v.seed)));
  return v;
}
}  // namespace

FeelProfile parseFeelProfile(const YAML::Node& node, const std::string& source, double T) {
  const Section top(node, source, "",
                    {"name", "description", "inertia", "blend_time", "travel", "lever_arm", "force", "trim", "autopilot",
                     "schedule", "shaker", "buffet", "ground_roll"});
  FeelProfile p;
  setProfileName(p, top.requiredString("name"));
  if (top.requiredString("name").size() >= p.name.size())
    top.failValue("name", "a name of at most " + std::to_string(p.name.size() - 1) + " characters");
  p.inertia = top.requiredNumber("inertia", Bound{0.0, 10.0, true, false}, "kg.m^2");
  p.blend_time = top.number("blend_time", Bound{0.0, 10.0, true, false}, "s", p.blend_time);
  p.travel = top.number("travel", Bound{0.0, 1.6, true, false}, "rad", p.travel);
  p.lever_arm = top.number("lever_arm", Bound{0.0, 1.0, true, false}, "m", p.lever_arm);

  const Section f = top.child("force", {"breakout", "gradient", "damping", "friction", "soft_stops", "detents"});
  ForceLawParams& law = p.force;
  const Section b = f.child("breakout", {"force", "force_positive", "force_negative", "width"});
  const double both = b.number("force", closed(0.0, 20.0), "N.m", 0.0);
  law.breakout.force_positive = b.number("force_positive", closed(0.0, 20.0), "N.m", both);
  law.breakout.force_negative = b.number("force_negative", closed(0.0, 20.0), "N.m", both);
  law.breakout.width = b.number("width", Bound{0.0, 0.2, true, false}, "rad", law.breakout.width);
  law.gradient = readGradient(f);
  law.damping = f.number("damping", closed(0.0, 50.0), "N.m.s/rad", law.damping);
  const Section fr = f.child("friction", {"force", "velocity"});
  law.friction.force = fr.number("force", closed(0.0, 20.0), "N.m", law.friction.force);
  law.friction.velocity = fr.number("velocity", Bound{0.0, 10.0, true, false}, "rad/s", law.friction.velocity);
  const Section st = f.child("soft_stops", {"start_positive", "start_negative", "stiffness", "width"});
  law.soft_stops.start_positive = st.number("start_positive", closed(-1.6, 1.6), "rad", law.soft_stops.start_positive);
  law.soft_stops.start_negative = st.number("start_negative", closed(-1.6, 1.6), "rad", law.soft_stops.start_negative);
  law.soft_stops.stiffness = st.number("stiffness", closed(0.0, 2000.0), "N.m/rad", law.soft_stops.stiffness);
  law.soft_stops.width = st.number("width", Bound{0.0, 1.0, true, false}, "rad", law.soft_stops.width);
  const std::vector<Section> dets = f.list("detents", {"position", "force", "width"});
  if (dets.size() > kMaxDetents) f.failValue("detents", "a list of at most " + std::to_string(kMaxDetents) + " detents");
  law.detent_count = dets.size();
  for (std::size_t i = 0; i < dets.size(); ++i) {
    law.detents[i].position = dets[i].requiredNumber("position", closed(-1.6, 1.6), "rad");
    law.detents[i].force = dets[i].requiredNumber("force", closed(0.0, 10.0), "N.m");
    law.detents[i].width = dets[i].number("width", Bound{0.0, 0.5, true, false}, "rad", law.detents[i].width);
  }

  const Section tr = top.child("trim", {"rate", "jump_rate", "release_time", "neutral_min", "neutral_max"});
  p.trim.rate = tr.number("rate", Bound{0.0, 2.0, true, false}, "rad/s", p.trim.rate);
  p.trim.jump_rate = tr.number("jump_rate", Bound{0.0, 5.0, true, false}, "rad/s", p.trim.jump_rate);
  p.trim.release_time = tr.number("release_time", Bound{0.0, 5.0, true, false}, "s", p.trim.release_time);
  p.trim.neutral_min = tr.number("neutral_min", closed(-1.6, 1.6), "rad", p.trim.neutral_min);
  p.trim.neutral_max = tr.number("neutral_max", closed(-1.6, 1.6), "rad", p.trim.neutral_max);

  const Section ap = top.child("autopilot", {"max_rate", "smoothing_time", "engage_time", "override_force",
                                             "override_time", "force_filter_time", "servo_stiffness", "servo_damping"});
  AutopilotConfig& a = p.autopilot;
  a.max_rate = ap.number("max_rate", Bound{0.0, 5.0, true, false}, "rad/s", a.max_rate);
  a.smoothing_time = ap.number("smoothing_time", Bound{0.0, 5.0, true, false}, "s", a.smoothing_time);
  a.engage_time = ap.number("engage_time", Bound{0.0, 10.0, true, false}, "s", a.engage_time);
  a.override_force = ap.number("override_force", Bound{0.0, 50.0, true, false}, "N.m", a.override_force);
  a.override_time = ap.number("override_time", Bound{0.0, 10.0, true, false}, "s", a.override_time);
  a.force_filter_time = ap.number("force_filter_time", Bound{0.0, 2.0, true, false}, "s", a.force_filter_time);
  a.servo_stiffness = ap.number("servo_stiffness", closed(0.0, 200.0), "N.m/rad", a.servo_stiffness);
  a.servo_damping = ap.number("servo_damping", closed(0.0, 50.0), "N.m.s/rad", a.servo_damping);

  const Section sc = top.child("schedule", {"filter_time", "q_default", "points"});
  p.schedule.filter_time = sc.number("filter_time", Bound{0.0, 10.0, true, false}, "s", p.schedule.filter_time);
  p.schedule.q_default = sc.number("q_default", closed(0.0, 1e5), "Pa", p.schedule.q_default);
  const std::vector<Section> pts = sc.list("points", {"q", "gradient_scale", "damping_scale"});
  if (pts.size() > kMaxSchedulePoints)
    sc.failValue("points", "a list of at most " + std::to_string(kMaxSchedulePoints) + " points");
  p.schedule.count = pts.size();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    p.schedule.points[i].q = pts[i].requiredNumber("q", closed(0.0, 1e5), "Pa");
    p.schedule.points[i].gradient_scale = pts[i].number("gradient_scale", Bound{0.0, 20.0, true, false}, "-", 1.0);
    p.schedule.points[i].damping_scale = pts[i].number("damping_scale", Bound{0.0, 20.0, true, false}, "-", 1.0);
  }

  const Section sh = top.child("shaker", {"enabled", "frequency_hz", "amplitude", "attack_time", "release_time", "phase"});
  ShakerConfig& s = p.shaker;
  s.enabled = sh.boolean("enabled", s.enabled);
  s.frequency_hz = sh.number("frequency_hz", Bound{0.0, 0.45 / T, true, true}, "Hz", s.frequency_hz);
  s.amplitude = sh.number("amplitude", closed(0.0, 5.0), "N.m", s.amplitude);
  s.attack_time = sh.number("attack_time", Bound{0.0, 10.0, true, false}, "s", s.attack_time);
  s.release_time = sh.number("release_time", Bound{0.0, 10.0, true, false}, "s", s.release_time);
  s.phase = readPhase(sh, s.phase);
  p.buffet = readVibration(top.child("buffet", {"enabled", "center_hz", "bandwidth_hz", "rms", "attack_time",
                                                 "release_time", "phase", "seed"}), p.buffet, T);
  VibrationConfig roll;
  roll.phase = CuePhase::kGround;
  roll.center_hz = 25.0;
  roll.bandwidth_hz = 15.0;
  roll.seed = 2;
  p.ground_roll = readVibration(top.child("ground_roll", {"enabled", "center_hz", "bandwidth_hz", "rms",
                                                           "attack_time", "release_time", "phase", "seed"}),
                                roll, T);
  // Cross-field rules (breakpoint order, stop order, trim range, schedule order) with the key in the message.
  if (auto why = checkFeelProfile(p, T)) top.fail(*why);
  return p;
}

FeelProfile loadFeelProfile(const std::string& path, double T) { return parseFeelProfile(loadYamlFile(path), path, T); }

std::vector<std::string> shippedFeelProfiles(const std::string& root) {
  std::vector<std::string> names;
  const std::string dir = root + "/config/profiles";
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".yaml") == 0) names.push_back(f.substr(0, f.size() - 5));
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolveFeelProfile(const std::string& s, const std::string& root) {
  const bool is_path = s.find('/') != std::string::npos ||
                       (s.size() > 5 && s.compare(s.size() - 5, 5, ".yaml") == 0);
  if (is_path) return s;
  const std::string path = root + "/config/profiles/" + s + ".yaml";
  struct stat st;
  if (stat(path.c_str(), &st) == 0) return path;
  std::string list;
  for (const std::string& n : shippedFeelProfiles(root)) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError("profile '" + s + "': no such profile in " + root + "/config/profiles (shipped: " + list +
                    "; or give a path to a .yaml file)");
}

}  // namespace active_yoke
