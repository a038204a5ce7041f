// yoke_analysis synth: structured H-infinity synthesis of the 2nd-order inner controller (synthesize(), paper
// sec. 4), written as a controller YAML the controller node and yoke_sim load (writeControllerYaml()), then
// re-loaded through the runtime loader and analysed: robust margins in both domains at Ja0 = 1 and 0.1 kg.m^2.
// `synth --objective mixed-sensitivity --seed 1 --starts 8 --name hinf_mixsens --out config/controllers/hinf_mixsens.yaml`
// regenerates the mixed-sensitivity design; the README gives the felt-objective command of the shipped hinf.yaml.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/admittance_response.h"
#include "active_yoke/core/robust/felt_synth.h"
#include "active_yoke/core/robust/ja_limit.h"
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
  std::string objective = "felt";
  ay::FeltSynthOptions felt;
  std::optional<double> Jp_max, Dp_min, Dp_max, Kp_max;
};

// Felt error band, margins and Ja limit of a controller: what the felt objective claims, checked with the full
// tools (margins by mu in the continuous domain and by the box search in the discrete one, jaLimit on the whole
// envelope box, the bands on a 600-point grid).
nlohmann::json feltClaims(const ay::YokeLoopSpec& base, const ay::InnerControllerModel& K, const ay::FeltSynthOptions& fo) {
  ay::YokeLoopSpec spec = base;
  spec.controller = K;
  spec = ay::withYokeCompensation(spec, base.compensation_Jy > 0);
  spec.admittance = fo.target;
  std::vector<double> omega;
  for (int i = 0; i < 600; ++i) omega.push_back(0.1 * std::pow(3e4, i / 599.0));
  const ay::AdmittanceResponse fr = ay::admittanceResponse(spec, omega, ay::LoopDomain::kDiscrete, fo.target.Ja);
  nlohmann::json j;
  j["band_ratio_rad_s"] = fr.bands.ratio_band;
  j["band_db_rad_s"] = fr.bands.db_band;
  j["loop_stable"] = fr.closed_stable;
  j["margins"] = nlohmann::json::array();
  bool met = true;
  for (double Ja0 : fo.margin_Ja0) {
    for (ay::LoopDomain d : {ay::LoopDomain::kContinuous, ay::LoopDomain::kDiscrete}) {
      ay::YokeLoopSpec m = spec;
      m.admittance.Ja = Ja0;
      const ay::MarginResult r = ay::yokeMargin(m, d);
      // The discrete box stops where an inertia would vanish: "no crossing inside it" meets any target below.
      const bool ok = r.nominal_stable && !(r.margin < fo.margin_target);
      met = met && ok;
      j["margins"].push_back({{"Ja0", Ja0}, {"domain", domainName(d)}, {"margin", number(r.margin)},
                              {"nominal_stable", r.nominal_stable}, {"meets_target", ok}});
    }
  }
  ay::JaLimitOptions jo;
  const ay::JaLimitResult jl = ay::jaLimit(spec, fo.envelope, jo);
  j["ja_limit"] = {{"Ja_min", jl.Ja_min}, {"found", jl.found}, {"worst_Jp", jl.worst_Jp}, {"worst_Dp", jl.worst_Dp},
                   {"meets_target", jl.Ja_min <= fo.ja_limit_target}};
  met = met && jl.Ja_min <= fo.ja_limit_target;
  j["all_met"] = met;
  return j;
}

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
  ay::SynthResult r;
  std::ostringstream prov;
  nlohmann::json felt_json;
  ay::FeltSynthOptions fo = o.felt;
  if (o.objective == "felt") {
    fo.seed = so.seed;
    fo.starts = o.starts;
    const ay::PilotEnvelope& pe = s.yoke.pilot_envelope;
    fo.envelope.Jp_max = requireNonNegative("--Jp-max", o.Jp_max.value_or(pe.Jp_max), "kg.m^2");
    fo.envelope.Kp_max = requireNonNegative("--Kp-max", o.Kp_max.value_or(pe.Kp_max), "N.m/rad");
    fo.envelope.Dp_min = requireNonNegative("--Dp-min", o.Dp_min.value_or(pe.Dp_min), "N.m.s/rad");
    fo.envelope.Dp_max = requireNonNegative("--Dp-max", o.Dp_max.value_or(pe.Dp_max), "N.m.s/rad");
    try {
      ay::validate(fo);
    } catch (const std::invalid_argument& e) {
      throw ay::ConfigError(e.what());
    }
    const ay::StateSpace start = s.controller.type == ay::ControllerConfig::Type::kPd
                                     ? ay::pdCanonicalController(s.controller.pd)
                                     : ay::controllerContinuous(innerModel(s.controller));
    const ay::FeltSynthResult fr = ay::synthesizeFelt(s.spec, start, fo);
    r = ay::evaluateController(fr.controller, weights, so);
    prov << "Structured 2nd-order inner controller synthesized by active_yoke synthesizeFelt() on the paper's\n"
         << "trade-off: felt error max |felt/ref - 1| over [" << fo.omega_min << ", " << fo.omega_max
         << "] rad/s at Ja " << jaKind(s.spec) << " " << fo.target.Ja << " minimized (" << fr.error << ", start "
         << fr.error_start << ") subject to margin " << fo.margin_target << " at Ja0 1 and 0.1 and stability at Ja "
         << fo.ja_limit_target << " for the pilot envelope;\nsampled loop, yoke compensation "
         << (s.spec.compensation_Jy > 0 ? "on" : "off") << ", seed " << fo.seed << ", " << fo.starts
         << " random starts + start controller " << s.controller.name << ".";
    felt_json = {{"error", fr.error},
                 {"error_start", fr.error_start},
                 {"feasible", fr.feasible},
                 {"constraint_violation", fr.constraint_violation},
                 {"start_errors", fr.start_errors},
                 {"best_start", fr.best_start},
                 {"evaluations", fr.evaluations},
                 {"target", {{"Ja", fo.target.Ja}, {"Da", fo.target.Da}, {"Ka", fo.target.Ka}}},
                 {"omega_min", fo.omega_min},
                 {"omega_max", fo.omega_max},
                 {"margin_target", fo.margin_target},
                 {"ja_limit_target", fo.ja_limit_target},
                 {"envelope", {{"Jp_max", fo.envelope.Jp_max}, {"Kp_max", fo.envelope.Kp_max},
                               {"Dp_min", fo.envelope.Dp_min}, {"Dp_max", fo.envelope.Dp_max}}}};
  } else if (o.objective == "mixed-sensitivity") {
    r = ay::synthesize(weights, so);
    prov << "Structured H-infinity inner controller (paper sec. 4) synthesized by active_yoke synthesize()\nfrom "
         << displayPath(weights_path, s.package_root) << ", seed " << so.seed << ", " << so.starts
         << " random starts + PD start; gamma = " << r.gamma << " (paper: 1.09).";
  } else {
    throw ay::ConfigError("--objective = '" + o.objective + "': must be 'felt' or 'mixed-sensitivity'");
  }
  ay::writeControllerYaml(r, o.out, prov.str(), o.name);

  // Analyse what the runtime will load, not the in-memory result.
  const ay::ControllerConfig written = ay::loadControllerConfig(o.out);
  nlohmann::json margins = nlohmann::json::array();
  for (double Ja0 : {1.0, 0.1}) {
    for (ay::LoopDomain d : {ay::LoopDomain::kContinuous, ay::LoopDomain::kDiscrete}) {
      ay::YokeLoopSpec spec = s.spec;
      spec.controller = innerModel(written);
      spec = ay::withYokeCompensation(spec, s.spec.compensation_Jy > 0);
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
    j["objective"] = o.objective;
    if (o.objective == "felt") {
      j["felt"] = felt_json;
      j["claims"] = feltClaims(s.spec, innerModel(written), fo);
    }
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
  sub->add_option("--objective", o->objective,
                  "felt (the trade-off: felt error under margin and Ja-limit constraints, sampled loop) or "
                  "mixed-sensitivity (||[W1 S; W2 KS]||, sec. 4)")
      ->capture_default_str();
  sub->add_option("--Ja", o->felt.target.Ja, "felt: Ja of the error target (felt with compensation) [kg.m^2]")
      ->capture_default_str();
  sub->add_option("--Da", o->felt.target.Da, "felt: Da of the target [N.m.s/rad]")->capture_default_str();
  sub->add_option("--Ka", o->felt.target.Ka, "felt: Ka of the target [N.m/rad]")->capture_default_str();
  sub->add_option("--band-min", o->felt.omega_min, "felt: error band lower end [rad/s]")->capture_default_str();
  sub->add_option("--band-max", o->felt.omega_max, "felt: error band upper end [rad/s]")->capture_default_str();
  sub->add_option("--margin-target", o->felt.margin_target, "felt: required margin at Ja0 1 and 0.1 [-]")
      ->capture_default_str();
  sub->add_option("--ja-limit-target", o->felt.ja_limit_target,
                  "felt: loop stable at this Ja for every envelope pilot [kg.m^2]")
      ->capture_default_str();
  sub->add_option("--Jp-max", o->Jp_max, "felt: envelope Jp range [0, Jp_max] [kg.m^2] (default: pilot_envelope)");
  sub->add_option("--Kp-max", o->Kp_max, "felt: envelope Kp range [0, Kp_max] [N.m/rad] (default: pilot_envelope)");
  sub->add_option("--Dp-min", o->Dp_min, "felt: envelope Dp lower end [N.m.s/rad] (default: pilot_envelope)");
  sub->add_option("--Dp-max", o->Dp_max, "felt: envelope Dp upper end [N.m.s/rad] (default: pilot_envelope)");
  sub->add_option("--felt-max-evals", o->felt.max_evals, "felt: objective evaluations per local run [-]")
      ->capture_default_str();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
