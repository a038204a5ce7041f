// Shared pieces of the yoke_analysis tool (src/tools/yoke_analysis*.cpp): the options every subcommand takes,
// the loaded configuration turned into the library's YokeLoopSpec, and small output helpers. The analysis
// itself lives in active_yoke_robust; this tool only wires configuration to it and prints the results.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/robust/yoke_loop.h"

namespace CLI {
class App;
}

namespace yoke_analysis {

namespace ay = active_yoke;

// Options shared by every subcommand (added to each by addCommonOptions()).
struct CommonOptions {
  std::string config;       // yoke config YAML; empty = <package>/config/yoke.yaml
  std::string controller;   // controller YAML; empty = <package>/config/controllers/pd.yaml
  double rate_hz = 0.0;     // loop rate [Hz]; 0 = from the yoke config
  int delay_samples = 1;    // command delay d [samples]
  bool json = false;        // one JSON object on stdout instead of a table
  std::string csv;          // the curve of the subcommand goes to this file
  std::string compensate;   // "on" / "off" / "" (= admittance.compensate_yoke of the yoke config)
  std::string plant_overlay;  // an identified plant.yaml (yoke_identify, issue 19) over the config's plant; "" = none
};
void addCommonOptions(CLI::App& sub, CommonOptions& o);

// Everything a subcommand needs, loaded and checked (throws ay::ConfigError with the loader's message).
struct Setup {
  std::string package_root;     // directory holding config/yoke.yaml ("" if none was found)
  std::string config_path, controller_path;
  std::string overlay_summary;  // what --plant-overlay changed ("" without one)
  ay::YokeConfig yoke;
  ay::ControllerConfig controller;
  ay::YokeLoopSpec spec;        // plant, admittance (config start-up values), controller, T, d
};
Setup loadSetup(const CommonOptions& o, const char* argv0);

// "felt" when the spec compensates the yoke (Ja is what the pilot feels), else "internal" (Ja is the admittance
// model's, the pilot feels about Ja + Jy), for every message and JSON answer that prints a Ja.
const char* jaKind(const ay::YokeLoopSpec& spec);

// Thin adapter: the loader's ControllerConfig as the analysis' InnerControllerModel (same fields).
ay::InnerControllerModel innerModel(const ay::ControllerConfig& c);

// "continuous" / "discrete" (throws ay::ConfigError naming the option otherwise).
ay::LoopDomain parseDomain(const std::string& option, const std::string& value);
const char* domainName(ay::LoopDomain d);

// A number as the messages print it ("-1", "0.03"), not std::to_string's "-1.000000".
std::string formatNumber(double v);

// Range checks that throw ay::ConfigError "<option> = <value>: must be ...".
double requirePositive(const std::string& option, double v, const char* unit);
double requireNonNegative(const std::string& option, double v, const char* unit);

// JSON number that keeps +inf visible: finite -> number, otherwise null (JSON has no infinity).
nlohmann::json number(double v);
// Common header fields of every JSON answer.
nlohmann::json describe(const Setup& s, const char* subcommand);

// Opens a CSV file for writing (throws std::runtime_error naming the path).
std::FILE* openCsv(const std::string& path);
void closeCsv(std::FILE* f, const std::string& path);

// The subcommands: each adds itself to `app`; its callback runs the analysis and stores the exit code.
// Errors are thrown (ay::ConfigError, std::invalid_argument) and reported by main() with exit code 1.
void addFreqresp(CLI::App& app, const char* argv0, int* exit_code);
void addMargin(CLI::App& app, const char* argv0, int* exit_code);
void addJaLimit(CLI::App& app, const char* argv0, int* exit_code);
void addSynth(CLI::App& app, const char* argv0, int* exit_code);
void addControllerInfo(CLI::App& app, const char* argv0, int* exit_code);
void addTradeoff(CLI::App& app, const char* argv0, int* exit_code);
void addModes(CLI::App& app, const char* argv0, int* exit_code);

}  // namespace yoke_analysis
