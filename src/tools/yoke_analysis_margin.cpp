// yoke_analysis margin: robust stability margin r of the yoke loop in (dJp, dJa) (eq. (3)), its worst case
// and crossing frequency, by continuousMargin() (exact real mu, Pade hold/delay: the paper's analysis) or
// discreteMargin() (the sampled loop as the nodes run it, eigenvalues).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/margin.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace {

struct MarginOptions {
  CommonOptions common;
  std::optional<double> Ja0, Da, Ka, Jy;
  std::string domain = "continuous";
  ay::MuSweepOptions sweep;
};

int run(const MarginOptions& o, const char* argv0) {
  Setup s = loadSetup(o.common, argv0);
  if (o.Ja0) s.spec.admittance.Ja = requirePositive("--Ja0", *o.Ja0, "kg.m^2");
  if (o.Da) s.spec.admittance.Da = requireNonNegative("--Da", *o.Da, "N.m.s/rad");
  if (o.Ka) s.spec.admittance.Ka = requireNonNegative("--Ka", *o.Ka, "N.m/rad");
  if (o.Jy) s.spec.plant.Jy = requirePositive("--Jy", *o.Jy, "kg.m^2");
  const ay::LoopDomain domain = parseDomain("--domain", o.domain);
  requirePositive("--w-min", o.sweep.omega_min, "rad/s");
  if (!(std::isfinite(o.sweep.omega_max) && o.sweep.omega_max > o.sweep.omega_min))
    throw ay::ConfigError("--w-max = " + formatNumber(o.sweep.omega_max) + ": must be a finite number > --w-min [rad/s]");
  if (o.sweep.points < 2 || o.sweep.points > 1000000)
    throw ay::ConfigError("--points = " + std::to_string(o.sweep.points) + ": must be an integer in [2, 1000000]");
  if (domain == ay::LoopDomain::kDiscrete && !o.common.csv.empty())
    throw ay::ConfigError("--csv: the mu curve exists only with --domain continuous");

  ay::MarginResult m;
  std::vector<ay::MuPoint> curve;
  const bool want_curve = !o.common.csv.empty();
  if (domain == ay::LoopDomain::kContinuous) {
    m = ay::continuousMargin(s.spec, o.sweep, want_curve ? &curve : nullptr);
  } else {
    m = ay::discreteMargin(s.spec);
  }
  if (want_curve) {
    std::FILE* f = openCsv(o.common.csv);
    std::fprintf(f, "omega_rad_s,mu,delta_Jp,delta_Ja,real_roots\n");
    for (const ay::MuPoint& p : curve)
      std::fprintf(f, "%.10g,%.10g,%.10g,%.10g,%d\n", p.omega, p.mu.mu, p.mu.d1, p.mu.d2, p.mu.real_roots);
    closeCsv(f, o.common.csv);
  }
  const double Jy = s.spec.plant.Jy, Ja0 = s.spec.admittance.Ja;
  const bool finite = std::isfinite(m.margin);
  if (o.common.json) {
    nlohmann::json j = describe(s, "margin");
    j["domain"] = domainName(domain);
    j["Ja0"] = Ja0;
    j["Da"] = s.spec.admittance.Da;
    j["Ka"] = s.spec.admittance.Ka;
    j["Jy"] = Jy;
    j["nominal_stable"] = m.nominal_stable;
    j["margin"] = number(m.margin);  // null: no destabilizing (dJp, dJa) (discrete: none with |d| < 0.999)
    j["margin_infinite"] = m.nominal_stable && !finite;
    j["delta_Jp"] = m.worst_dJp;
    j["delta_Ja"] = m.worst_dJa;
    j["omega_rad_s"] = m.crossing_frequency;
    j["worst_Jp"] = Jy * m.worst_dJp;                 // pilot inertia of the worst case [kg.m^2]
    j["worst_Ja"] = Ja0 * (1.0 + m.worst_dJa);        // apparent inertia of the worst case [kg.m^2] (Ja_kind)
    j["Ja0_internal"] = s.spec.internalJa(Ja0);        // what the admittance model runs [kg.m^2]
    j["worst_Ja_internal"] = s.spec.internalJa(Ja0 * (1.0 + m.worst_dJa));
    if (domain == ay::LoopDomain::kContinuous) {
      j["peak_mu"] = m.peak_mu;
      j["verify_gap"] = number(m.verify_gap);
      j["w_min"] = o.sweep.omega_min;
      j["w_max"] = o.sweep.omega_max;
      j["points"] = o.sweep.points;
    }
    j["evaluations"] = m.evaluations;
    j["csv"] = o.common.csv;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("robust stability margin, controller %s, %s domain, T = %g s, delay %d samples\n",
              s.controller.name.c_str(), domainName(domain), s.spec.sample_time, s.spec.command_delay);
  std::printf("Jy = %g kg.m^2, Yref = 1/(%g s^2 + %g s + %g), Ja0 %s%s\n", Jy, Ja0, s.spec.admittance.Da,
              s.spec.admittance.Ka, jaKind(s.spec),
              s.spec.compensation_Jy > 0
                  ? (" (yoke compensated: internal Ja0 = " + formatNumber(s.spec.internalJa(Ja0)) + " kg.m^2)").c_str()
                  : " (no yoke compensation: the pilot feels about Ja0 + Jy)");
  if (!m.nominal_stable) {
    std::printf("nominal loop          : UNSTABLE (margin 0)\n");
    return 0;
  }
  if (!finite) {
    std::printf("margin                : infinite (no destabilizing dJp, dJa%s)\n",
                domain == ay::LoopDomain::kDiscrete ? " with |d| < 0.999" : "");
    return 0;
  }
  std::printf("margin r              : %.6g (stable for |dJp|, |dJa| < r)\n", m.margin);
  if (domain == ay::LoopDomain::kContinuous) std::printf("peak mu               : %.6g\n", m.peak_mu);
  std::printf("worst case            : dJp = %.6g, dJa = %.6g (Jp = %.4g kg.m^2, Ja %s = %.4g kg.m^2)\n", m.worst_dJp,
              m.worst_dJa, Jy * m.worst_dJp, jaKind(s.spec), Ja0 * (1.0 + m.worst_dJa));
  std::printf("crossing frequency    : %.6g rad/s\n", m.crossing_frequency);
  return 0;
}

}  // namespace

void addMargin(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new MarginOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand("margin", "robust stability margin in (dJp, dJa) (Figs. 9, 13, 14)");
  addCommonOptions(*sub, o->common);
  sub->add_option("--Ja0", o->Ja0, "nominal apparent inertia [kg.m^2] (default: admittance.Ja of the config)");
  sub->add_option("--Da", o->Da, "apparent damping [N.m.s/rad] (default: config)");
  sub->add_option("--Ka", o->Ka, "apparent stiffness [N.m/rad] (default: config)");
  sub->add_option("--Jy", o->Jy, "nominal yoke inertia, Jy + Jp = Jy (1 + dJp) [kg.m^2] (default: plant.Jy)");
  sub->add_option("--domain", o->domain, "continuous (real mu, Pade) or discrete (sampled loop, eigenvalues)")
      ->capture_default_str();
  sub->add_option("--w-min", o->sweep.omega_min, "continuous: lowest mu frequency [rad/s]")->capture_default_str();
  sub->add_option("--w-max", o->sweep.omega_max, "continuous: highest mu frequency [rad/s]")->capture_default_str();
  sub->add_option("--points", o->sweep.points, "continuous: log grid before refinement [-]")->capture_default_str();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
