// yoke_analysis freqresp: the yoke admittance theta_y / C_p(j w) in open loop, with minimal admittance
// (Yref = 0), maximal admittance (Yref = 1/(Ja s^2)), closed loop with Yref, and Yref itself (Figs. 4, 12),
// plus the fidelity band |closed / Yref - 1| < band_tol. Computed by admittanceResponse().
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/admittance_response.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

struct FreqrespOptions {
  CommonOptions common;
  std::optional<double> Ja, Da, Ka, maximal_Ja;
  double w_min = 0.1, w_max = 1000.0;
  int points = 400;
  std::string domain = "continuous";
  double band_tol = 0.1;
  double db_tol = 1.0;
  ay::PilotImpedance pilot;
};

double dB(std::complex<double> v) { return 20.0 * std::log10(std::abs(v)); }

int run(const FreqrespOptions& o, const char* argv0) {
  Setup s = loadSetup(o.common, argv0);
  if (o.Ja) s.spec.admittance.Ja = requirePositive("--Ja", *o.Ja, "kg.m^2");
  if (o.Da) s.spec.admittance.Da = requireNonNegative("--Da", *o.Da, "N.m.s/rad");
  if (o.Ka) s.spec.admittance.Ka = requireNonNegative("--Ka", *o.Ka, "N.m/rad");
  const double maximal_Ja =
      o.maximal_Ja ? requirePositive("--maximal-Ja", *o.maximal_Ja, "kg.m^2") : s.spec.admittance.Ja;
  requirePositive("--w-min", o.w_min, "rad/s");
  if (!(std::isfinite(o.w_max) && o.w_max > o.w_min))
    throw ay::ConfigError("--w-max = " + formatNumber(o.w_max) + ": must be a finite number > --w-min [rad/s]");
  if (o.points < 2 || o.points > 1000000)
    throw ay::ConfigError("--points = " + std::to_string(o.points) + ": must be an integer in [2, 1000000]");
  if (!(std::isfinite(o.band_tol) && o.band_tol > 0.0 && o.band_tol < 1.0))
    throw ay::ConfigError("--band-tol = " + formatNumber(o.band_tol) + ": must be a number in (0, 1) [-]");
  if (!(std::isfinite(o.db_tol) && o.db_tol > 0.0 && o.db_tol < 20.0))
    throw ay::ConfigError("--db-tol = " + formatNumber(o.db_tol) + ": must be a number in (0, 20) [dB]");
  requireNonNegative("--pilot-Jp", o.pilot.Jp, "kg.m^2");
  requireNonNegative("--pilot-Dp", o.pilot.Dp, "N.m.s/rad");
  requireNonNegative("--pilot-Kp", o.pilot.Kp, "N.m/rad");
  const ay::LoopDomain domain = parseDomain("--domain", o.domain);
  if (domain == ay::LoopDomain::kDiscrete && o.w_max > M_PI / s.spec.sample_time)
    throw ay::ConfigError("--w-max = " + formatNumber(o.w_max) + ": must be <= pi / T = " +
                          formatNumber(M_PI / s.spec.sample_time) + " rad/s in the discrete domain");

  std::vector<double> omega(o.points);
  for (int i = 0; i < o.points; ++i)
    omega[i] = o.w_min * std::pow(o.w_max / o.w_min, static_cast<double>(i) / (o.points - 1));
  const ay::AdmittanceResponse r = ay::admittanceResponse(s.spec, omega, domain, maximal_Ja, o.band_tol, o.pilot, o.db_tol);

  if (!o.common.csv.empty()) {
    std::FILE* f = openCsv(o.common.csv);
    std::fprintf(f, "omega_rad_s");
    for (const char* c : {"open_loop", "minimal", "maximal", "closed", "reference"})
      std::fprintf(f, ",%s_mag,%s_phase_deg", c, c);
    std::fprintf(f, ",fidelity_error\n");
    for (std::size_t i = 0; i < omega.size(); ++i) {
      std::fprintf(f, "%.10g", omega[i]);
      for (const auto* v : {&r.open_loop, &r.minimal, &r.maximal, &r.closed, &r.reference})
        std::fprintf(f, ",%.10g,%.10g", std::abs((*v)[i]), std::arg((*v)[i]) * kRadToDeg);
      std::fprintf(f, ",%.10g\n", std::abs(r.closed[i] / r.reference[i] - 1.0));
    }
    closeCsv(f, o.common.csv);
  }
  // band == 0: the band does not even reach w_min.
  const bool whole_grid = r.band_max >= omega.back();
  const double peak_err = r.bands.max_ratio_error, peak_err_w = r.bands.max_ratio_error_omega;

  if (o.common.json) {
    nlohmann::json j = describe(s, "freqresp");
    j["domain"] = domainName(domain);
    j["Ja"] = s.spec.admittance.Ja;
    j["Da"] = s.spec.admittance.Da;
    j["Ka"] = s.spec.admittance.Ka;
    j["maximal_Ja"] = maximal_Ja;
    j["band_tol"] = o.band_tol;
    j["band_max_rad_s"] = r.band_max;
    j["band_ratio_rad_s"] = r.bands.ratio_band;  // 10 % complex-ratio band (with --band-tol 0.1)
    j["db_tol"] = o.db_tol;
    j["band_db_rad_s"] = r.bands.db_band;       // magnitude within db_tol
    j["loop_stable"] = r.closed_stable;
    j["pilot"] = {{"Jp", o.pilot.Jp}, {"Dp", o.pilot.Dp}, {"Kp", o.pilot.Kp}};
    j["band_covers_grid"] = whole_grid;
    j["dominant_growth_1_s"] = r.dominant_growth;  // least damped closed-loop mode: > 0 unstable [1/s]
    j["dominant_mode_hz"] = r.dominant_mode_hz;    // its frequency [Hz]
    j["w_min"] = o.w_min;
    j["w_max"] = o.w_max;
    j["points"] = o.points;
    j["max_fidelity_error"] = peak_err;
    j["max_fidelity_error_omega_rad_s"] = peak_err_w;
    j["csv"] = o.common.csv;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("yoke admittance theta_y/C_p, controller %s, %s domain, T = %g s, delay %d samples\n",
              s.controller.name.c_str(), domainName(domain), s.spec.sample_time, s.spec.command_delay);
  std::printf("Yref = 1/(%g s^2 + %g s + %g), Ja %s%s; maximal admittance 1/(%g s^2)\n", s.spec.admittance.Ja,
              s.spec.admittance.Da, s.spec.admittance.Ka, jaKind(s.spec),
              s.spec.compensation_Jy > 0
                  ? (" (internal " + formatNumber(s.spec.internalJa(s.spec.admittance.Ja)) + " kg.m^2)").c_str()
                  : "",
              maximal_Ja);
  if (o.pilot.Jp > 0 || o.pilot.Dp > 0 || o.pilot.Kp > 0)
    std::printf("pilot on the yoke: Jp = %g kg.m^2, Dp = %g N.m.s/rad, Kp = %g N.m/rad (reference 1/(1/Yref + Zp))\n",
                o.pilot.Jp, o.pilot.Dp, o.pilot.Kp);
  if (!r.closed_stable) std::printf("closed loop UNSTABLE: the felt curve below is no admittance anyone feels\n");
  std::printf("least damped mode: growth %.4g 1/s (%s) at %.4g Hz\n", r.dominant_growth,
              r.dominant_growth > 0 ? "unstable" : "decaying", r.dominant_mode_hz);
  std::printf("felt fidelity band (|felt/ref - 1| < %g): %g .. %g rad/s%s\n", o.band_tol, o.w_min, r.band_max,
              whole_grid ? " (the whole grid)" : "");
  std::printf("felt magnitude band (|felt/ref| within %g dB): %g .. %g rad/s\n", o.db_tol, o.w_min, r.bands.db_band);
  std::printf("%12s %11s %11s %11s %11s %11s   [dB rad/N.m]\n", "omega rad/s", "open loop", "minimal", "maximal",
              "closed", "Yref");
  const std::size_t step = omega.size() > 25 ? (omega.size() + 23) / 24 : 1;
  for (std::size_t i = 0; i < omega.size(); i += step) {
    std::printf("%12.5g %11.3f %11.3f %11.3f %11.3f %11.3f\n", omega[i], dB(r.open_loop[i]), dB(r.minimal[i]),
                dB(r.maximal[i]), dB(r.closed[i]), dB(r.reference[i]));
  }
  if (step > 1) std::printf("(every %zu-th of %zu points; --csv FILE writes all of them)\n", step, omega.size());
  return 0;
}

}  // namespace

void addFreqresp(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new FreqrespOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand("freqresp", "yoke admittance theta_y/C_p (Figs. 4, 12) and fidelity band");
  addCommonOptions(*sub, o->common);
  sub->add_option("--Ja", o->Ja, "apparent inertia of Yref [kg.m^2] (default: admittance.Ja of the config)");
  sub->add_option("--Da", o->Da, "apparent damping [N.m.s/rad] (default: config)");
  sub->add_option("--Ka", o->Ka, "apparent stiffness [N.m/rad] (default: config)");
  sub->add_option("--maximal-Ja", o->maximal_Ja, "inertia of the maximal-admittance curve 1/(Ja s^2) [kg.m^2] "
                                                  "(default: --Ja)");
  sub->add_option("--w-min", o->w_min, "lowest frequency [rad/s]")->capture_default_str();
  sub->add_option("--w-max", o->w_max, "highest frequency [rad/s]")->capture_default_str();
  sub->add_option("--points", o->points, "log-spaced frequencies [-]")->capture_default_str();
  sub->add_option("--domain", o->domain, "continuous (Pade hold/delay) or discrete (z = e^{jwT})")
      ->capture_default_str();
  sub->add_option("--band-tol", o->band_tol, "fidelity tolerance on |closed/Yref - 1| [-]")->capture_default_str();
  sub->add_option("--db-tol", o->db_tol, "magnitude band tolerance on |20 log10 |felt/ref|| [dB]")->capture_default_str();
  sub->add_option("--pilot-Jp", o->pilot.Jp, "inertia of a hand on the yoke [kg.m^2]")->capture_default_str();
  sub->add_option("--pilot-Dp", o->pilot.Dp, "damping of the hand [N.m.s/rad]")->capture_default_str();
  sub->add_option("--pilot-Kp", o->pilot.Kp, "stiffness of the hand [N.m/rad]")->capture_default_str();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
