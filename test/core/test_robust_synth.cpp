// Structured H-infinity synthesis: generalized plant against an independent transfer-function computation,
// the sampled-loop matrix against the discrete return difference, the optimizer's result against the exact
// (Hamiltonian) H-infinity norm, reproducibility, and the weights file.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <string>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/robust/hinf_norm.h"
#include "active_yoke/core/robust/synth.h"
#include "active_yoke/core/model/yoke_plant.h"

using namespace active_yoke;
using cd = std::complex<double>;

namespace {

// PD of eq. (2): A = -1/tau, B = [0, 1/tau, 0], C = [Kv/tau], D = [Kp, -Kv/tau, 0].
StateSpace pdRealization(double Kp, double Kv, double tau) {
  Eigen::MatrixXd A(1, 1), B(1, 3), C(1, 1), D(1, 3);
  A << -1.0 / tau;
  B << 0.0, 1.0 / tau, 0.0;
  C << Kv / tau;
  D << Kp, -Kv / tau, 0.0;
  return StateSpace(A, B, C, D);
}

cd pade(double tau, cd s) { return (1.0 - s * tau / 2.0) / (1.0 + s * tau / 2.0); }

// Plant column C_m -> (theta_y, theta_m, C_mes) times the hold and delay Pade factors.
Eigen::Vector3cd delayedPlantTf(const YokePlantParams& p, double T, int d, cd s) {
  const Eigen::MatrixXcd G = yokePlantModel(p).evaluate(s);
  Eigen::Vector3cd g = G.col(plant_index::kMotorTorque);
  return g * pade(T / 2.0, s) * (d > 0 ? pade(d * T, s) : cd(1.0));
}

cd w1Tf(const SynthWeights& w, cd s) {
  return (s * s + 2.0 * w.zeta * w.wn * s + w.wn * w.wn) / ((s + w.eps) * (s + 2.0 * w.zeta * w.wn));
}
cd w2Tf(const SynthWeights& w, cd s) {
  const cd r = (1.0 + s / w.w2_corner) / (1.0 + s / w.w2_high);
  return w.w2_gain * r * r;
}

std::string writeTemp(const std::string& text) {
  const std::string path = ::testing::TempDir() + "synth_weights_test.yaml";
  std::ofstream(path) << text;
  return path;
}

// One synthesis shared by the tests below (a few seconds).
const SynthResult& synthesized() {
  static const SynthResult r = [] {
    SynthOptions o;
    o.seed = 7;
    o.starts = 3;
    return synthesize(SynthWeights{}, o);
  }();
  return r;
}

}  // namespace

TEST(SynthPlant, ClosedWithPdReproducesAnalyticWeightedSAndKS) {
  const YokePlantParams plant;
  const SynthWeights w;
  const double T = 1e-3, Kp = 150.0, Kv = 4.8, tau = 1e-3;
  const int d = 1;
  const GeneralizedPlant gp = buildGeneralizedPlant(plant, w, T, d);
  const StateSpace Tzw = closeLoop(gp, pdRealization(Kp, Kv, tau));
  ASSERT_EQ(Tzw.inputs(), 1);
  ASSERT_EQ(Tzw.outputs(), 2);
  for (double omega : {0.3, 12.0, 35.0, 123.0, 900.0, 4000.0}) {
    const cd s(0.0, omega);
    const Eigen::Vector3cd P = delayedPlantTf(plant, T, d, s);
    // y = (r - theta_y, theta_m, C_mes), u = K y: u = K1 r / (1 + K1 P1 - K2 P2 - K3 P3).
    const cd K1 = Kp, K2 = -Kv * s / (tau * s + 1.0), K3 = 0.0;
    const cd KS = K1 / (1.0 + K1 * P(0) - K2 * P(1) - K3 * P(2));
    const cd S = 1.0 - P(0) * KS;
    const Eigen::MatrixXcd got = Tzw.evaluate(s);
    const cd z1 = w1Tf(w, s) * S, z2 = w2Tf(w, s) * KS;
    EXPECT_NEAR(std::abs(got(0, 0) - z1), 0.0, 1e-9 * std::max(1.0, std::abs(z1))) << "omega " << omega;
    EXPECT_NEAR(std::abs(got(1, 0) - z2), 0.0, 1e-9 * std::max(1.0, std::abs(z2))) << "omega " << omega;
  }
}

TEST(SynthPlant, CanonicalPdHasThePdTransferFunction) {
  const PdGains pd;
  const StateSpace K = pdCanonicalController(pd);
  for (double omega : {1.0, 100.0, 3000.0}) {
    const cd s(0.0, omega);
    const Eigen::MatrixXcd k = K.evaluate(s);
    EXPECT_NEAR(std::abs(k(0, 0) - pd.Kp), 0.0, 1e-9 * pd.Kp);
    const cd kv = -pd.Kv * s / (pd.tau_v * s + 1.0);
    EXPECT_NEAR(std::abs(k(0, 1) - kv), 0.0, 1e-9 * std::abs(kv));
    EXPECT_NEAR(std::abs(k(0, 2)), 0.0, 1e-12);
  }
}

TEST(SynthPlant, LoopEigenvaluesAreZerosOfTheReturnDifference) {
  // Continuous: 1 - K(s) M P(s) = 0 at every closed-loop eigenvalue, M = diag(-1, 1, 1).
  const YokePlantParams plant;
  const double T = 1e-3;
  const int d = 2;
  const StateSpace K = pdRealization(150.0, 4.8, 1e-3);
  const Eigen::VectorXcd lam = loopMatrix(delayedPlant(plant, T, d), K).eigenvalues();
  for (Eigen::Index i = 0; i < lam.size(); ++i) {
    const Eigen::Vector3cd P = delayedPlantTf(plant, T, d, lam(i));
    const Eigen::MatrixXcd k = K.evaluate(lam(i));
    const cd L = -k(0, 0) * P(0) + k(0, 1) * P(1) + k(0, 2) * P(2);
    EXPECT_LT(std::abs(1.0 - L), 1e-6 * (1.0 + std::abs(L))) << "lambda " << lam(i);
  }
  // Discrete: 1 - Kd(z) M Pd(z) z^-d = 0 at every eigenvalue of the sampled loop (none of them is 0 here).
  const Eigen::VectorXcd mu = sampledLoopMatrix(plant, K, T, d).eigenvalues();
  const StateSpace full = yokePlantModel(plant);
  const StateSpace pd = discretizeZoh(StateSpace(full.A, full.B.col(1), full.C, full.D.col(1)), T);
  const StateSpace kd = discretizeTustin(K, T);
  int checked = 0;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    if (std::abs(mu(i)) < 1e-6) continue;
    const Eigen::MatrixXcd P = pd.evaluate(mu(i));
    const Eigen::MatrixXcd k = kd.evaluate(mu(i));
    const cd L = (-k(0, 0) * P(0, 0) + k(0, 1) * P(1, 0) + k(0, 2) * P(2, 0)) * std::pow(mu(i), -d);
    EXPECT_LT(std::abs(1.0 - L), 1e-6 * (1.0 + std::abs(L))) << "z " << mu(i);
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(SynthHinfstruct, ImprovesOnThePdAndMatchesTheExactNorm) {
  const SynthResult& r = synthesized();
  EXPECT_TRUE(r.stable_continuous);
  EXPECT_TRUE(r.stable_discrete);
  EXPECT_LT(r.spectral_radius, 1.0);
  EXPECT_LE(r.spectral_abscissa, -r.options.stability_margin + 1e-6);
  EXPECT_LT(r.gamma, r.gamma_pd);
  ASSERT_EQ(static_cast<int>(r.start_gammas.size()), r.options.starts + 1);

  // Exact norm of the closed loop (Hamiltonian iteration) of the returned controller.
  const SynthWeights w;
  const GeneralizedPlant gp = buildGeneralizedPlant(r.options.plant, w, 1.0 / r.options.rate_hz,
                                                    r.options.delay_samples);
  const StateSpace Tzw = closeLoop(gp, r.controller());
  const HinfNormResult exact = hinfNorm(Tzw);
  EXPECT_TRUE(exact.stable);
  EXPECT_NEAR(r.gamma, exact.norm, 1e-4 * exact.norm);
  EXPECT_LE(r.gamma_grid, exact.norm * (1.0 + 1e-9));
  // Structural lower bound: at s -> inf, S = 1, W1 = 1 and z2 = W2(inf) D_K(e).
  const double w2_inf = w.w2_gain * std::pow(w.w2_high / w.w2_corner, 2);
  EXPECT_GE(exact.norm, std::hypot(1.0, w2_inf * r.D(0, 0)) * (1.0 - 1e-9));

  // The PD's own gamma, recomputed exactly, is what the result reports.
  const HinfNormResult pd = hinfNorm(closeLoop(gp, pdRealization(150.0, 4.8, 1e-3)));
  EXPECT_NEAR(r.gamma_pd, pd.norm, 1e-4 * pd.norm);
  std::printf("gamma %.6g at %.6g rad/s (PD %.6g), abscissa %.4g 1/s, radius %.6f, %d evaluations, %.2f s\n",
              r.gamma, r.peak_frequency, r.gamma_pd, r.spectral_abscissa, r.spectral_radius, r.iterations,
              r.seconds);
  for (double g : r.start_gammas) std::printf("  start gamma %.6g\n", g);
  std::printf("A [[%.6g, %.6g], [%.6g, %.6g]]\n", r.A(0, 0), r.A(0, 1), r.A(1, 0), r.A(1, 1));
  std::printf("B [[%.6g, %.6g, %.6g], [%.6g, %.6g, %.6g]]\n", r.B(0, 0), r.B(0, 1), r.B(0, 2), r.B(1, 0),
              r.B(1, 1), r.B(1, 2));
  std::printf("D [%.6g, %.6g, %.6g]\n", r.D(0, 0), r.D(0, 1), r.D(0, 2));
}

TEST(SynthHinfstruct, SameSeedSameController) {
  const SynthResult& a = synthesized();
  SynthOptions o = a.options;
  const SynthResult b = synthesize(SynthWeights{}, o);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(a.D, b.D);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.start_gammas, b.start_gammas);
}

TEST(SynthIo, WrittenControllerLoadsWithTheRuntimeLoader) {
  const SynthResult& r = synthesized();
  const std::string path = ::testing::TempDir() + "hinf_synth_test.yaml";
  writeControllerYaml(r, path, "test run\nsecond line");
  const ControllerConfig c = loadControllerConfig(path);
  ASSERT_EQ(c.type, ControllerConfig::Type::kStateSpace);
  EXPECT_EQ(c.name, "hinf");
  const StateSpace& k = c.state_space.system;
  EXPECT_FALSE(k.isDiscrete());
  EXPECT_TRUE(k.A.isApprox(r.A, 1e-15));
  EXPECT_TRUE(k.B.isApprox(r.B, 1e-15));
  EXPECT_TRUE(k.C.isApprox(r.C, 1e-15));
  EXPECT_TRUE(k.D.isApprox(r.D, 1e-15));
  std::remove(path.c_str());
}

TEST(SynthIo, ShippedWeightsFileLoads) {
  const SynthWeights w = loadSynthWeights(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/synth_weights.yaml");
  EXPECT_EQ(w.wn, 35.0);
  EXPECT_EQ(w.w2_corner, 900.0);
  EXPECT_NO_THROW(validate(w));
}

TEST(SynthIo, WeightErrorsNameTheKey) {
  auto message = [](const std::string& text) -> std::string {
    try {
      loadSynthWeights(writeTemp(text));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("wn: -3\n").find("wn = -3"), std::string::npos);
  EXPECT_NE(message("zeta: 0\n").find("zeta"), std::string::npos);
  EXPECT_NE(message("wn: 35\neps: 40\n").find("eps = 40"), std::string::npos);
  EXPECT_NE(message("w2_corner: 900\nw2_high: 800\n").find("w2_high = 800"), std::string::npos);
  EXPECT_NE(message("w2_gain: abc\n").find("w2_gain"), std::string::npos);
  EXPECT_NE(message("w2_gian: 1\n").find("w2_gian"), std::string::npos);
  EXPECT_EQ(message("wn: 30\nzeta: 0.5\n"), "");
}
