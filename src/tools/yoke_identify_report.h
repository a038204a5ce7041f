// The identification's outputs (issue 19), shared by the tool yoke_identify (core simulator) and the identify
// node (through the suite): DIR/plant.yaml (plant:, intervals:, verdict:), report.txt, frf_*.csv,
// validation_*.csv and, with python3 + matplotlib, identify.png (scripts/plot_identify.py).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
#include "active_yoke/core/identify/identification.h"
#include "yoke_identify_verdict.h"

namespace active_yoke {

struct IdentifyReportInfo {
  std::string producer;      // "yoke_identify" or "the identify node"
  std::string yoke;          // pilot | copilot
  std::string config_file;   // the yoke config the analysis used
  std::string run_note;      // one line: the seed, or the backend and the session bag
  double identify_seconds = 0.0;  // CPU of identifyPlant [s]
};

// Every .yaml of `dir`, sorted by name (throws ConfigError on a bad one).
std::vector<std::pair<std::string, ControllerConfig>> loadControllerDirectory(const std::string& dir);

// Writes the files above into `dir` (created). Throws std::runtime_error when a file cannot be written.
void writeIdentifyReport(const std::string& dir, const YokeConfig& yoke, const IdentifiedPlant& id,
                         const RobustnessVerdict& verdict, const IdentifyReportInfo& info);

// One line with the values and intervals, for the console.
std::string identifiedSummary(const IdentifiedPlant& id);

// Runs <package>/scripts/plot_identify.py on `dir` when it exists; false (and a warning on stderr) when it fails.
bool plotIdentifyReport(const std::string& package_dir, const std::string& dir);

}  // namespace active_yoke
