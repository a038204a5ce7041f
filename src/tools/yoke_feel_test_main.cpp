// yoke_feel_test --profile FILE_OR_NAME --json OUT: the control-feel tests of a profile on the core simulator
// (issue 20). Exit status 0 when every test passes, 1 when one fails, 2 on a usage or configuration error.
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/config/feel_profile_config.h"
#include "active_yoke/core/config/package_root.h"
#include "active_yoke/core/robust/feel_profile_check.h"
#include "yoke_feel_test.h"

using namespace active_yoke;

int main(int argc, char** argv) {
  CLI::App app{"Part 60 style control-feel tests of a feel profile on the simulated yoke (no ROS master)"};
  std::string profile, json_out, yoke_file, controller = "pd";
  double q = -1.0, gain = 1.0;
  int compensation = -1;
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
    const feel_test::Report r = feel_test::run(o);
    nlohmann::json j;
    j["profile"] = r.profile;
    j["q"] = r.q;
    j["torque_sensor_gain"] = gain;
    j["compensation"] = compensation < 0 ? o.yoke.compensate_yoke : compensation == 1;
    j["diverged"] = r.diverged;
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
