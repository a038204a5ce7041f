// yoke_analysis ja-limit: the smallest apparent inertia Ja for which the loop is stable for every pilot of
// the envelope Jp in [0, Jp_max], Kp in [0, Kp_max], Dp in [Dp_min, Dp_max] (jaLimit()); optionally the same
// for a sweep of Jp_max values (the Ja_min vs pilot inertia table of docs/robustness.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/ja_limit.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace {

struct JaLimitCliOptions {
  CommonOptions common;
  std::optional<double> Da, Ka, Jp_max, Kp_max, Dp_min, Dp_max;
  std::string domain = "discrete";
  ay::JaLimitOptions search;
  int sweep = 0;
};

nlohmann::json toJson(const ay::PilotEnvelopeBox& env, const ay::JaLimitResult& r) {
  return {{"Jp_max", env.Jp_max},     {"Kp_max", env.Kp_max},     {"Dp_min", env.Dp_min},
          {"Dp_max", env.Dp_max},     {"Ja_min", r.Ja_min},       {"found", r.found},
          {"worst_Jp", r.worst_Jp},   {"worst_Kp", r.worst_Kp},   {"worst_Dp", r.worst_Dp},
          {"evaluations", r.evaluations}};
}

int run(const JaLimitCliOptions& o, const char* argv0) {
  Setup s = loadSetup(o.common, argv0);
  if (o.Da) s.spec.admittance.Da = requireNonNegative("--Da", *o.Da, "N.m.s/rad");
  if (o.Ka) s.spec.admittance.Ka = requireNonNegative("--Ka", *o.Ka, "N.m/rad");
  ay::PilotEnvelopeBox env;
  env.Jp_max = requireNonNegative("--Jp-max", o.Jp_max.value_or(s.yoke.pilot_envelope.Jp_max), "kg.m^2");
  env.Kp_max = o.Kp_max ? requireNonNegative("--Kp-max", *o.Kp_max, "N.m/rad") : 0.0;
  env.Dp_min = o.Dp_min ? requireNonNegative("--Dp-min", *o.Dp_min, "N.m.s/rad") : 0.0;
  env.Dp_max = o.Dp_max ? requireNonNegative("--Dp-max", *o.Dp_max, "N.m.s/rad") : env.Dp_min;
  if (env.Dp_max < env.Dp_min)
    throw ay::ConfigError("--Dp-max = " + formatNumber(env.Dp_max) + ": must be >= --Dp-min = " +
                          formatNumber(env.Dp_min) + " [N.m.s/rad]");
  ay::JaLimitOptions search = o.search;
  search.domain = parseDomain("--domain", o.domain);
  requirePositive("--Ja-lo", search.Ja_lo, "kg.m^2");
  if (!(std::isfinite(search.Ja_hi) && search.Ja_hi > search.Ja_lo))
    throw ay::ConfigError("--Ja-hi = " + formatNumber(search.Ja_hi) + ": must be a finite number > --Ja-lo [kg.m^2]");
  if (!(std::isfinite(search.rel_tol) && search.rel_tol > 0.0 && search.rel_tol < 1.0))
    throw ay::ConfigError("--rel-tol = " + formatNumber(search.rel_tol) + ": must be a number in (0, 1) [-]");
  if (o.sweep < 0 || o.sweep > 1000)
    throw ay::ConfigError("--sweep = " + std::to_string(o.sweep) + ": must be an integer in [0, 1000]");

  const ay::JaLimitResult r = ay::jaLimit(s.spec, env, search);
  std::vector<std::pair<ay::PilotEnvelopeBox, ay::JaLimitResult>> sweep;
  for (int i = 1; i <= o.sweep; ++i) {
    ay::PilotEnvelopeBox e = env;
    e.Jp_max = env.Jp_max * i / o.sweep;
    sweep.emplace_back(e, ay::jaLimit(s.spec, e, search));
  }
  if (!o.common.csv.empty()) {
    std::FILE* f = openCsv(o.common.csv);
    std::fprintf(f, "Jp_max,Ja_min,found,worst_Jp,worst_Kp,worst_Dp\n");
    const auto& rows = sweep.empty() ? std::vector<std::pair<ay::PilotEnvelopeBox, ay::JaLimitResult>>{{env, r}}
                                     : sweep;
    for (const auto& row : rows)
      std::fprintf(f, "%.10g,%.10g,%d,%.10g,%.10g,%.10g\n", row.first.Jp_max, row.second.Ja_min,
                   row.second.found ? 1 : 0, row.second.worst_Jp, row.second.worst_Kp, row.second.worst_Dp);
    closeCsv(f, o.common.csv);
  }
  if (o.common.json) {
    nlohmann::json j = describe(s, "ja-limit");
    j["domain"] = domainName(search.domain);
    j["Da"] = s.spec.admittance.Da;
    j["Ka"] = s.spec.admittance.Ka;
    j["Ja_lo"] = search.Ja_lo;
    j["Ja_hi"] = search.Ja_hi;
    j["rel_tol"] = search.rel_tol;
    j.update(toJson(env, r));
    if (!sweep.empty()) {
      j["sweep"] = nlohmann::json::array();
      for (const auto& row : sweep) j["sweep"].push_back(toJson(row.first, row.second));
    }
    j["csv"] = o.common.csv;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("apparent-inertia limit, controller %s, %s domain, T = %g s, delay %d samples\n",
              s.controller.name.c_str(), domainName(search.domain), s.spec.sample_time, s.spec.command_delay);
  std::printf("pilot envelope: Jp in [0, %g] kg.m^2, Kp in [0, %g] N.m/rad, Dp in [%g, %g] N.m.s/rad; "
              "Da = %g N.m.s/rad, Ka = %g N.m/rad\n",
              env.Jp_max, env.Kp_max, env.Dp_min, env.Dp_max, s.spec.admittance.Da, s.spec.admittance.Ka);
  auto line = [&](const ay::PilotEnvelopeBox& e, const ay::JaLimitResult& x) {
    if (x.found) {
      std::printf("Jp_max %-8g Ja_min (%s) = %.5g kg.m^2 (worst pilot below it: Jp %.4g, Kp %.4g, Dp %.4g)\n",
                  e.Jp_max, jaKind(s.spec), x.Ja_min, x.worst_Jp, x.worst_Kp, x.worst_Dp);
    } else if (x.Ja_min <= search.Ja_lo) {
      std::printf("Jp_max %-8g Ja_min <= %g kg.m^2 (stable down to --Ja-lo)\n", e.Jp_max, search.Ja_lo);
    } else {
      std::printf("Jp_max %-8g unstable even at --Ja-hi = %g kg.m^2\n", e.Jp_max, search.Ja_hi);
    }
  };
  line(env, r);
  if (!sweep.empty()) {
    std::printf("sweep:\n");
    for (const auto& row : sweep) line(row.first, row.second);
  }
  return 0;
}

}  // namespace

void addJaLimit(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new JaLimitCliOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand("ja-limit", "smallest Ja stable for every pilot of an envelope");
  addCommonOptions(*sub, o->common);
  sub->add_option("--Da", o->Da, "apparent damping [N.m.s/rad] (default: config)");
  sub->add_option("--Ka", o->Ka, "apparent stiffness [N.m/rad] (default: config)");
  sub->add_option("--Jp-max", o->Jp_max, "pilot inertia range [0, Jp_max] [kg.m^2] (default: pilot_envelope.Jp_max)");
  sub->add_option("--Kp-max", o->Kp_max, "pilot stiffness range [0, Kp_max] [N.m/rad] (default: Kp = 0)");
  sub->add_option("--Dp-min", o->Dp_min, "pilot damping range lower end [N.m.s/rad] (default: 0)");
  sub->add_option("--Dp-max", o->Dp_max, "pilot damping range upper end [N.m.s/rad] (default: --Dp-min)");
  sub->add_option("--domain", o->domain, "discrete (sampled loop) or continuous (Pade)")->capture_default_str();
  sub->add_option("--Ja-lo", o->search.Ja_lo, "search range, lower end [kg.m^2]")->capture_default_str();
  sub->add_option("--Ja-hi", o->search.Ja_hi, "search range, upper end [kg.m^2]")->capture_default_str();
  sub->add_option("--rel-tol", o->search.rel_tol, "relative accuracy on Ja_min [-]")->capture_default_str();
  sub->add_option("--sweep", o->sweep, "also Ja_min for N values Jp_max * i / N, i = 1..N (JSON 'sweep', CSV) [-]")
      ->capture_default_str();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
