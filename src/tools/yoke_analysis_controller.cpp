// yoke_analysis controller: what an inner controller file does, channel by channel: |K_i(jw)| from each input
// (theta_ref - theta_y, theta_m, C_mes) to C_m, the controller poles, and the nominal stability of the inner
// loop (Yref = 0) and of the whole loop (Yref at Ja0) in both domains. Used by docs/robustness.md to state
// plainly what a controller such as the printed eq. (5) does on the eq. (1) plant.
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "active_yoke/core/robust/controller_model.h"
#include "active_yoke/core/robust/yoke_loop.h"
#include "yoke_analysis.h"

namespace yoke_analysis {
namespace {

struct ControllerInfoOptions {
  CommonOptions common;
  std::optional<double> Ja0;
  std::vector<double> omega{0.0, 1.0, 10.0, 100.0, 1000.0};
};

struct Stability {
  double abscissa = 0.0;  // continuous loop: max Re(lambda) [1/s]
  double radius = 0.0;    // sampled loop: max |lambda| [-]
};

Stability loopStability(const ay::YokeLoopSpec& spec) {
  Stability st;
  st.abscissa = ay::buildContinuousLoop(spec).A_nom.eigenvalues().real().maxCoeff();
  ay::DiscreteYokeLoop loop(spec);
  st.radius = loop.spectralRadius(0.0, 0.0);
  return st;
}

int run(const ControllerInfoOptions& o, const char* argv0) {
  Setup s = loadSetup(o.common, argv0);
  if (o.Ja0) s.spec.admittance.Ja = requirePositive("--Ja0", *o.Ja0, "kg.m^2");
  if (!o.common.csv.empty()) throw ay::ConfigError("--csv: the controller subcommand has no curve");
  for (double w : o.omega) requireNonNegative("--w", w, "rad/s");
  const ay::StateSpace K = ay::controllerContinuous(s.spec.controller);
  const Eigen::VectorXcd poles = K.states() ? Eigen::VectorXcd(K.A.eigenvalues()) : Eigen::VectorXcd();

  ay::YokeLoopSpec inner = s.spec;
  inner.use_admittance = false;
  const Stability st_inner = loopStability(inner);
  const Stability st_full = loopStability(s.spec);

  nlohmann::json gains = nlohmann::json::array();
  for (double w : o.omega) {
    const Eigen::MatrixXcd G = K.frequencyResponse(w);
    gains.push_back({{"omega_rad_s", w},
                     {"error", std::abs(G(0, 0))},
                     {"theta_m", std::abs(G(0, 1))},
                     {"C_mes", std::abs(G(0, 2))}});
  }
  if (o.common.json) {
    nlohmann::json j = describe(s, "controller");
    j["type"] = s.controller.type == ay::ControllerConfig::Type::kPd ? "pd" : "state_space";
    j["states"] = K.states();
    nlohmann::json p = nlohmann::json::array();
    for (int i = 0; i < poles.size(); ++i) p.push_back({poles(i).real(), poles(i).imag()});
    j["poles"] = p;
    j["gains"] = gains;  // |K_i(jw)|: error [N.m/rad], theta_m [N.m/rad], C_mes [N.m/N.m]
    j["Ja0"] = s.spec.admittance.Ja;
    j["inner_loop"] = {{"spectral_abscissa", st_inner.abscissa}, {"stable_continuous", st_inner.abscissa < 0},
                       {"spectral_radius", st_inner.radius},     {"stable_discrete", st_inner.radius < 1}};
    j["loop"] = {{"spectral_abscissa", st_full.abscissa}, {"stable_continuous", st_full.abscissa < 0},
                 {"spectral_radius", st_full.radius},     {"stable_discrete", st_full.radius < 1}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("controller %s (%s), %d states, continuous form\n", s.controller.name.c_str(),
              s.controller.type == ay::ControllerConfig::Type::kPd ? "pd" : "state_space", K.states());
  for (int i = 0; i < poles.size(); ++i) std::printf("pole                  : %.6g %+.6gj 1/s\n", poles(i).real(), poles(i).imag());
  std::printf("%12s %16s %16s %16s\n", "omega rad/s", "|K_err| N.m/rad", "|K_thm| N.m/rad", "|K_Cmes| -");
  for (const auto& g : gains)
    std::printf("%12g %16.6g %16.6g %16.6g\n", g["omega_rad_s"].get<double>(), g["error"].get<double>(),
                g["theta_m"].get<double>(), g["C_mes"].get<double>());
  auto show = [](const char* what, const Stability& st) {
    std::printf("%-22s: continuous max Re(lambda) %.6g 1/s (%s), sampled max |lambda| %.6g (%s)\n", what,
                st.abscissa, st.abscissa < 0 ? "stable" : "UNSTABLE", st.radius, st.radius < 1 ? "stable" : "UNSTABLE");
  };
  show("inner loop (Yref = 0)", st_inner);
  std::printf("whole loop at Ja0 = %g kg.m^2, Da = %g, Ka = %g:\n", s.spec.admittance.Ja, s.spec.admittance.Da,
              s.spec.admittance.Ka);
  show("  loop", st_full);
  return 0;
}

}  // namespace

void addControllerInfo(CLI::App& app, const char* argv0, int* exit_code) {
  auto* o = new ControllerInfoOptions();  // lives as long as the process (CLI11 keeps references to the fields)
  CLI::App* sub = app.add_subcommand("controller", "inner controller gains per input and nominal loop stability");
  addCommonOptions(*sub, o->common);
  sub->add_option("--Ja0", o->Ja0, "apparent inertia of the whole-loop check [kg.m^2] (default: config)");
  sub->add_option("--w", o->omega, "frequencies of the gain table [rad/s]")->capture_default_str();
  sub->callback([o, argv0, exit_code] { *exit_code = run(*o, argv0); });
}

}  // namespace yoke_analysis
