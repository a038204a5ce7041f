// yoke_feel_test --profile FILE_OR_NAME --json OUT: the control-feel tests of a profile on the core simulator
// (issue 20). Exit status 0 when every test passes, 1 when one fails, 2 on a usage or configuration error.
// The suite and a live yoke (launch/feel_test.launch): --write-scenario DIR writes the rig's session for the sim
// backend (DIR/feel_test.yaml, DIR/feel_test_inputs.yaml) and exits; --recording CSV analyses a recorded yoke
// (scripts/feel_test_recorder.py) with the same tests and references.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/config/feel_profile_config.h"
#include "active_yoke/core/config/package_root.h"
#include "active_yoke/core/coupling/coupling_law.h"
#include "active_yoke/core/robust/feel_profile_check.h"
#include "yoke_feel_test.h"

using namespace active_yoke;

namespace {
CouplingGains ay_default_gains() { return CouplingGains{}; }  // the coupling node's defaults (cfg/Coupling.cfg)
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Part 60 style control-feel tests of a feel profile on the simulated yoke (no ROS master)"};
  std::string profile, json_out, yoke_file, controller = "pd";
  double q = -1.0, gain = 1.0;
  int compensation = -1;
  std::string write_dir, recording, force_recording, force_source = "rig", coupling = "independent", yoke_name, tests_csv;
  double true_k_factor = 0.0;
  app.add_option("--write-scenario", write_dir, "write the rig's session for the suite's sim backend to DIR and exit");
  app.add_option("--true-sensor-stiffness", true_k_factor,
                 "--write-scenario: a wrong bench, the plant's true torque-sensor stiffness = this x the configured one [-]");
  app.add_option("--recording", recording, "analyse this recorded yoke (CSV t,theta,omega,torque) instead of the core simulator");
  app.add_option("--force-recording", force_recording,
                 "--recording: take the force from this yoke's recording (the rig's yoke; the positions from --recording)");
  app.add_option("--force", force_source, "--recording: rig (the rig's spring on the plan's path) | sensor (the torque sensor)")
      ->check(CLI::IsMember({"rig", "sensor"}));
  app.add_option("--coupling", coupling,
                 "the coupling in force: independent | rigid (--recording: the reference is the coupled pair's, Ja + Jy) | "
                 "spring (the pair joined by the coupling's spring, the copilot's hands off: the plan's path and the "
                 "references are the pair's)")
      ->check(CLI::IsMember({"independent", "rigid", "spring"}));
  double spring_k = ay_default_gains().Kc, spring_d = ay_default_gains().Dc;
  app.add_option("--spring-stiffness", spring_k, "--coupling spring: the coupling's Kc [N.m/rad] (default: the coupling node's)");
  app.add_option("--spring-damping", spring_d, "--coupling spring: the coupling's Dc [N.m.s/rad] (default: the coupling node's)");
  double sweep_time = 24.0;
  app.add_option("--sweep-time", sweep_time, "the slow sweep's time, 0 -> +travel -> -travel -> 0 (at least 40 periods of the yoke on the rig) [s]");
  double sweep_periods = 40.0;
  app.add_option("--sweep-periods", sweep_periods, "... and at least this many periods of the yoke on the rig [-]");
  double settle = 2.0, release_record = 0.0;
  app.add_option("--settle", settle, "each test's rest before the rig moves [s] (default 2)");
  app.add_option("--release-record", release_record,
                 "the time recorded after a free release [s] (default 0: max(8 s, 5 periods of the free yoke))");
  app.add_option("--yoke", yoke_name, "--recording: the yoke's name, for the report");
  app.add_option("--tests", tests_csv, "the tests of the plan, comma separated (static, moderate, rapid, release_positive, "
                                       "release_negative, trim_up, trim_down); default all");
  app.add_option("--profile", profile, "profile name (config/profiles/NAME.yaml) or path to a .yaml")->required();
  app.add_option("--json", json_out, "write the report (JSON) here")->required();
  app.add_option("--yoke-config", yoke_file, "yoke config (default: the package's config/yoke.yaml)");
  app.add_option("--controller", controller, "inner controller: a name of config/controllers or a path");
  app.add_option("--q", q, "dynamic pressure of the tests [Pa] (default: the profile's schedule.q_default)");
  app.add_option("--torque-sensor-gain", gain, "a wrong bench: the torque sensor reports this x the true torque [-]");
  app.add_option("--compensation", compensation, "yoke compensation: -1 as in the yoke config, 0 off, 1 on");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto root = findPackageRoot(argv[0]) ? findPackageRoot(argv[0]) : findPackageRoot(".");
    if (!root) throw ConfigError("cannot find the package root (config/yoke.yaml) from the tool or the current directory");
    feel_test::BenchOptions o;
    o.yoke = loadYokeConfig(yoke_file.empty() ? *root + "/config/yoke.yaml" : yoke_file);
    const std::string cpath = controller.find('/') != std::string::npos
                                  ? controller
                                  : *root + "/config/controllers/" + controller + ".yaml";
    o.controller = loadControllerConfig(cpath);
    o.profile = loadFeelProfile(resolveFeelProfile(profile, *root), o.yoke.samplePeriod());
    // A profile the safety check refuses is not flown, here as in the controller (docs/force_feel.md).
    const SafeImpedanceCheck impedance(o.yoke, o.controller);
    const FeelSafetyReport safety =
        checkFeelProfileSafety(o.profile, impedance, o.yoke.admittance_limits, o.yoke.safety.oscillation);
    if (!safety.safe) throw ConfigError("profile '" + profileName(o.profile) + "' refused: " + safety.summary());
    o.q = q;
    o.torque_sensor_gain = gain;
    o.compensation = compensation;
    if (!(std::isfinite(sweep_time) && sweep_time > 0.0))
      throw ConfigError("--sweep-time = " + std::to_string(sweep_time) + ": must be > 0 [s]");
    o.sweep_time = sweep_time;
    if (!(std::isfinite(sweep_periods) && sweep_periods >= 5.0))
      throw ConfigError("--sweep-periods = " + std::to_string(sweep_periods) + ": must be >= 5 [-]");
    o.sweep_periods = sweep_periods;
    if (!(std::isfinite(settle) && settle >= 0.0 && settle <= 60.0))
      throw ConfigError("--settle = " + std::to_string(settle) + ": must be in [0, 60] [s]");
    o.settle = settle;
    if (!(std::isfinite(release_record) && release_record >= 0.0 && release_record <= 60.0))
      throw ConfigError("--release-record = " + std::to_string(release_record) + ": must be in [0, 60] [s] (0: automatic)");
    o.release_record = release_record;
    if (coupling == "spring") {
      if (!(std::isfinite(spring_k) && spring_k > 0.0 && spring_k <= 500.0))
        throw ConfigError("--spring-stiffness = " + std::to_string(spring_k) + ": must be in (0, 500] [N.m/rad]");
      if (!(std::isfinite(spring_d) && spring_d >= 0.0 && spring_d <= 20.0))
        throw ConfigError("--spring-damping = " + std::to_string(spring_d) + ": must be in [0, 20] [N.m.s/rad]");
      o.spring_stiffness = spring_k;
    }
    std::vector<std::string> tests;
    for (std::size_t a = 0; !tests_csv.empty() && a <= tests_csv.size();) {
      const std::size_t b = std::min(tests_csv.find(',', a), tests_csv.size());
      const std::string t = tests_csv.substr(a, b - a);
      static const std::vector<std::string> kinds = {"static", "moderate", "rapid", "release_positive",
                                                     "release_negative", "trim_up", "trim_down"};
      if (std::find(kinds.begin(), kinds.end(), t) == kinds.end())
        throw ConfigError("--tests: '" + t + "' is not a test (static, moderate, rapid, release_positive, "
                          "release_negative, trim_up, trim_down)");
      tests.push_back(t);
      a = b + 1;
    }
    const feel_test::Plan plan = feel_test::makePlan(o, tests);
    if (!write_dir.empty()) {
      if (!(true_k_factor == 0.0 || (std::isfinite(true_k_factor) && true_k_factor > 0.0)))
        throw ConfigError("--true-sensor-stiffness = " + std::to_string(true_k_factor) + ": must be > 0 [-]");
      // A controller by name as the package-relative path, so that the file does not name this checkout.
      const std::string cref = controller.find('/') != std::string::npos ? cpath : "config/controllers/" + controller + ".yaml";
      feel_test::writeScenario(plan, "feel_test_" + profileName(o.profile), cref, write_dir + "/feel_test.yaml",
                               true_k_factor > 0.0 ? true_k_factor * o.yoke.plant.k : 0.0);
      feel_test::writeInputs(plan, profile, write_dir + "/feel_test_inputs.yaml");
      // What the recorder needs to analyse the session with the same plan (scripts/feel_test_recorder.py).
      std::ofstream pf(write_dir + "/feel_test_plan.yaml");
      pf.precision(12);
      pf << "# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.\n";
      pf << "profile: " << profile << "\nend: " << plan.end();
      // The rig's path is the spring-coupled pair's: the recorder refuses to analyse it under another coupling.
      if (coupling == "spring") pf << "\ncoupling: spring";
      pf << "\ntool_args: [--controller, " << controller;
      if (!tests_csv.empty()) pf << ", --tests, \"" << tests_csv << "\"";  // quoted: a comma list is one argument
      if (sweep_time != 24.0) pf << ", --sweep-time, " << sweep_time;
      if (sweep_periods != 40.0) pf << ", --sweep-periods, " << sweep_periods;
      if (settle != 2.0) pf << ", --settle, " << settle;
      if (release_record != 0.0) pf << ", --release-record, " << release_record;
      if (coupling == "spring" && spring_k != CouplingGains{}.Kc) pf << ", --spring-stiffness, " << spring_k;
      if (coupling == "spring" && spring_d != CouplingGains{}.Dc) pf << ", --spring-damping, " << spring_d;
      if (q >= 0.0) pf << ", --q, " << q;
      if (!yoke_file.empty()) pf << ", --yoke-config, " << yoke_file;
      pf << "]\ntests:";
      for (const auto& seg : plan.segments) pf << "\n  - {test: " << seg.test << ", from: " << plan.lead + seg.start
                                             << ", to: " << plan.lead + seg.start + seg.duration << "}";
      pf << "\n";
      if (!pf) throw ConfigError(write_dir + "/feel_test_plan.yaml: cannot be written");
      std::cout << write_dir << "/feel_test.yaml, " << write_dir << "/feel_test_inputs.yaml: " << plan.segments.size()
                << " tests, " << plan.end() << " s\n";
      return 0;
    }
    feel_test::Report r;
    double reference_inertia = o.profile.inertia;
    if (!recording.empty()) {
      const feel_test::Recording rec = feel_test::readRecordingCsv(recording);
      feel_test::Recording frec;
      if (!force_recording.empty()) frec = feel_test::readRecordingCsv(force_recording);
      // Rigid coupling (core/coupling: each yoke's admittance gets both sensors' torques): the pair moves as one
      // yoke whose admittance (Ja - Jy with compensation) gets the pilot's torque minus both yokes' own inertia
      // reactions, Jy theta'' each; one of them is compensated, so the pilot feels Ja + Jy and the profile's force.
      if (coupling == "rigid") reference_inertia = o.profile.inertia + o.yoke.plant.Jy;
      // Spring: each yoke renders its own profile (compensated, Ja); the pair's references (see the header).
      if (coupling == "spring" && !force_recording.empty())
        throw ConfigError("--coupling spring: only the rig's yoke is analysed (no --force-recording): the other one "
                          "does not reach the travel");
      feel_test::SpringReference spring{spring_k, spring_d};
      r = feel_test::analyseRecording(o.profile, plan, rec,
                                      force_source == "rig" ? feel_test::ForceSource::kRig : feel_test::ForceSource::kSensor,
                                      force_recording.empty() ? nullptr : &frec, reference_inertia,
                                      coupling == "spring" ? &spring : nullptr);
    } else {
      r = feel_test::run(o);
    }
    nlohmann::json j;
    j["profile"] = r.profile;
    j["q"] = r.q;
    j["torque_sensor_gain"] = gain;
    j["compensation"] = compensation < 0 ? o.yoke.compensate_yoke : compensation == 1;
    j["diverged"] = r.diverged;
    j["source"] = recording.empty() ? "core simulator" : "recording";
    if (!recording.empty()) {
      j["recording"] = recording;
      j["force"] = force_source;
      if (!force_recording.empty()) j["force_recording"] = force_recording;
      j["coupling"] = coupling;
      if (coupling == "spring") j["spring"] = {{"Kc", spring_k}, {"Dc", spring_d}};
      j["yoke"] = yoke_name;
    }
    j["reference_inertia"] = reference_inertia;
    j["safety"] = {{"safe", safety.safe},
                   {"smallest_safe_inertia", safety.smallest_safe_inertia},
                   {"stiffness_range", {safety.range.stiffness_min, safety.range.stiffness_max}},
                   {"damping_range", {safety.range.damping_min, safety.range.damping_max}},
                   {"shaker_rate_rms", safety.shaker_rate_rms},
                   {"cue_rate_limit", safety.cue_rate_limit}};
    j["pass"] = r.pass;
    j["tests"] = nlohmann::json::array();
    for (const auto& t : r.tests) {
      nlohmann::json i;
      i["name"] = t.name;
      i["measured"] = std::isfinite(t.measured) ? nlohmann::json(t.measured) : nlohmann::json(nullptr);
      i["reference"] = t.reference;
      i["tolerance"] = t.tolerance;
      i["unit"] = t.unit;
      i["pass"] = t.pass;
      j["tests"].push_back(i);
    }
    for (const auto& c : r.curves) j["curves"][c.name] = {{"x", c.x}, {"y", c.y}};
    std::ofstream(json_out) << j.dump(1) << "\n";
    for (const auto& t : r.tests)
      std::cout << (t.pass ? "PASS " : "FAIL ") << t.name << ": " << t.measured << " (reference " << t.reference
                << " +- " << t.tolerance << " " << t.unit << ")\n";
    std::cout << r.profile << ": " << (r.pass ? "PASS" : "FAIL") << "\n";
    return r.pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "yoke_feel_test: " << e.what() << "\n";
    return 2;
  }
}
