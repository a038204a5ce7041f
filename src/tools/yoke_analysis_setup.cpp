// Configuration loading and output helpers shared by the yoke_analysis subcommands.
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "active_yoke/core/config/plant_overlay.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace fs = std::filesystem;

void addCommonOptions(CLI::App& sub, CommonOptions& o) {
  sub.add_option("--config", o.config, "yoke config YAML (default: <package>/config/yoke.yaml)");
  sub.add_option("--controller", o.controller,
                 "inner controller YAML (default: <package>/config/controllers/pd.yaml)");
  sub.add_option("--rate", o.rate_hz, "loop rate [Hz] (default: rate_hz of the yoke config)");
  sub.add_option("--delay-samples", o.delay_samples, "command delay: C_m from sample k acts from k + d [samples]")
      ->capture_default_str();
  sub.add_flag("--json", o.json, "print one JSON object instead of a table");
  sub.add_option("--csv", o.csv, "write the curve to this CSV file");
  sub.add_option("--compensate-yoke", o.compensate,
                 "on/off: yoke-inertia and friction compensation of the outer loop (default: "
                 "admittance.compensate_yoke of the yoke config); with it every Ja is the felt inertia");
  sub.add_option("--plant-overlay", o.plant_overlay,
                 "an identified plant.yaml (yoke_identify / identify.launch) loaded over the config's plant, as the "
                 "nodes' plant_overlay does: the analysis (and the compensation it models) on the identified yoke");
}

namespace {
// admittance.compensate_yoke of the yoke config.
bool configCompensation(const ay::YokeConfig& yoke) { return yoke.compensate_yoke; }

// The package root: above the current directory first (a run from the source tree), then above the
// executable (the build tree lives inside the source tree); no compile-time path is baked in.
std::string packageRoot(const char* argv0) {
  std::error_code ec;
  if (auto root = ay::findPackageRoot(fs::current_path(ec).string())) return *root;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::path(argv0);
  if (auto root = ay::findPackageRoot(exe.string())) return *root;
  return "";
}
}  // namespace

const char* jaKind(const ay::YokeLoopSpec& spec) { return spec.compensation_Jy > 0 ? "felt" : "internal"; }

ay::InnerControllerModel innerModel(const ay::ControllerConfig& c) {
  ay::InnerControllerModel m;
  m.type = c.type == ay::ControllerConfig::Type::kPd ? ay::InnerControllerModel::Type::kPd
                                                      : ay::InnerControllerModel::Type::kStateSpace;
  m.pd = c.pd;
  m.state_space = c.state_space;
  return m;
}

Setup loadSetup(const CommonOptions& o, const char* argv0) {
  Setup s;
  s.package_root = packageRoot(argv0);
  auto fromPackage = [&](const std::string& given, const char* rel, const char* option) {
    if (!given.empty()) return given;
    if (s.package_root.empty())
      throw ay::ConfigError(std::string("no config/yoke.yaml found above the working directory or the executable: "
                                        "pass ") + option);
    return (fs::path(s.package_root) / rel).string();
  };
  s.config_path = fromPackage(o.config, "config/yoke.yaml", "--config");
  s.controller_path = fromPackage(o.controller, "config/controllers/pd.yaml", "--controller");
  s.yoke = ay::loadYokeConfig(s.config_path);
  if (!o.plant_overlay.empty()) s.yoke = ay::applyPlantOverlay(s.yoke, o.plant_overlay, &s.overlay_summary);
  s.controller = ay::loadControllerConfig(s.controller_path);
  if (o.rate_hz != 0.0) s.yoke.rate_hz = requirePositive("--rate", o.rate_hz, "Hz");
  if (o.delay_samples < 0 || o.delay_samples > 100) {
    throw ay::ConfigError("--delay-samples = " + std::to_string(o.delay_samples) +
                          ": must be an integer in [0, 100] [samples]");
  }
  s.spec.plant = s.yoke.plant;
  s.spec.admittance = s.yoke.admittance;
  s.spec.controller = innerModel(s.controller);
  s.spec.sample_time = s.yoke.samplePeriod();
  s.spec.command_delay = o.delay_samples;
  bool compensate = configCompensation(s.yoke);
  if (o.compensate == "on") {
    compensate = true;
  } else if (o.compensate == "off") {
    compensate = false;
  } else if (!o.compensate.empty()) {
    throw ay::ConfigError("--compensate-yoke = '" + o.compensate + "': must be 'on' or 'off'");
  }
  s.spec = ay::withYokeCompensation(s.spec, compensate);
  try {
    ay::validate(s.spec);
  } catch (const std::invalid_argument& e) {
    throw ay::ConfigError(s.controller_path + ": " + e.what());
  }
  return s;
}

ay::LoopDomain parseDomain(const std::string& option, const std::string& value) {
  if (value == "continuous") return ay::LoopDomain::kContinuous;
  if (value == "discrete") return ay::LoopDomain::kDiscrete;
  throw ay::ConfigError(option + " = '" + value + "': must be 'continuous' or 'discrete'");
}

const char* domainName(ay::LoopDomain d) { return d == ay::LoopDomain::kContinuous ? "continuous" : "discrete"; }

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double requirePositive(const std::string& option, double v, const char* unit) {
  if (!(std::isfinite(v) && v > 0.0))
    throw ay::ConfigError(option + " = " + formatNumber(v) + ": must be a finite number > 0 [" + unit + "]");
  return v;
}

double requireNonNegative(const std::string& option, double v, const char* unit) {
  if (!(std::isfinite(v) && v >= 0.0))
    throw ay::ConfigError(option + " = " + formatNumber(v) + ": must be a finite number >= 0 [" + unit + "]");
  return v;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json describe(const Setup& s, const char* subcommand) {
  nlohmann::json j;
  j["subcommand"] = subcommand;
  j["controller"] = s.controller.name;
  j["controller_file"] = s.controller_path;
  j["config_file"] = s.config_path;
  if (!s.overlay_summary.empty()) j["plant_overlay"] = s.overlay_summary;
  j["rate_hz"] = s.yoke.rate_hz;
  j["delay_samples"] = s.spec.command_delay;
  j["plant"] = {{"k", s.spec.plant.k}, {"f", s.spec.plant.f}, {"Jm", s.spec.plant.Jm}, {"Jy", s.spec.plant.Jy}};
  j["compensate_yoke"] = s.spec.compensation_Jy > 0;
  j["compensation"] = {{"Jy", s.spec.compensation_Jy}, {"lead_s", s.spec.compensation_lead}};
  j["Ja_kind"] = jaKind(s.spec);  // every Ja of this answer: "felt" (compensated) or "internal" (the model's)
  return j;
}

std::FILE* openCsv(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("--csv: cannot write " + path);
  return f;
}

void closeCsv(std::FILE* f, const std::string& path) {
  if (std::fclose(f) != 0) throw std::runtime_error("--csv: error while writing " + path);
}

}  // namespace yoke_analysis
