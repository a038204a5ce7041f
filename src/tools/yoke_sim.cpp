// yoke_sim: runs one scenario (config/scenarios/*.yaml) in closed loop without ROS, with the bench's safety
// monitor in the loop (core MonitoredSimulation: a trip cuts the drive from the next cycle on, the run goes
// on to the end unless --stop-on-trip; --no-monitor runs the bare loop), writes a CSV log and prints a
// summary. Exit codes: 0 done, 1 configuration error (the loader's message is printed), 2 the run diverged
// and --fail-on-diverge was given, 3 the monitor tripped and --fail-on-trip was given (2 wins over 3).
//
// The default yoke config is <package>/config/yoke.yaml, the package being the nearest directory at or above
// the scenario file that holds config/yoke.yaml, else the nearest one above this executable (the build tree
// lives inside the source tree), so no compile-time path is baked in.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/sim/monitored_simulation.h"
#include "active_yoke/core/sim/simulator.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;

namespace {

struct Options {
  std::string scenario;
  std::string config;
  std::string csv;
  std::string controller;
  std::string compensate;  // "on" / "off" / "" (= the scenario's yoke_overrides, else the yoke config's)
  std::optional<double> duration, Ja, Da, Ka;
  std::optional<long long> seed;
  double divergence_bound = ay::SimulatorConfig{}.divergence_bound_rad;
  bool fail_on_diverge = false;
  bool no_monitor = false;
  bool stop_on_trip = false;
  bool fail_on_trip = false;
  double sustained_saturation = ay::OscillationVerdictConfig{}.sustained_saturation_time;
};

std::string defaultYokeConfig(const std::string& scenario, const char* argv0) {
  if (auto root = ay::findPackageRoot(scenario)) return (fs::path(*root) / "config" / "yoke.yaml").string();
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::path(argv0);
  if (auto root = ay::findPackageRoot(exe.string())) return (fs::path(*root) / "config" / "yoke.yaml").string();
  throw ay::ConfigError("no config/yoke.yaml found above " + scenario + " or above the executable: pass --config");
}

void writeCsv(const std::string& path, const ay::MonitoredRun& run) {
  const std::vector<ay::SimSample>& samples = run.samples;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  // The first seven columns are a fixed contract (scripts/plot_csv.py and other tools read them by name).
  std::fprintf(f, "t,theta_y,theta_m,theta_ref,torque_measured,torque_command,motor_current,pilot_torque,"
                  "torque_applied,saturated,tripped,monitor_reason\n");
  // tripped: 1 from the trip sample on; monitor_reason: the latched TripReason code (msg/SafetyState.msg
  // REASON_*), 0 before the trip.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const ay::SimSample& s = samples[i];
    const bool tripped = run.trip.tripped && i >= run.trip.index;
    std::fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%d\n", s.t, s.theta_y, s.theta_m,
                 s.theta_ref, s.torque_measured, s.torque_command, s.motor_current, s.pilot_torque, s.torque_applied,
                 s.saturated ? 1 : 0, tripped ? 1 : 0, tripped ? static_cast<int>(run.trip.reason) : 0);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("error while writing " + path);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Closed-loop simulation of the active yoke for one scenario file (no ROS needed)."};
  app.add_option("scenario", o.scenario, "scenario YAML, e.g. config/scenarios/free_step.yaml")->required();
  app.add_option("--config", o.config, "yoke config YAML (default: <package>/config/yoke.yaml)");
  app.add_option("--csv", o.csv, "write the time series to this CSV file");
  app.add_option("--duration", o.duration, "override the scenario duration [s]");
  app.add_option("--seed", o.seed, "override the sensor-noise seed [-]");
  app.add_option("--controller", o.controller, "controller YAML replacing the scenario's");
  app.add_option("--compensate-yoke", o.compensate,
                 "on: every Ja is the felt inertia (yoke compensation); off: Ja is the admittance model's (the "
                 "paper's setting); default: the scenario's yoke_overrides, else admittance.compensate_yoke")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--Ja", o.Ja, "override the apparent inertia [kg.m^2] (felt with yoke compensation)");
  app.add_option("--Da", o.Da, "override the apparent damping [N.m.s/rad]");
  app.add_option("--Ka", o.Ka, "override the apparent stiffness [N.m/rad]");
  app.add_option("--divergence-bound", o.divergence_bound, "|theta_y| counted as diverged, stops the run [rad]");
  app.add_flag("--fail-on-diverge", o.fail_on_diverge, "exit with status 2 when the run diverged");
  app.add_flag("--no-monitor", o.no_monitor, "run without the safety monitor (the bare loop, never cut)");
  app.add_flag("--stop-on-trip", o.stop_on_trip, "end the run at the monitor trip instead of running on cut");
  app.add_flag("--fail-on-trip", o.fail_on_trip, "exit with status 3 when the monitor tripped");
  app.add_option("--sustained-saturation", o.sustained_saturation,
                 "a saturated stretch this long counts as oscillating [s]");
  CLI11_PARSE(app, argc, argv);

  ay::ScenarioConfig scenario;
  ay::YokeConfig yoke;
  ay::ControllerConfig controller;
  std::unique_ptr<ay::PositionController> inner;
  try {
    scenario = ay::loadScenarioConfig(o.scenario);
    controller = o.controller.empty() ? scenario.controller : ay::loadControllerConfig(o.controller);
    const std::string config_path = o.config.empty() ? defaultYokeConfig(o.scenario, argv[0]) : o.config;
    if (!o.compensate.empty()) scenario.yoke_overrides.compensate_yoke = o.compensate == "on";
    yoke = ay::applyOverrides(ay::loadYokeConfig(config_path), scenario.yoke_overrides, o.scenario);
    if (o.Ja) scenario.admittance.Ja = *o.Ja;
    if (o.Da) scenario.admittance.Da = *o.Da;
    if (o.Ka) scenario.admittance.Ka = *o.Ka;
    if (auto why = ay::checkAdmittance(scenario.admittance, yoke.admittance_limits)) {
      throw ay::ConfigError(o.scenario + ": admittance." + *why + " (admittance_limits of " + config_path + ")");
    }
    if (o.duration) {
      if (!(std::isfinite(*o.duration) && *o.duration > 0.0)) {
        throw ay::ConfigError("--duration = " + std::to_string(*o.duration) + ": must be a finite number > 0 [s]");
      }
      scenario.duration = *o.duration;
    }
    if (o.seed) {
      if (*o.seed < 0) throw ay::ConfigError("--seed = " + std::to_string(*o.seed) + ": must be an integer >= 0");
      scenario.sensors.seed = static_cast<std::uint64_t>(*o.seed);
    }
    inner = ay::makeController(controller, yoke.samplePeriod());
  } catch (const ay::ConfigError& e) {
    std::cerr << "yoke_sim: configuration error: " << e.what() << "\n";
    return 1;
  }

  ay::SimulatorConfig sim_config;
  sim_config.plant = ay::makePlantSimConfig(yoke, scenario.sensors);
  sim_config.control = ay::makeControlLawConfig(yoke);
  sim_config.divergence_bound_rad = o.divergence_bound;
  ay::MonitoredSimConfig mon_config;
  mon_config.monitor_enabled = !o.no_monitor;
  mon_config.stop_on_trip = o.stop_on_trip;
  ay::OscillationVerdictConfig verdict_config;
  ay::MonitoredRun run;
  try {
    mon_config.monitor = ay::makeSafetyMonitorConfig(yoke.safety, yoke.samplePeriod());
    verdict_config.detector = mon_config.monitor.oscillation;
    verdict_config.sustained_saturation_time = o.sustained_saturation;
    ay::judgeOscillation({}, 0, verdict_config);  // validates the settings before a long run
    ay::Simulator sim(sim_config, scenario.pilot, std::move(inner), scenario.admittance);
    sim.control().setAdmittanceMode(scenario.admittance_mode);
    sim.setExternalTorque(scenario.external_torque);
    ay::MonitoredSimulation monitored(sim, mon_config);
    run = monitored.run(scenario.duration);
  } catch (const std::invalid_argument& e) {  // a combination the loader cannot see (e.g. a bad divergence bound)
    std::cerr << "yoke_sim: configuration error: " << e.what() << "\n";
    return 1;
  }
  const std::vector<ay::SimSample>& samples = run.samples;
  if (!o.csv.empty()) {
    try {
      writeCsv(o.csv, run);
    } catch (const std::exception& e) {
      std::cerr << "yoke_sim: " << e.what() << "\n";
      return 1;
    }
  }

  const ay::SimSummary s =
      ay::summarize(samples, scenario.expected_final_theta_y, sim_config.divergence_bound_rad);
  const double t_end = samples.empty() ? 0.0 : samples.back().t;
  std::printf("scenario            : %s (controller %s; Ja %g kg.m^2 %s, Da %g N.m.s/rad, Ka %g N.m/rad)\n",
              scenario.name.c_str(), controller.name.c_str(), scenario.admittance.Ja,
              yoke.compensate_yoke ? "felt (yoke compensation on)"
                                   : "of the admittance model (yoke compensation off: the pilot feels Ja + Jy)",
              scenario.admittance.Da, scenario.admittance.Ka);
  std::printf("simulated           : %.3f s of %.3f s at %g Hz\n", t_end, scenario.duration, yoke.rate_hz);
  std::printf("peak |theta_y|      : %.6g rad\n", s.peak_abs_theta_y);
  if (s.rise_time >= 0.0) {
    std::printf("rise time (10-90 %%) : %.4g s\n", s.rise_time);
  } else {
    std::printf("rise time (10-90 %%) : undefined\n");
  }
  std::printf("final theta_y       : %.6g rad (mean of the last 5 %%)\n", s.final_theta_y);
  if (std::isfinite(scenario.expected_final_theta_y)) {
    std::printf("steady-state error  : %.6g rad (expected %g rad)\n", s.steady_state_error,
                scenario.expected_final_theta_y);
  } else {
    std::printf("steady-state error  : n/a (no expected_final_theta_y)\n");
  }
  std::printf("peak |current|      : %.4g A (limits: peak %g A, continuous %g A)%s\n", s.peak_abs_current,
              yoke.safety.peak_current, yoke.safety.continuous_current,
              s.peak_abs_current > yoke.safety.peak_current ? "  ABOVE PEAK LIMIT" : "");
  const ay::MonitorTrip& trip = run.trip;
  if (o.no_monitor) {
    std::printf("monitor             : disabled (--no-monitor)\n");
  } else if (trip.tripped) {
    std::printf("monitor trip        : t = %.4f s (cycle %llu), %s: %s\n", trip.time,
                static_cast<unsigned long long>(trip.cycle), ay::tripReasonName(trip.reason), trip.detail.c_str());
    std::printf("                      drive cut from the next cycle on; %s\n",
                o.stop_on_trip ? "run stopped (--stop-on-trip)" : "run continued to the end");
  } else {
    std::printf("monitor trip        : none\n");
  }
  const ay::SaturationStats sat = ay::saturationStats(samples, yoke.samplePeriod());
  std::printf("saturation          : %.2f %% of cycles at the %g N.m clamp; longest run %.3f s", 100.0 * sat.fraction,
              yoke.torque_limit, sat.longest_run);
  if (sat.cycles > 0) std::printf(" from t = %.3f s", sat.longest_run_start);
  std::printf("\n");
  // After a drive cut the free yoke is no longer the control loop's doing: judge up to the trip sample.
  const std::size_t judged = trip.tripped ? trip.index + 1 : samples.size();
  const ay::OscillationVerdict osc = ay::judgeOscillation(samples, judged, verdict_config);
  char buf[160];
  std::string why;
  auto add = [&why](const char* text) { why += (why.empty() ? "" : ", ") + std::string(text); };
  if (osc.detector_tripped) {
    std::snprintf(buf, sizeof buf, "band detector from t = %.3f s", osc.detector_time);
    add(buf);
  }
  if (osc.sustained_saturation) {
    std::snprintf(buf, sizeof buf, "saturated for >= %g s", verdict_config.sustained_saturation_time);
    add(buf);
  }
  if (osc.growing_swings) {
    std::snprintf(buf, sizeof buf, "%d growing C_m swings beyond %g N.m by t = %.3f s", verdict_config.growing_swings,
                  verdict_config.swing_min_torque, osc.swings_time);
    add(buf);
  }
  std::snprintf(buf, sizeof buf, "band detector peak level %.3g (1 = trip)", osc.peak_level);
  add(buf);
  if (trip.tripped) add("judged up to the trip");
  std::printf("oscillating         : %s (%s)\n", osc.oscillating ? "yes" : "no", why.c_str());
  std::printf("diverged            : %s\n", s.diverged ? "yes" : "no");
  if (!o.csv.empty()) std::printf("csv                 : %s (%zu rows)\n", o.csv.c_str(), samples.size());
  if (s.diverged && o.fail_on_diverge) return 2;
  return (trip.tripped && o.fail_on_trip) ? 3 : 0;
}
