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
#include "yoke_identify_verdict.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;

namespace {

void writeFrf(const std::string& path, const ay::SetupResult& sr, const ay::IdentifiedPlant& id, double T, int delay) {
  std::ofstream o(path);
  o << "omega,channel,re,im,sigma,noise_sigma,coherence,model_re,model_im\n";
  static const char* names[] = {"theta_y", "theta_m", "c_mes"};
  for (std::size_t c = 0; c < sr.outputs.size(); ++c) {
    const ay::ChannelFrf& ch = sr.frf.channels[c];
    for (std::size_t l = 0; l < sr.frf.omega.size(); ++l) {
      const auto m = ay::twoMassResponse(id.dynamic.params, sr.setup, sr.outputs[c], sr.frf.omega[l], T, delay);
      o << sr.frf.omega[l] << ',' << names[static_cast<int>(sr.outputs[c])] << ',' << ch.G[l].real() << ','
        << ch.G[l].imag() << ',' << ch.sigma[l] << ',' << ch.noise_sigma[l] << ',' << ch.coherence[l] << ','
        << m.real() << ',' << m.imag() << '\n';
    }
  }
}

void writeValidation(const std::string& path, const ay::SetupResult& sr, double rate_hz) {
  std::ofstream o(path);
  static const char* names[] = {"theta_y", "theta_m", "c_mes"};
  o << "t,u";
  for (auto out : sr.outputs) o << ',' << names[static_cast<int>(out)] << ',' << names[static_cast<int>(out)] << "_model";
  o << '\n';
  for (std::size_t i = 0; i < sr.validation_u.size(); ++i) {
    o << i / rate_hz << ',' << sr.validation_u[i];
    for (std::size_t c = 0; c < sr.outputs.size(); ++c) o << ',' << sr.validation_measured[c][i] << ',' << sr.validation_predicted[c][i];
    o << '\n';
  }
}

}  // namespace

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
      std::vector<std::pair<std::string, ay::ControllerConfig>> controllers;
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(controllers_dir)) {
        if (e.path().extension() == ".yaml") files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& f : files) controllers.emplace_back(f.filename().string(), ay::loadControllerConfig(f.string()));
      verdict = ay::checkIdentifiedPlant(yoke, id, controllers);
    } else {
      verdict.lines.push_back("robustness re-check skipped (--no-robustness)");
    }

    const double T = 1.0 / yoke.rate_hz;
    {
      std::ofstream o(output_dir + "/plant.yaml");
      o.precision(6);
      o << "# Identified by yoke_identify (issue 19, docs/identification.md) from config " << config_file << "\n"
        << "# A plant overlay: the suite loads its plant: keys over config/yoke.yaml's (plant_overlay).\n";
      o << "plant:\n"
        << "  k: " << id.k.value << "                # [N.m/rad]\n"
        << "  f: " << id.f.value << "                # [N.m.s/rad]\n"
        << "  Jm: " << id.Jm.value << "               # [kg.m^2]\n"
        << "  Jy: " << id.Jy.value << "               # [kg.m^2]\n"
        << "  coulomb_friction: " << id.coulomb_friction.value << " # motor side [N.m]\n"
        << "  torque_offset: " << id.torque_offset.value << "    # torque sensor [N.m]\n"
        << "  motor_kt: " << id.motor_kt.value << "         # motor side [N.m/A]\n";
      auto iv = [&](const char* key, const ay::Estimate& e) { o << "  " << key << ": [" << e.low << ", " << e.high << "]\n"; };
      o << "intervals:           # 95 %\n";
      iv("k", id.k);
      iv("f", id.f);
      iv("Jm", id.Jm);
      iv("Jy", id.Jy);
      iv("coulomb_friction", id.coulomb_friction);
      iv("torque_offset", id.torque_offset);
      iv("motor_kt", id.motor_kt);
      o << "verdict: |\n";
      for (const std::string& l : verdict.lines) o << "  " << l << "\n";
    }
    writeFrf(output_dir + "/frf_free.csv", id.setups[0], id, T, yoke.command_delay);
    writeFrf(output_dir + "/frf_blocked.csv", id.setups[1], id, T, yoke.command_delay);
    writeValidation(output_dir + "/validation_free.csv", id.setups[0], yoke.rate_hz);
    writeValidation(output_dir + "/validation_blocked.csv", id.setups[1], yoke.rate_hz);
    {
      std::ofstream o(output_dir + "/report.txt");
      o << "yoke_identify: " << yoke_name << ", seed " << seed << ", identified in " << identify_s << " s\n";
      o << "fit: " << id.dynamic.report << "\nreduced chi2 " << id.dynamic.reduced_chi2 << "\n";
      for (const auto& sr : id.setups) {
        o << (sr.setup == ay::IdentSetup::kFree ? "free" : "blocked") << " validation fit %:";
        for (double f : sr.fit_percent) o << ' ' << f;
        o << "  VAF %:";
        for (double f : sr.vaf) o << ' ' << f;
        o << '\n';
      }
      for (const auto& cv : verdict.controllers) {
        o << "controller " << cv.file << ": safe Ja (configured plant) " << cv.safe_Ja_configured << ", identified "
          << cv.safe_Ja_nominal << ", worst over the box " << cv.safe_Ja_worst << " kg.m^2\n";
      }
      o << "verdict:\n";
      for (const auto& l : verdict.lines) o << "  " << l << '\n';
    }
    std::printf("identified in %.3f s: k %.1f [%.1f, %.1f]  f %.3f [%.3f, %.3f]  Jm %.4f [%.4f, %.4f]  Jy %.5f [%.5f, %.5f]\n"
                "  Coulomb %.3f [%.3f, %.3f] N.m  offset %.3f [%.3f, %.3f] N.m  kt %.4f [%.4f, %.4f] N.m/A\n",
                identify_s, id.k.value, id.k.low, id.k.high, id.f.value, id.f.low, id.f.high, id.Jm.value, id.Jm.low,
                id.Jm.high, id.Jy.value, id.Jy.low, id.Jy.high, id.coulomb_friction.value, id.coulomb_friction.low,
                id.coulomb_friction.high, id.torque_offset.value, id.torque_offset.low, id.torque_offset.high,
                id.motor_kt.value, id.motor_kt.low, id.motor_kt.high);
    for (const auto& l : verdict.lines) std::printf("verdict: %s\n", l.c_str());
    std::printf("wrote %s/plant.yaml, report.txt, frf_*.csv, validation_*.csv\n", output_dir.c_str());
    if (!no_plot) {
      const std::string script = pkg + "/scripts/plot_identify.py";
      if (fs::exists(script)) {
        const std::string cmd = "python3 '" + script + "' '" + output_dir + "'";
        if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "warning: %s failed (no matplotlib?)\n", cmd.c_str());
      }
    }
    return verdict.all_hold ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "yoke_identify: %s\n", e.what());
    return 1;
  }
}
