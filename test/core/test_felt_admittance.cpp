// The felt admittance theta_y / C_p of admittanceResponse() against a brute-force oracle: sines of pilot torque
// through the core Simulator (the same control law the nodes run, the plant integrated exactly), gain and phase
// fitted by least squares once the transient has died out. Also the band definitions on synthetic curves.
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/robust/admittance_response.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/sim/simulator.h"

namespace ay = active_yoke;
using cd = std::complex<double>;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

// theta_y / C_p at omega from a simulated sine of pilot torque (amplitude 0.5 N.m): least squares of
// theta_y[k] on (sin, cos, 1) over whole periods after `settle` seconds.
cd simulatedFelt(const ay::YokeConfig& yoke, const ay::ControllerConfig& ctrl, const ay::AdmittanceParams& adm,
                 const ay::PilotImpedance& hand, double omega, double settle) {
  ay::SimulatorConfig cfg;
  cfg.plant = ay::makePlantSimConfig(yoke);
  cfg.control = ay::makeControlLawConfig(yoke);
  cfg.control.fade_in_time = 0.0;  // a linear loop from sample 0
  cfg.control.smoothing_time = 0.0;
  cfg.control.tare_on_start = false;
  cfg.control.torque_limit = 1e3;
  cfg.divergence_bound_rad = 100.0;
  const double amp = 0.5;
  ay::TorqueComponent sine;
  sine.shape = ay::TorqueShape::kSine;
  sine.amplitude = amp;
  sine.frequency_hz = omega / (2.0 * M_PI);
  ay::PilotModel pilot;
  pilot.impedance = ay::PilotImpedanceProfile(hand, {});
  pilot.torque = ay::PilotTorqueProfile({sine});
  ay::Simulator sim(cfg, pilot, ay::makeController(ctrl, yoke.samplePeriod()), adm);
  const double period = 2.0 * M_PI / omega;
  const int periods = std::max(2, static_cast<int>(std::ceil(2.0 / period)));
  const std::vector<ay::SimSample> s = sim.run(settle + periods * period);
  const double t0 = s.back().t - periods * period;
  Eigen::MatrixXd X(0, 3);
  std::vector<double> y;
  std::vector<Eigen::RowVector3d> rows;
  for (const ay::SimSample& x : s) {
    if (x.t < t0) continue;
    rows.emplace_back(std::sin(omega * x.t), std::cos(omega * x.t), 1.0);
    y.push_back(x.theta_y);
  }
  X.resize(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::VectorXd Y(static_cast<Eigen::Index>(y.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    X.row(static_cast<Eigen::Index>(i)) = rows[i];
    Y(static_cast<Eigen::Index>(i)) = y[i];
  }
  const Eigen::Vector3d c = X.colPivHouseholderQr().solve(Y);
  // amp sin(w t) -> |G| amp sin(w t + phi) = amp (Re G sin + Im G cos).
  return cd(c(0), c(1)) / amp;
}

struct Case {
  const char* controller;
  ay::AdmittanceParams adm;
  ay::PilotImpedance hand;
};

}  // namespace

TEST(FeltAdmittance, MatchesSimulatedSinesWithinTwoPercent) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const std::vector<Case> cases = {
      {"pd", {0.1, 0.44, 1.0}, {}},
      {"pd", {0.3, 0.44, 1.0}, {0.02, 5.5, 0.0}},  // a hand on the yoke (Ja 0.3: safe for the PD with it)
      {"hinf", {0.1, 0.44, 1.0}, {0.03, 5.5, 2.0}},
  };
  const std::vector<double> omegas = {1.0, 6.0, 30.0};
  for (const Case& c : cases) {
    const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/" + c.controller + ".yaml");
    ay::YokeLoopSpec spec = ay::safeImpedanceLoop(yoke, ctrl);
    spec.admittance = c.adm;
    for (ay::LoopDomain dom : {ay::LoopDomain::kDiscrete, ay::LoopDomain::kContinuous}) {
      const ay::AdmittanceResponse r = ay::admittanceResponse(spec, omegas, dom, c.adm.Ja, 0.1, c.hand);
      ASSERT_TRUE(r.closed_stable) << c.controller;
      for (std::size_t i = 0; i < omegas.size(); ++i) {
        // The transient decays with the slowest mode of the rendered impedance with the hand,
        // (Ja + Jp) s^2 + (Da + Dp) s + (Ka + Kp): 10 of its time constants.
        const double a = c.adm.Ja + c.hand.Jp, b = c.adm.Da + c.hand.Dp, k = c.adm.Ka + c.hand.Kp;
        const double disc = b * b - 4.0 * a * k;
        const double slow = disc <= 0.0 ? b / (2.0 * a) : (b - std::sqrt(disc)) / (2.0 * a);
        const double settle = 10.0 / slow + 1.0;
        const cd sim = simulatedFelt(yoke, ctrl, c.adm, c.hand, omegas[i], settle);
        const cd an = r.closed[i];
        const double gain_err = std::abs(std::abs(sim) / std::abs(an) - 1.0);
        const double phase_err = std::abs(std::arg(sim / an));
        std::printf("[felt %s Ja %.2g hand (%.2g, %.2g, %.2g) %s w %5.1f] |G| sim %.5g analysis %.5g (%.2e), "
                    "phase sim %.2f analysis %.2f deg\n",
                    c.controller, c.adm.Ja, c.hand.Jp, c.hand.Dp, c.hand.Kp,
                    dom == ay::LoopDomain::kDiscrete ? "discrete  " : "continuous", omegas[i], std::abs(sim),
                    std::abs(an), gain_err, std::arg(sim) * 180 / M_PI, std::arg(an) * 180 / M_PI);
        EXPECT_LT(gain_err, 0.02) << c.controller << " w " << omegas[i];
        // 2 % of a full turn would be loose; 2 % of the phase itself, with a 0.2 deg floor for near-zero phases.
        EXPECT_LT(phase_err, std::max(0.02 * std::abs(std::arg(an)), 0.2 * M_PI / 180)) << c.controller << " w "
                                                                                           << omegas[i];
        // The exact sampled loop must do much better than the 2 % the continuous Pade model is allowed.
        if (dom == ay::LoopDomain::kDiscrete) {
          EXPECT_LT(std::abs(sim / an - 1.0), 1e-3);
        }
      }
    }
  }
}

TEST(FeltAdmittance, BandsOnSyntheticCurves) {
  // felt = ref (1 + a w): the 10 % complex band ends below w = 0.1 / a; a phase-only error e^{j w b} has
  // |ratio - 1| = 2 sin(w b / 2) but no dB error at all.
  std::vector<double> w;
  for (int i = 0; i <= 2000; ++i) w.push_back(0.01 * std::pow(1e5, i / 2000.0));
  std::vector<cd> ref(w.size(), cd(1.0, 0.0)), f1, f2;
  for (double x : w) {
    f1.push_back(1.0 + 0.01 * x);
    f2.push_back(std::exp(cd(0.0, 0.02 * x)));
  }
  const ay::FidelityBands b1 = ay::fidelityBands(w, f1, ref, 0.1, 1.0);
  EXPECT_LT(b1.ratio_band, 10.0);
  EXPECT_GT(b1.ratio_band, 10.0 / 1.006);
  // 20 log10(1 + 0.01 w) = 1 dB at w = 100 (10^(1/20) - 1) = 12.2 rad/s.
  const double w_db = 100.0 * (std::pow(10.0, 0.05) - 1.0);
  EXPECT_LT(b1.db_band, w_db);
  EXPECT_GT(b1.db_band, w_db / 1.006);
  const ay::FidelityBands b2 = ay::fidelityBands(w, f2, ref, 0.1, 1.0);
  const double w_ph = 2.0 * std::asin(0.05) / 0.02;
  EXPECT_LT(b2.ratio_band, w_ph);
  EXPECT_GT(b2.ratio_band, w_ph / 1.006);
  EXPECT_DOUBLE_EQ(b2.db_band, w.back());
}

TEST(FeltAdmittance, HandIsInTheReference) {
  // A perfectly rendered Yref with a hand on it feels 1/(1/Yref + Zp); the hand's DC stiffness then adds to Ka,
  // so with Kp = 9 N.m/rad the felt static compliance is 1/(Ka + 9 + servo compliance), not 1/Ka.
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  ay::YokeLoopSpec spec = ay::safeImpedanceLoop(yoke, ctrl);
  spec.admittance = {1.0, 0.44, 1.0};
  const ay::PilotImpedance hand{0.01, 2.0, 9.0};
  const ay::AdmittanceResponse r = ay::admittanceResponse(spec, {1e-3}, ay::LoopDomain::kDiscrete, 1.0, 0.1, hand);
  EXPECT_NEAR(std::abs(r.reference[0]), 1.0 / 10.0, 1e-6);
  // DC: the hand spring in parallel with (Yref + the servo compliance 1/Kp of the PD) in series.
  const double expected = 1.0 / (9.0 + 1.0 / (1.0 + 1.0 / 150.0));
  EXPECT_NEAR(std::abs(r.closed[0]), expected, 1e-4);
}

TEST(FeltAdmittance, CompensatedLoopFeelsJaAtLowFrequency) {
  // Felt impedance Z = 1 / felt = Ka' + j w Da' - Ja' w^2 + O(w^3): Ja' from Re Z at two low frequencies.
  ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  yoke.compensate_yoke = true;
  const double w1 = 0.2, w2 = 0.4;
  for (const char* name : {"pd", "hinf"}) {
    const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/" + name + ".yaml");
    for (bool on : {true, false}) {
      ay::YokeLoopSpec spec = ay::withYokeCompensation(ay::safeImpedanceLoop(yoke, ctrl), on);
      for (double Ja : {1.0, 0.3, 0.1}) {
        spec.admittance = {Ja, 0.44, 1.0};
        const ay::AdmittanceResponse r = ay::admittanceResponse(spec, {w1, w2}, ay::LoopDomain::kDiscrete, Ja);
        ASSERT_TRUE(r.closed_stable);
        const double felt_Ja = ((1.0 / r.closed[0]).real() - (1.0 / r.closed[1]).real()) / (w2 * w2 - w1 * w1);
        std::printf("[felt inertia %s compensation %s] Ja %.2g: felt %.5g (%+.2f %%)\n", name, on ? "on " : "off", Ja,
                    felt_Ja, 100.0 * (felt_Ja / Ja - 1.0));
        if (on) {
          EXPECT_NEAR(felt_Ja / Ja, 1.0, 0.05) << name << " Ja " << Ja;
        } else if (Ja <= 0.1) {
          EXPECT_GT(felt_Ja / Ja, 1.25) << name << " Ja " << Ja;  // the yoke's 0.03 (and the servo lag) on top
        }
      }
    }
  }
}

// The same claim without the analysis: the felt inertia of the time simulation (the control law the nodes run,
// the plant integrated exactly), from sines of pilot torque at two low frequencies through the shipped config.
TEST(FeltAdmittance, SimulatedCompensatedYokeFeelsJaAtLowFrequency) {
  const ay::YokeConfig shipped = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  ASSERT_TRUE(shipped.compensate_yoke) << "config/yoke.yaml ships admittance.compensate_yoke: true";
  const double w1 = 0.5, w2 = 1.0;
  for (const char* name : {"pd", "hinf"}) {
    const ay::ControllerConfig ctrl = ay::loadControllerConfig(kRoot + "/config/controllers/" + name + ".yaml");
    for (bool on : {true, false}) {
      ay::YokeConfig yoke = shipped;
      yoke.compensate_yoke = on;
      for (double Ja : {0.3, 0.1}) {
        const ay::AdmittanceParams adm{Ja, 0.44, 1.0};
        if (!on && std::string(name) == "hinf" && Ja < 0.2) continue;  // designed compensated: unstable without
        const double settle = 10.0 / (0.44 / (2.0 * (Ja + 0.03))) + 1.0;
        const cd z1 = 1.0 / simulatedFelt(yoke, ctrl, adm, {}, w1, settle);
        const cd z2 = 1.0 / simulatedFelt(yoke, ctrl, adm, {}, w2, settle);
        // Z = Ka + j w Da' - Ja' w^2 + O(w^3): Ja' from the real parts.
        const double felt_Ja = (z1.real() - z2.real()) / (w2 * w2 - w1 * w1);
        std::printf("[simulated felt inertia %s compensation %s] Ja %.2g: felt %.5g (%+.2f %%)\n", name,
                    on ? "on " : "off", Ja, felt_Ja, 100.0 * (felt_Ja / Ja - 1.0));
        if (on) {
          EXPECT_NEAR(felt_Ja / Ja, 1.0, 0.05) << name << " Ja " << Ja;
        } else {
          EXPECT_GT(felt_Ja / Ja, 1.0 + 0.8 * 0.03 / Ja) << name << " Ja " << Ja;  // at least most of Jy on top
        }
      }
    }
  }
}

// The least damped mode admittanceResponse() reports (what the instability detector must cover) is the one a
// brute-force run of the sampled loop shows: the PD at Ja = 0.1 without compensation, the Fig. 7 clench on the
// yoke (Jp 0.05, Dp 5.5, Kp 100: unstable), iterated x[k+1] = Phi x[k] from a generic state; the growth rate from
// the norm's slope and the frequency from the zero crossings of theta_y over the last 4 s of 40 s (long enough
// for the dominant mode to swamp the others).
TEST(FeltAdmittance, DominantModeIsTheOscillationOfTheIteratedSampledLoop) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::ControllerConfig pd = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  ay::YokeLoopSpec spec = ay::withYokeCompensation(ay::safeImpedanceLoop(yoke, pd), false);
  spec.admittance = {0.1, 0.44, 1.0};
  const ay::PilotImpedance clench{0.05, 5.5, 100.0};
  const std::vector<double> omega{0.1, 1.0, 10.0};
  const ay::AdmittanceResponse r =
      ay::admittanceResponse(spec, omega, ay::LoopDomain::kDiscrete, 0.1, 0.1, clench);
  ASSERT_FALSE(r.closed_stable);
  ASSERT_GT(r.dominant_growth, 0.0);
  ay::YokeLoopSpec s = spec;
  s.plant.Jy += clench.Jp;
  s.pilot_Kp = clench.Kp;
  s.pilot_Dp = clench.Dp;
  ay::DiscreteYokeLoop loop(s);
  const Eigen::MatrixXd Phi = loop.transition(0.0, 0.0);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(Phi.rows(), 1.0, 2.0);
  const double T = s.sample_time;
  const int n = 40000, tail = 4000;
  int crossings = 0;
  double prev = 0.0, log_norm_start = 0.0;
  for (int k = 0; k < n; ++k) {
    x = Phi * x;
    const double nx = x.norm();
    x /= nx;  // keep it finite; the growth is accumulated in the log
    if (k == n - tail) log_norm_start = 0.0;
    if (k >= n - tail) {
      log_norm_start += std::log(nx);
      if (k > n - tail && (x(0) > 0) != (prev > 0)) ++crossings;
    }
    prev = x(0);
  }
  const double growth = log_norm_start / (tail * T);
  const double hz = crossings / (2.0 * tail * T);
  std::printf("[dominant mode] reported %.4g 1/s at %.4g Hz; iterated loop %.4g 1/s at %.4g Hz\n", r.dominant_growth,
              r.dominant_mode_hz, growth, hz);
  EXPECT_NEAR(growth, r.dominant_growth, 0.02 * std::abs(r.dominant_growth));
  EXPECT_NEAR(hz, r.dominant_mode_hz, 1.0 / (tail * T));  // one zero crossing of resolution
  EXPECT_LT(r.dominant_mode_hz, 5.0);  // below 5 Hz: the former 5-40 Hz detector band missed it (test_detector_band)
}
