// yoke_analysis synth: structured H-infinity synthesis of the 2nd-order inner controller (synthesize(), paper
// sec. 4), written as a controller YAML the controller node and yoke_sim load (writeControllerYaml()), then
// re-loaded through the runtime loader and analysed: robust margins in both domains at Ja0 = 1 and 0.1 kg.m^2.
// `synth --seed 1 --starts 8 --out config/controllers/hinf.yaml` regenerates the shipped file.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/synth.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace {
namespace fs = std::filesystem;

struct SynthCliOptions {
  CommonOptions common;
  std::string weights;  // empty = <package>/config/synth_weights.yaml
  std::string out;
  std::string name = "hinf";
  long long seed = 1;
  int starts = ay::SynthOptions{}.starts;
  int max_evals = ay::SynthOptions{}.max_evals;
};

// The weights file as written into the provenance: relative to the package when inside it, so the shipped
// file does not depend on where the repository is checked out.
std::string displayPath(const std::string& path, const std::string& root) {
  if (root.empty()) return path;
  std::error_code ec;
  const fs::path rel = fs::relative(fs::weakly_canonical(path, ec), fs::weakly_canonical(root, ec), ec);
  if (ec || rel.empty() || *rel.begin() == "..") return path;
  return rel.generic_string();
}

int run(const SynthCliOptions& o, const char* argv0) {
  if (o.out.empty()) throw ay::ConfigError("--out: required (the controller YAML to write)");
  Setup s = loadSetup(o.common, argv0);
  if (!o.common.csv.empty()) throw ay::ConfigError("--csv: synth has no curve (use margin --csv on the result)");
  std::string weights_path = o.weights;
  if (weights_path.empty()) {
    if (s.package_root.empty()) throw ay::ConfigError("no package root found: pass --weights");
    weights_path = (fs::path(s.package_root) / "config/synth_weights.yaml").string();
  }
  if (o.seed < 0 || o.seed > 0xffffffffLL)
    throw ay::ConfigError("--seed = " + std::to_string(o.seed) + ": must be an integer in [0, 4294967295]");
  ay::SynthOptions so;
  so.seed = static_cast<std::uint32_t>(o.seed);
  so.starts = o.starts;
  so.max_evals = o.max_evals;
  so.rate_hz = s.yoke.rate_hz;
  so.delay_samples = s.spec.command_delay;
  so.plant = s.yoke.plant;
  if (s.controller.type == ay::ControllerConfig::Type::kPd) so.pd = s.controller.pd;  // the start point
  try {
    ay::validate(so);
  } catch (const std::invalid_argument& e) {
    throw ay::ConfigError(e.what());
  }
  const ay::SynthWeights weights = ay::loadSynthWeights(weights_path);
  const ay::SynthResult r = ay::synthesize(weights, so);

  std::ostringstream prov;
  prov << "Structured H-infinity inner controller (paper sec. 4) synthesized by active_yoke synthesize()\nfrom "
       << displayPath(weights_path, s.package_root) << ", seed " << so.seed << ", " << so.starts
       << " random starts + PD start; gamma = " << r.gamma << " (paper: 1.09).";
  ay::writeControllerYaml(r, o.out, prov.str(), o.name);

  // Analyse what the runtime will load, not the in-memory result.
  const ay::ControllerConfig written = ay::loadControllerConfig(o.out);
  nlohmann::json margins = nlohmann::json::array();
  for (double Ja0 : {1.0, 0.1}) {
    for (ay::LoopDomain d : {ay::LoopDomain::kContinuous, ay::LoopDomain::kDiscrete}) {
      ay::YokeLoopSpec spec = s.spec;
      spec.controller = innerModel(written);
      spec.admittance.Ja = Ja0;
      const ay::MarginResult m = ay::yokeMargin(spec, d);
      margins.push_back({{"Ja0", Ja0},
                         {"Jy", spec.plant.Jy},
                         {"domain", domainName(d)},
                         {"nominal_stable", m.nominal_stable},
                         {"margin", number(m.margin)},
                         {"delta_Jp", m.worst_dJp},
                         {"delta_Ja", m.worst_dJa},
                         {"omega_rad_s", m.crossing_frequency}});
    }
  }
  if (o.common.json) {
    nlohmann::json j = describe(s, "synth");
    j["out"] = o.out;
    j["weights_file"] = weights_path;
    j["weights"] = {{"wn", weights.wn},         {"zeta", weights.zeta},       {"eps", weights.eps},
                    {"w2_corner", weights.w2_corner}, {"w2_gain", weights.w2_gain}, {"w2_high", weights.w2_high}};
    j["seed"] = so.seed;
    j["starts"] = so.starts;
    j["gamma"] = r.gamma;
    j["peak_frequency_rad_s"] = number(r.peak_frequency);
    j["gamma_pd"] = r.gamma_pd;
    j["start_gammas"] = r.start_gammas;
    j["best_start"] = r.best_start;
    j["stable_continuous"] = r.stable_continuous;
    j["spectral_abscissa"] = r.spectral_abscissa;
    j["stable_discrete"] = r.stable_discrete;
    j["spectral_radius"] = r.spectral_radius;
    j["a0"] = r.a0;
    j["a1"] = r.a1;
    j["seconds"] = r.seconds;
    j["margins"] = margins;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("structured H-infinity synthesis: seed %u, %d random starts + PD start, %.1f s\n", so.seed, so.starts,
              r.seconds);
  std::printf("gamma                 : %.6g at %g rad/s (PD start: %.6g)\n", r.gamma, r.peak_frequency, r.gamma_pd);
  std::printf("nominal loop          : continuous spectral abscissa %.6g 1/s (%s), sampled spectral radius %.6g (%s)\n",
              r.spectral_abscissa, r.stable_continuous ? "stable" : "UNSTABLE", r.spectral_radius,
              r.stable_discrete ? "stable" : "UNSTABLE");
  std::printf("written               : %s\n", o.out.c_str());
  std::printf("%8s %8s %-11s %10s %10s %10s %12s\n", "Ja0", "Jy", "domain", "margin", "dJp", "dJa", "omega rad/s");
  for (const auto& m : margins) {
    const double margin = m["margin"].is_null() ? INFINITY : m["margin"].get<double>();
    std::printf("%8g %8g %-11s %10.5g %10.4g %10.4g %12.6g%s\n", m["Ja0"].get<double>(), m["Jy"].get<double>(),
                m["domain"].get<std::string>().c_str(), margin, m["delta_Jp"].get<double>(),
                m["delta_Ja"].get<double>(), m["omega_rad_s"].get<double>(),
                m["nominal_stable"].get<bool>() ? "" : "  (nominal loop UNSTABLE)");
  }
  return 0;
}

}  // namespace

void addSynth(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new SynthCliOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand("synth", "structured H-infinity synthesis -> controller YAML, with margins");
  addCommonOptions(*sub, o->common);
  sub->add_option("--weights", o->weights, "weights YAML (default: <package>/config/synth_weights.yaml)");
  sub->add_option("--seed", o->seed, "random-start seed [-]")->capture_default_str();
  sub->add_option("--starts", o->starts, "random starts in addition to the PD start [-]")->capture_default_str();
  sub->add_option("--max-evals", o->max_evals, "objective evaluations per local run [-]")->capture_default_str();
  sub->add_option("--name", o->name, "controller name written into the YAML")->capture_default_str();
  sub->add_option("--out", o->out, "controller YAML to write")->required();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
