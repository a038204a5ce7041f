// yoke_analysis tradeoff: the paper's performance/robustness trade-off made quantitative. For every design of
// the PD family (eq. (2) on a (Kp, Kv) grid), of the felt-objective H-infinity family (synthesizeFelt() with
// its error band's upper end swept, the knob that trades fidelity for robustness) and for named controller
// files (the shipped designs), on the sampled loop as run:
//   band      the felt 10 % complex-ratio band and the 1 dB band at Yref(--Ja, --Da, --Ka), as `freqresp
//             --domain discrete --w-min 0.1 --w-max 3000 --points 600` computes them
//   margins   discreteMargin() at each --margin-Ja0 (plant.Jy of the config), as `margin --domain discrete`
//   Ja limit  jaLimit() over the config's pilot envelope, as `ja-limit` with that envelope
// Each number is the same library call on the same spec as the single-purpose subcommand, so a point of the
// front can be checked by running that subcommand on the design (test_yoke_analysis does, point by point).
#include <cmath>
#include <cstdio>
#include <iostream>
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

struct TradeoffOptions {
  CommonOptions common;
  std::vector<double> kp{75.0, 150.0, 300.0, 600.0};  // PD family Kp [N.m/rad]
  std::vector<double> kv{2.4, 4.8, 9.6};             // PD family Kv [N.m.s/rad]
  std::vector<double> hinf_band_max;                 // felt-synth family: error band upper ends [rad/s]
  std::vector<std::string> designs;                  // controller YAMLs evaluated as they are
  std::vector<double> margin_Ja0{1.0, 0.1};          // [kg.m^2]
  double Ja = 0.1, Da = 0.44, Ka = 1.0;              // Yref of the band [SI]
  double margin_target = 0.5;                        // felt synth: required margin [-]
  double ja_limit_target = 0.06;                     // felt synth: required Ja limit [kg.m^2]
  long long seed = 1;
  int starts = 4;
};

struct Point {
  std::string family, label;
  double Kp = NAN, Kv = NAN, band_max = NAN;
  nlohmann::json extra = nlohmann::json::object();
  ay::InnerControllerModel controller;
};

nlohmann::json evaluate(const Setup& s, const TradeoffOptions& o, const ay::PilotEnvelopeBox& env, const Point& p) {
  ay::YokeLoopSpec spec = s.spec;
  spec.controller = p.controller;
  spec = ay::withYokeCompensation(spec, s.spec.compensation_Jy > 0);  // the lead follows the controller
  nlohmann::json j = {{"family", p.family}, {"label", p.label}};
  if (std::isfinite(p.Kp)) j["Kp"] = p.Kp;
  if (std::isfinite(p.Kv)) j["Kv"] = p.Kv;
  if (std::isfinite(p.band_max)) j["band_max"] = p.band_max;
  j.update(p.extra);
  j["compensation_lead_s"] = spec.compensation_lead;

  ay::YokeLoopSpec b = spec;
  b.admittance = {o.Ja, o.Da, o.Ka};
  std::vector<double> omega(600);
  for (int i = 0; i < 600; ++i) omega[i] = 0.1 * std::pow(3000.0 / 0.1, i / 599.0);
  const ay::AdmittanceResponse fr = ay::admittanceResponse(b, omega, ay::LoopDomain::kDiscrete, o.Ja);
  j["band_ratio_rad_s"] = fr.bands.ratio_band;
  j["band_db_rad_s"] = fr.bands.db_band;
  j["loop_stable"] = fr.closed_stable;

  j["margins"] = nlohmann::json::array();
  for (double Ja0 : o.margin_Ja0) {
    ay::YokeLoopSpec m = spec;
    m.admittance.Ja = Ja0;
    const ay::MarginResult r = ay::discreteMargin(m);
    j["margins"].push_back({{"Ja0", Ja0},
                            {"Jy", m.plant.Jy},
                            {"nominal_stable", r.nominal_stable},
                            {"margin", number(r.margin)},  // null: none with |d| < 0.999
                            {"delta_Jp", r.worst_dJp},
                            {"delta_Ja", r.worst_dJa}});
  }
  const ay::JaLimitResult jl = ay::jaLimit(spec, env);
  j["Ja_min"] = jl.Ja_min;
  j["ja_found"] = jl.found;
  return j;
}

int run(const TradeoffOptions& o, const char* argv0) {
  Setup s = loadSetup(o.common, argv0);
  if (s.controller.type != ay::ControllerConfig::Type::kPd)
    throw ay::ConfigError("--controller = " + s.controller_path +
                          ": tradeoff needs a PD controller file (the family's template and the synthesis start)");
  requirePositive("--Ja", o.Ja, "kg.m^2");
  requireNonNegative("--Da", o.Da, "N.m.s/rad");
  requireNonNegative("--Ka", o.Ka, "N.m/rad");
  for (double v : o.kp) requirePositive("--kp", v, "N.m/rad");
  for (double v : o.kv) requireNonNegative("--kv", v, "N.m.s/rad");
  for (double v : o.margin_Ja0) requirePositive("--margin-Ja0", v, "kg.m^2");
  for (double v : o.hinf_band_max) requirePositive("--hinf-band-max", v, "rad/s");
  if (o.seed < 0 || o.seed > 0xffffffffLL)
    throw ay::ConfigError("--seed = " + std::to_string(o.seed) + ": must be an integer in [0, 4294967295]");
  if (!o.common.csv.empty()) throw ay::ConfigError("--csv: tradeoff answers in JSON or as a table");
  const ay::PilotEnvelope& pe = s.yoke.pilot_envelope;
  const ay::PilotEnvelopeBox env{pe.Jp_max, pe.Kp_max, pe.Dp_min, pe.Dp_max};

  std::vector<Point> points;
  for (double kp : o.kp)
    for (double kv : o.kv) {
      ay::ControllerConfig c = s.controller;
      c.pd.Kp = kp;
      c.pd.Kv = kv;
      c.name = "pd_" + formatNumber(kp) + "_" + formatNumber(kv);
      Point p;
      p.family = "PD";
      p.label = "Kp " + formatNumber(kp) + ", Kv " + formatNumber(kv);
      p.Kp = kp;
      p.Kv = kv;
      p.controller = innerModel(c);
      points.push_back(p);
    }
  for (double bm : o.hinf_band_max) {
    ay::FeltSynthOptions fo;
    fo.seed = static_cast<std::uint32_t>(o.seed);
    fo.starts = o.starts;
    fo.omega_max = bm;
    fo.margin_target = o.margin_target;
    fo.ja_limit_target = o.ja_limit_target;
    fo.target = {o.Ja, o.Da, o.Ka};
    fo.envelope = env;
    try {
      ay::validate(fo);
    } catch (const std::invalid_argument& e) {
      throw ay::ConfigError(e.what());
    }
    const ay::FeltSynthResult r = ay::synthesizeFelt(s.spec, ay::pdCanonicalController(s.controller.pd), fo);
    Point p;
    p.family = "H-inf (felt synth)";
    p.label = "band-max " + formatNumber(bm);
    p.band_max = bm;
    p.extra = {{"synth_verified", r.verified}, {"synth_error", r.error}, {"synth_error_start", r.error_start}};
    p.controller.type = ay::InnerControllerModel::Type::kStateSpace;
    p.controller.state_space.name = "felt_" + formatNumber(bm);
    p.controller.state_space.system = r.controller;
    points.push_back(p);
  }
  for (const std::string& path : o.designs) {
    const ay::ControllerConfig c = ay::loadControllerConfig(path);
    Point p;
    p.family = "shipped";
    p.label = path;
    if (c.type == ay::ControllerConfig::Type::kPd) {
      p.Kp = c.pd.Kp;
      p.Kv = c.pd.Kv;
    }
    p.controller = innerModel(c);
    points.push_back(p);
  }

  nlohmann::json out = describe(s, "tradeoff");
  out["Yref"] = {{"Ja", o.Ja}, {"Da", o.Da}, {"Ka", o.Ka}};
  out["envelope"] = {{"Jp_max", env.Jp_max}, {"Kp_max", env.Kp_max}, {"Dp_min", env.Dp_min}, {"Dp_max", env.Dp_max}};
  out["points"] = nlohmann::json::array();
  for (const Point& p : points) out["points"].push_back(evaluate(s, o, env, p));
  if (o.common.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("performance/robustness trade-off, sampled loop, Ja %s, yoke compensation %s\n", jaKind(s.spec),
              s.spec.compensation_Jy > 0 ? "on" : "off");
  std::printf("%-20s %-34s %10s %10s", "family", "design", "10% band", "1 dB band");
  for (double Ja0 : o.margin_Ja0) std::printf("  r(Ja0 %-4g)", Ja0);
  std::printf(" %10s\n", "Ja_min");
  for (const auto& p : out["points"]) {
    std::printf("%-20s %-34s %10.4g %10.4g", p["family"].get<std::string>().c_str(),
                p["label"].get<std::string>().c_str(), p["band_ratio_rad_s"].get<double>(),
                p["band_db_rad_s"].get<double>());
    for (const auto& m : p["margins"]) {
      if (!m["nominal_stable"].get<bool>())
        std::printf("  %11s", "UNSTABLE");
      else if (m["margin"].is_null())
        std::printf("  %11s", "> 0.999");
      else
        std::printf("  %11.4g", m["margin"].get<double>());
    }
    std::printf(" %10.4g\n", p["Ja_min"].get<double>());
  }
  return 0;
}

}  // namespace

void addTradeoff(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new TradeoffOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand("tradeoff", "felt fidelity band against robustness for PD and H-inf families");
  addCommonOptions(*sub, o->common);
  sub->add_option("--kp", o->kp, "PD family: Kp values [N.m/rad] (the --controller PD is the template)")
      ->capture_default_str();
  sub->add_option("--kv", o->kv, "PD family: Kv values [N.m.s/rad]")->capture_default_str();
  sub->add_option("--hinf-band-max", o->hinf_band_max,
                  "felt H-inf family: synth error band upper ends [rad/s] (none by default: each is a synthesis)");
  sub->add_option("--design", o->designs, "controller YAML evaluated as it is (repeatable): the shipped designs");
  sub->add_option("--margin-Ja0", o->margin_Ja0, "Ja0 of the discrete margins [kg.m^2]")->capture_default_str();
  sub->add_option("--Ja", o->Ja, "Yref of the band: Ja [kg.m^2] (felt with compensation)")->capture_default_str();
  sub->add_option("--Da", o->Da, "Yref of the band: Da [N.m.s/rad]")->capture_default_str();
  sub->add_option("--Ka", o->Ka, "Yref of the band: Ka [N.m/rad]")->capture_default_str();
  sub->add_option("--margin-target", o->margin_target, "felt synth: required margin at each Ja0 [-]")
      ->capture_default_str();
  sub->add_option("--ja-limit-target", o->ja_limit_target, "felt synth: required Ja limit [kg.m^2]")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "felt synth: seed [-]")->capture_default_str();
  sub->add_option("--starts", o->starts, "felt synth: random starts [-]")->capture_default_str();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
