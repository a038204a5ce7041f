// yoke_identify: the identification workflow of issue 19 on the core simulator (no ROS master, deterministic).
// Runs the free-yoke and blocked-yoke experiments on a simulated plant (the configured one, or --true-plant), fits
// eq. (1) plus Coulomb friction, sensor offset and torque constant with 95 % intervals, validates on a held-out
// realization, re-checks the safe impedance of every shipped controller on the identified plant and its box, and
// writes DIR/plant.yaml (plant:, intervals:, verdict:), the report's CSVs and, with python3 and matplotlib,
// DIR/identify.png (scripts/plot_identify.py). docs/identification.md.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/package_root.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/identify/sim_experiment.h"
#include "yoke_identify_report.h"
#include "yoke_identify_verdict.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"yoke_identify: identify a yoke's plant on the simulator and re-check the safe envelope (issue 19)"};
  std::string config_file, true_plant_file, output_dir, yoke_name = "pilot", controllers_dir;
  std::uint64_t seed = 1;
  bool no_robustness = false, no_plot = false;
  app.add_option("--config", config_file, "yoke config (default: the package's config/yoke.yaml)");
  app.add_option("--true-plant", true_plant_file, "YAML with a plant: section (any subset of k, f, Jm, Jy, "
                                                  "coulomb_friction, torque_offset, motor_kt): the simulated truth");
  app.add_option("--yoke", yoke_name, "yoke name, for the default output directory");
  app.add_option("--output,-o", output_dir, "output directory (default output/identify/<yoke>)");
  app.add_option("--seed", seed, "sensor noise and multisine phases seed");
  app.add_option("--controllers", controllers_dir, "controller directory re-checked (default config/controllers)");
  app.add_flag("--no-robustness", no_robustness, "skip the robustness re-check");
  app.add_flag("--no-plot", no_plot, "do not run scripts/plot_identify.py");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto root = ay::findPackageRoot(fs::current_path().string());
    const std::string pkg = root ? *root : ".";
    if (config_file.empty()) config_file = pkg + "/config/yoke.yaml";
    if (controllers_dir.empty()) controllers_dir = pkg + "/config/controllers";
    if (output_dir.empty()) output_dir = "output/identify/" + yoke_name;
    fs::create_directories(output_dir);
    const ay::YokeConfig yoke = ay::loadYokeConfig(config_file);

    // The simulated bench: the configured plant with the true plant's keys over it, the shipped scenarios'
    // sensor imperfections (potentiometer noise and steps, resolver counts, torque-sensor noise and steps).
    ay::SensorModelSpec sensors;
    sensors.seed = seed;
    sensors.theta_y = {0.0, 2.0e-4, 1.0e-4};
    sensors.theta_m = {0.0, 0.0, 9.6e-7};
    sensors.torque = {0.0, 0.01, 0.005};
    ay::PlantSimConfig truth = ay::makePlantSimConfig(yoke, sensors);
    if (!true_plant_file.empty()) ay::applyTruePlant(truth, ay::loadTruePlantFile(true_plant_file));

    ay::IdentExperimentSpec spec;
    spec.multisine.seed = 1000 * seed;
    spec.multisine.rms_max = yoke.safety.continuous_current * yoke.plant.gear_ratio * yoke.motor_kt;
    spec.torque_limit = yoke.torque_limit;
    spec.theta_max = yoke.safety.theta_max;
    spec.omega_max = yoke.safety.omega_max;
    std::vector<ay::SetupRecording> recs;
    recs.push_back(ay::runSimExperiment(truth, ay::IdentSetup::kFree, spec));
    ay::PlantSimConfig blocked = truth;
    ay::applyBlockedFixture(blocked);
    recs.push_back(ay::runSimExperiment(blocked, ay::IdentSetup::kBlocked, spec));

    ay::IdentificationOptions io;
    io.rate_hz = yoke.rate_hz;
    io.delay = yoke.command_delay;
    io.configured_motor_kt = yoke.motor_kt;
    io.ramp_cycles = spec.ramp_cycles;
    ay::TwoMassParams start;
    start.k = yoke.plant.k;
    start.f = yoke.plant.f;
    start.Jm = yoke.plant.Jm;
    start.Jy = yoke.plant.Jy;
    const auto t0 = std::chrono::steady_clock::now();
    const ay::IdentifiedPlant id = ay::identifyPlant(recs, start, io);
    const double identify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    ay::RobustnessVerdict verdict;
    if (!no_robustness) {
      ay::VerdictOptions vo;
      vo.plant_file = output_dir + "/plant.yaml";
      verdict = ay::checkIdentifiedPlant(yoke, id, ay::loadControllerDirectory(controllers_dir), vo);
    } else {
      verdict.lines.push_back("robustness re-check skipped (--no-robustness)");
    }
    ay::IdentifyReportInfo info;
    info.producer = "yoke_identify";
    info.yoke = yoke_name;
    info.config_file = config_file;
    info.run_note = "core simulator, seed " + std::to_string(seed) +
                    (true_plant_file.empty() ? std::string() : ", true plant " + true_plant_file);
    info.identify_seconds = identify_s;
    ay::writeIdentifyReport(output_dir, yoke, id, verdict, info);
    std::printf("identified in %.3f s: %s\n", identify_s, ay::identifiedSummary(id).c_str());
    if (!no_robustness)
      std::printf("robustness re-check over the 95 %% box in %.2f s (%.2f s CPU, %.2f s of it the controllers')\n",
                  verdict.seconds, verdict.cpu_seconds, verdict.cpu_seconds_controllers);
    for (const auto& l : verdict.lines) std::printf("verdict: %s\n", l.c_str());
    std::printf("wrote %s/plant.yaml, report.txt, frf_*.csv, validation_*.csv\n", output_dir.c_str());
    if (!no_plot) ay::plotIdentifyReport(pkg, output_dir);
    return verdict.all_hold ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "yoke_identify: %s\n", e.what());
    return 1;
  }
}
