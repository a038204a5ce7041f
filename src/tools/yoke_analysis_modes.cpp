// yoke_analysis modes: the frequencies at which the loop goes unstable (the clench mode with a stiff pilot over
// the envelope, clenchModes(); the mu peak of the (dJp, dJa) margin, continuousMargin()/discreteMargin()) next to
// the monitor's instability-detector band (safety.oscillation of the yoke config): what the band must cover.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/instability_modes.h"
#include "active_yoke/core/robust/margin.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace {

struct ModesOptions {
  CommonOptions common;
  ay::ClenchEnvelope envelope;
  std::optional<double> Jp_max, Dp_min, Dp_max, Ja0;
};

nlohmann::json modeJson(const ay::UnstableMode& m) {
  return {{"hz", m.hz}, {"growth_1_s", m.growth}, {"Ja", m.Ja}, {"Jp", m.Jp}, {"Kp", m.Kp}, {"Dp", m.Dp}};
}

void printMode(const char* what, const ay::UnstableMode& m) {
  std::printf("%-22s: %7.3f Hz, growth %6.3f 1/s (Ja %.4g kg.m^2, Jp %.4g kg.m^2, Kp %.4g N.m/rad, Dp %.4g N.m.s/rad)\n",
              what, m.hz, m.growth, m.Ja, m.Jp, m.Kp, m.Dp);
}

int run(const ModesOptions& o, const char* argv0) {
  Setup s = loadSetup(o.common, argv0);
  ay::ClenchEnvelope e = o.envelope;
  // The arm's inertia and damping ranges default to the pilot envelope of the yoke config.
  e.Jp_hi = o.Jp_max ? requireNonNegative("--Jp-max", *o.Jp_max, "kg.m^2") : s.yoke.pilot_envelope.Jp_max;
  e.Dp_lo = o.Dp_min ? requireNonNegative("--Dp-min", *o.Dp_min, "N.m.s/rad") : s.yoke.pilot_envelope.Dp_min;
  e.Dp_hi = o.Dp_max ? requireNonNegative("--Dp-max", *o.Dp_max, "N.m.s/rad") : s.yoke.pilot_envelope.Dp_max;
  const auto range = [](const char* lo_opt, double lo, const char* hi_opt, double hi, const char* unit) {
    requirePositive(lo_opt, lo, unit);
    if (!(std::isfinite(hi) && hi >= lo))
      throw ay::ConfigError(std::string(hi_opt) + " = " + formatNumber(hi) + ": must be a finite number >= " + lo_opt +
                            " = " + formatNumber(lo) + " [" + unit + "]");
  };
  range("--Ja-lo", e.Ja_lo, "--Ja-hi", e.Ja_hi, "kg.m^2");
  range("--Kp-lo", e.Kp_lo, "--Kp-hi", e.Kp_hi, "N.m/rad");
  if (!(e.Dp_hi >= e.Dp_lo))
    throw ay::ConfigError("--Dp-max = " + formatNumber(e.Dp_hi) + ": must be >= --Dp-min = " + formatNumber(e.Dp_lo) +
                          " [N.m.s/rad]");
  if (e.points < 2 || e.points > 100)
    throw ay::ConfigError("--points = " + std::to_string(e.points) + ": must be an integer in [2, 100]");
  const ay::ClenchModes c = ay::clenchModes(s.spec, e);

  // The mu peak at Ja0 (default: the clench range's upper end, where the margin is the paper's question).
  ay::YokeLoopSpec mu_spec = s.spec;
  mu_spec.admittance.Ja = o.Ja0 ? requirePositive("--Ja0", *o.Ja0, "kg.m^2") : s.spec.admittance.Ja;
  const ay::MarginResult mc = ay::continuousMargin(mu_spec);
  const ay::MarginResult md = ay::discreteMargin(mu_spec);
  const double mu_hz_c = mc.crossing_frequency / (2.0 * M_PI), mu_hz_d = md.crossing_frequency / (2.0 * M_PI);

  const ay::OscillationDetectorConfig& band = s.yoke.safety.oscillation;
  const bool clench_inside =
      c.any_oscillatory && c.lowest.hz >= band.band_low_hz && c.highest.hz <= band.band_high_hz;
  const auto inBand = [&band](double hz) { return hz >= band.band_low_hz && hz <= band.band_high_hz; };
  const bool mu_inside = (!std::isfinite(mc.margin) || inBand(mu_hz_c)) && (!std::isfinite(md.margin) || inBand(mu_hz_d));

  if (o.common.json) {
    nlohmann::json j = describe(s, "modes");
    j["envelope"] = {{"Ja", {e.Ja_lo, e.Ja_hi}}, {"Kp", {e.Kp_lo, e.Kp_hi}}, {"Jp", {e.Jp_lo, e.Jp_hi}},
                     {"Dp", {e.Dp_lo, e.Dp_hi}}, {"points", e.points}};
    j["pilots"] = c.pilots;
    j["unstable_pilots"] = c.unstable_pilots;
    j["non_oscillatory_unstable_modes"] = c.non_oscillatory;
    if (c.any_oscillatory) {
      j["clench_lowest"] = modeJson(c.lowest);
      j["clench_highest"] = modeJson(c.highest);
      j["clench_fastest"] = modeJson(c.fastest);
    }
    j["mu_Ja0"] = mu_spec.admittance.Ja;
    j["mu_peak_hz_continuous"] = std::isfinite(mc.margin) ? number(mu_hz_c) : nullptr;
    j["mu_margin_continuous"] = number(mc.margin);
    j["mu_peak_hz_discrete"] = std::isfinite(md.margin) ? number(mu_hz_d) : nullptr;
    j["mu_margin_discrete"] = number(md.margin);
    j["detector_band_hz"] = {band.band_low_hz, band.band_high_hz};
    j["clench_modes_inside_band"] = clench_inside;
    j["mu_peak_inside_band"] = mu_inside;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("unstable modes, controller %s, T = %g s, delay %d samples, Da %g N.m.s/rad, Ka %g N.m/rad, Ja %s\n",
              s.controller.name.c_str(), s.spec.sample_time, s.spec.command_delay, s.spec.admittance.Da,
              s.spec.admittance.Ka, jaKind(s.spec));
  std::printf("clench envelope       : Ja [%g, %g] kg.m^2, Kp [%g, %g] N.m/rad, Jp [%g, %g] kg.m^2, Dp [%g, %g] "
              "N.m.s/rad, %d points each\n", e.Ja_lo, e.Ja_hi, e.Kp_lo, e.Kp_hi, e.Jp_lo, e.Jp_hi, e.Dp_lo, e.Dp_hi,
              e.points);
  std::printf("unstable pilots       : %d of %d (sampled loop)\n", c.unstable_pilots, c.pilots);
  if (c.any_oscillatory) {
    printMode("lowest clench mode", c.lowest);
    printMode("highest clench mode", c.highest);
    printMode("fastest-growing mode", c.fastest);
  } else {
    std::printf("clench modes          : none unstable\n");
  }
  if (c.non_oscillatory > 0) std::printf("non-oscillatory       : %d unstable real modes (no band covers them)\n", c.non_oscillatory);
  const auto printMu = [](const char* what, const ay::MarginResult& m, double hz) {
    if (!m.nominal_stable) std::printf("%-22s: nominal loop unstable\n", what);
    else if (!std::isfinite(m.margin)) std::printf("%-22s: no destabilizing (dJp, dJa)\n", what);
    else std::printf("%-22s: %7.3f Hz (%.5g rad/s), margin %.4g\n", what, hz, 2.0 * M_PI * hz, m.margin);
  };
  std::printf("mu peak at Ja0 = %g kg.m^2:\n", mu_spec.admittance.Ja);
  printMu("  continuous (Pade)", mc, mu_hz_c);
  printMu("  discrete (sampled)", md, mu_hz_d);
  std::printf("detector band         : %g - %g Hz (safety.oscillation of %s)\n", band.band_low_hz, band.band_high_hz,
              s.config_path.c_str());
  std::printf("covered               : clench modes %s, mu peak %s\n",
              c.any_oscillatory ? (clench_inside ? "yes" : "NO") : "n/a", mu_inside ? "yes" : "NO");
  return 0;
}

}  // namespace

void addModes(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new ModesOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand(
      "modes", "frequencies of the modes that go unstable (clench, mu peak) against the detector band");
  addCommonOptions(*sub, o->common);
  sub->add_option("--Ja-lo", o->envelope.Ja_lo, "lowest apparent inertia of the clench grid [kg.m^2]")->capture_default_str();
  sub->add_option("--Ja-hi", o->envelope.Ja_hi, "highest apparent inertia of the clench grid [kg.m^2]")->capture_default_str();
  sub->add_option("--Kp-lo", o->envelope.Kp_lo, "softest clenched arm [N.m/rad]")->capture_default_str();
  sub->add_option("--Kp-hi", o->envelope.Kp_hi, "stiffest clenched arm [N.m/rad]")->capture_default_str();
  sub->add_option("--Jp-max", o->Jp_max, "arm inertia range [0, this] [kg.m^2] (default: pilot_envelope.Jp_max)");
  sub->add_option("--Dp-min", o->Dp_min, "arm damping, lowest [N.m.s/rad] (default: pilot_envelope.Dp_min)");
  sub->add_option("--Dp-max", o->Dp_max, "arm damping, highest [N.m.s/rad] (default: pilot_envelope.Dp_max)");
  sub->add_option("--points", o->envelope.points, "grid points per range [-]")->capture_default_str();
  sub->add_option("--Ja0", o->Ja0, "nominal Ja of the mu peak [kg.m^2] (default: admittance.Ja of the config)");
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
