// The yoke loop: controller realizations, loop construction, margins in both domains vs brute force,
// Ja limit vs a dense scan, and the admittance responses vs closed-form static gains.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/robust/admittance_response.h"
#include "active_yoke/core/robust/controller_model.h"
#include "active_yoke/core/robust/eigen_balance.h"
#include "active_yoke/core/robust/ja_limit.h"
#include "active_yoke/core/robust/margin.h"

using namespace active_yoke;

namespace {

// The paper's eq. (5) controller as printed (4 significant digits), no scaling.
InnerControllerModel paperHinf() {
  InnerControllerModel c;
  c.type = InnerControllerModel::Type::kStateSpace;
  Eigen::MatrixXd A(2, 2), B(2, 3), C(1, 2), D(1, 3);
  A << -14.85, 388.1, -1.099, -120.8;
  B << -1854, -29.4, 20.79, 471, 12.31, 2.032;
  C << -0.03916, 3.374;
  D << 0.3516, -0.3053, -0.02547;
  c.state_space.system = StateSpace(A, B, C, D);
  return c;
}

// Brute-force oracle (robust.md): scan the boundary of the box [-r, r]^2 for instability and bisect on r.
double bruteMargin(const std::function<double(double, double)>& growth, double r_hi, int per_edge,
                   double* wj = nullptr, double* wa = nullptr) {
  auto unstableOnBoundary = [&](double r, double* a, double* b) {
    double worst = -1e300;
    for (int i = 0; i <= per_edge; ++i) {
      const double s = -r + 2 * r * i / per_edge;
      const double pts[4][2] = {{r, s}, {-r, s}, {s, r}, {s, -r}};
      for (auto& p : pts) {
        const double g = growth(p[0], p[1]);
        if (g > worst) {
          worst = g;
          *a = p[0];
          *b = p[1];
        }
      }
    }
    return worst >= 0.0;
  };
  double a = 0, b = 0;
  if (!unstableOnBoundary(r_hi, &a, &b)) return std::numeric_limits<double>::infinity();
  double lo = 0.0, hi = r_hi;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (unstableOnBoundary(mid, &a, &b) ? hi : lo) = mid;
  }
  unstableOnBoundary(hi, &a, &b);
  if (wj) *wj = a;
  if (wa) *wa = b;
  return hi;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(ControllerModel, PdContinuousAndTustinMatchTransferFunctions) {
  PdGains g;
  const StateSpace c = pdControllerContinuous(g);
  for (double w : {0.5, 30.0, 400.0, 3000.0}) {
    const std::complex<double> s(0.0, w);
    const Eigen::MatrixXcd G = c.frequencyResponse(w);
    EXPECT_NEAR(std::abs(G(0, 0) - g.Kp), 0.0, 1e-9);
    EXPECT_NEAR(std::abs(G(0, 1) + g.Kv * s / (g.tau_v * s + 1.0)), 0.0, 1e-9);
    EXPECT_NEAR(std::abs(G(0, 2)), 0.0, 1e-12);
  }
  // Discrete: the runtime's v[k] = b0 (th[k] - th[k-1]) - a1 v[k-1], i.e. Tustin of s/(tau s + 1).
  const double T = 1e-3;
  InnerControllerModel m;
  m.pd = g;
  const StateSpace d = controllerDiscrete(m, T);
  const double b0 = 2.0 / (2 * g.tau_v + T), a1 = (T - 2 * g.tau_v) / (2 * g.tau_v + T);
  for (double w : {1.0, 100.0, 2000.0}) {
    const std::complex<double> z = std::exp(std::complex<double>(0.0, w * T));
    const std::complex<double> v = b0 * (1.0 - 1.0 / z) / (1.0 + a1 / z);
    EXPECT_NEAR(std::abs(d.frequencyResponse(w)(0, 1) + g.Kv * v), 0.0, 1e-9);
  }
}

TEST(ControllerModel, ScalesAndInverseTustinRoundTrip) {
  InnerControllerModel c = paperHinf();
  c.state_space.input_scale = Eigen::Vector3d(2.0, 3.0, 5.0);
  c.state_space.output_scale = 7.0;
  const StateSpace k = controllerContinuous(c);
  const StateSpace raw = paperHinf().state_space.system;
  const Eigen::MatrixXcd a = k.frequencyResponse(50.0), b = raw.frequencyResponse(50.0);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(std::abs(a(0, j) - 7.0 * c.state_space.input_scale(j) * b(0, j)), 0.0, 1e-9);
  const StateSpace d = discretizeTustin(raw, 1e-3);
  const StateSpace back = inverseTustin(d);
  for (double w : {1.0, 80.0, 900.0})
    EXPECT_LT((back.frequencyResponse(w) - raw.frequencyResponse(w)).norm(), 1e-8 * raw.frequencyResponse(w).norm());
}

TEST(YokeLoop, ContinuousLftMatchesEigenvaluesOfRebuiltLoop) {
  YokeLoopSpec s;
  const ContinuousYokeLoop L = buildContinuousLoop(s);
  // A(d) from the LFT equals the loop rebuilt with the perturbed inertias.
  YokeLoopSpec p = s;
  p.plant.Jy *= 1.4;
  p.admittance.Ja *= 0.7;
  const ContinuousYokeLoop Lp = buildContinuousLoop(p);
  EXPECT_LT((L.A(0.4, -0.3) - Lp.A_nom).norm(), 1e-9 * Lp.A_nom.norm());
  // det(sI - A(d)) = 0 <=> det(I - M diag(d)) = 0: at an eigenvalue of A(d), I - M Delta is singular.
  const Eigen::VectorXcd e = L.A(0.4, -0.3).eigenvalues();
  const Eigen::VectorXcd e0 = L.A_nom.eigenvalues();
  for (int i = 0; i < e.size(); ++i) {
    // Skip eigenvalues the perturbation barely moves (filter/Pade poles): there M(s) sits on a pole of
    // (sI - A_nom)^-1 and the identity is numerically meaningless.
    if ((e0.array() - e(i)).abs().minCoeff() < 1e-3 * std::abs(e(i))) continue;
    const Eigen::Matrix2cd X = Eigen::Matrix2cd::Identity() - L.M(e(i)) * Eigen::Vector2d(0.4, -0.3).asDiagonal();
    const double scale = 1.0 + L.M(e(i)).squaredNorm();
    EXPECT_LT(std::abs(X.determinant()), 1e-9 * scale) << e(i);
  }
}

TEST(YokeLoop, DiscreteLoopMatchesContinuousAtFastSampling) {
  // With T -> small, no delay, the exact discrete loop poles approach e^{lambda T} of the continuous loop.
  YokeLoopSpec s;
  s.sample_time = 1e-5;
  s.command_delay = 0;
  s.model_hold = false;
  DiscreteYokeLoop d(s);
  const ContinuousYokeLoop c = buildContinuousLoop(s);
  const double rho_c = (c.A(0.5, -0.5).eigenvalues().real().maxCoeff());
  const double rho_d = std::log(d.spectralRadius(0.5, -0.5)) / s.sample_time;
  EXPECT_NEAR(rho_d, rho_c, 2e-2 * std::abs(rho_c) + 1e-3);
}

TEST(YokeMargin, PdBothDomainsMatchBruteForce) {
  YokeLoopSpec s;  // PD Kp = 150, Kv = 4.8, Ja0 = 1, Da = 0.44, Ka = 1, T = 1 ms, d = 1
  auto t0 = std::chrono::steady_clock::now();
  const MarginResult mc = continuousMargin(s);
  const double tc = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  const MarginResult md = discreteMargin(s);
  const double td = msSince(t0);
  ASSERT_TRUE(mc.nominal_stable);
  ASSERT_TRUE(md.nominal_stable);

  const ContinuousYokeLoop L = buildContinuousLoop(s);
  auto gc = [&](double a, double b) { return L.A(a, b).eigenvalues().real().maxCoeff(); };
  double bj, ba;
  const double bc = bruteMargin(gc, 0.999, 300, &bj, &ba);
  EXPECT_NEAR(mc.margin, bc, 3e-3);
  EXPECT_LT(mc.verify_gap, 1e-4);
  DiscreteYokeLoop D(s);
  auto gd = [&](double a, double b) { return D.spectralRadius(a, b) - 1.0; };
  double dj, da;
  const double bd = bruteMargin(gd, 0.999, 300, &dj, &da);
  EXPECT_NEAR(md.margin, bd, 3e-3);
  std::printf("[PD  Ja0=1] continuous: margin %.5f (1/mu %.4f) worst (dJp %.4f, dJa %.4f) w* %.3f rad/s, %.1f ms; "
              "brute %.5f\n", mc.margin, mc.peak_mu, mc.worst_dJp, mc.worst_dJa, mc.crossing_frequency, tc, bc);
  std::printf("[PD  Ja0=1] discrete:   margin %.5f worst (dJp %.4f, dJa %.4f) w* %.3f rad/s, %d evals, %.1f ms; "
              "brute %.5f at (%.3f, %.3f)\n", md.margin, md.worst_dJp, md.worst_dJa, md.crossing_frequency,
              md.evaluations, td, bd, dj, da);
}

TEST(YokeMargin, PaperHinfControllerBothDomainsMatchBruteForce) {
  YokeLoopSpec s;
  s.controller = paperHinf();
  const ContinuousYokeLoop L = buildContinuousLoop(s);
  const bool cstable = L.A_nom.eigenvalues().real().maxCoeff() < 0;
  DiscreteYokeLoop D(s);
  const bool dstable = D.spectralRadius(0, 0) < 1;
  const MarginResult mc = continuousMargin(s);
  const MarginResult md = discreteMargin(s);
  EXPECT_EQ(mc.nominal_stable, cstable);
  EXPECT_EQ(md.nominal_stable, dstable);
  std::printf("[Hinf eq.5 as printed] nominal stable: continuous %d, discrete %d (rho %.6f)\n", cstable, dstable,
              D.spectralRadius(0, 0));
  if (cstable) {
    auto gc = [&](double a, double b) { return L.A(a, b).eigenvalues().real().maxCoeff(); };
    const double bc = bruteMargin(gc, 0.999, 300);
    if (std::isfinite(bc)) {
      EXPECT_NEAR(mc.margin, bc, 3e-3);
    }
    std::printf("[Hinf eq.5] continuous: mu margin %.5f worst (%.4f, %.4f) w* %.3f; brute (|d|<1) %.5f\n", mc.margin,
                mc.worst_dJp, mc.worst_dJa, mc.crossing_frequency, bc);
  }
  if (dstable) {
    auto gd = [&](double a, double b) { return D.spectralRadius(a, b) - 1.0; };
    const double bd = bruteMargin(gd, 0.999, 300);
    if (std::isfinite(bd)) EXPECT_NEAR(md.margin, bd, 3e-3);
    else EXPECT_TRUE(std::isinf(md.margin));
    std::printf("[Hinf eq.5] discrete: margin %.5f worst (%.4f, %.4f) w* %.3f; brute %.5f\n", md.margin, md.worst_dJp,
                md.worst_dJa, md.crossing_frequency, bd);
  }
}

TEST(JaLimit, JpOnlyEnvelopeMatchesDenseScan) {
  YokeLoopSpec s;
  PilotEnvelopeBox env;
  env.Jp_max = 0.06;
  JaLimitOptions o;
  o.Ja_lo = 1e-3;
  o.Ja_hi = 5.0;
  o.rel_tol = 1e-3;
  auto t0 = std::chrono::steady_clock::now();
  const JaLimitResult r = jaLimit(s, env, o);
  const double t = msSince(t0);
  ASSERT_TRUE(r.found);
  // Oracle: bisection on Ja with a dense scan of Jp in [0, Jp_max].
  auto stable = [&](double Ja) {
    for (int i = 0; i <= 600; ++i)
      if (pilotGrowth(s, LoopDomain::kDiscrete, Ja, env.Jp_max * i / 600.0, 0.0, 0.0) >= 0) return false;
    return true;
  };
  double lo = o.Ja_lo, hi = o.Ja_hi;
  while (hi / lo - 1 > 1e-4) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? hi : lo) = mid;
  }
  EXPECT_NEAR(r.Ja_min / hi, 1.0, 2e-3);
  EXPECT_GE(pilotGrowth(s, LoopDomain::kDiscrete, r.Ja_min / 1.01, r.worst_Jp, 0, 0), -1e-3);
  std::printf("[ja_limit PD, Jp in [0, 0.06]] Ja_min %.5f kg.m^2 (oracle %.5f), worst Jp %.4f, %d evals, %.1f ms\n",
              r.Ja_min, hi, r.worst_Jp, r.evaluations, t);
}

TEST(JaLimit, ThreeParameterEnvelopeIsNoBetterThanJpOnly) {
  YokeLoopSpec s;
  PilotEnvelopeBox env;
  env.Jp_max = 0.06;
  const JaLimitResult r1 = jaLimit(s, env);
  env.Kp_max = 100.0;
  env.Dp_min = 0.0;
  env.Dp_max = 2.0;
  auto t0 = std::chrono::steady_clock::now();
  const JaLimitResult r3 = jaLimit(s, env);
  const double t = msSince(t0);
  if (!r3.found) {  // unstable even at Ja_hi: then some pilot of the envelope must really destabilize there
    std::printf("[ja_limit 3-param] not found: unstable at Ja_hi, worst Jp %.4f Kp %.2f Dp %.3f\n", r3.worst_Jp,
                r3.worst_Kp, r3.worst_Dp);
    EXPECT_GE(pilotGrowth(s, LoopDomain::kDiscrete, r3.Ja_min, r3.worst_Jp, r3.worst_Kp, r3.worst_Dp), 0.0);
    return;
  }
  // A larger envelope contains the Jp-only one: it cannot allow a smaller Ja.
  EXPECT_GE(r3.Ja_min, r1.Ja_min * (1 - 2e-3));
  // The limit is tight: just below it some pilot in the envelope destabilizes.
  EXPECT_GE(pilotGrowth(s, LoopDomain::kDiscrete, r3.Ja_min / 1.01, r3.worst_Jp, r3.worst_Kp, r3.worst_Dp), -1e-3);
  std::printf("[ja_limit PD, Jp<=0.06, Kp<=100, Dp in [0,2]] Ja_min %.5f (worst Jp %.4f Kp %.2f Dp %.3f), %d evals, "
              "%.1f ms\n", r3.Ja_min, r3.worst_Jp, r3.worst_Kp, r3.worst_Dp, r3.evaluations, t);
}

// The benchmark's 3-parameter case (config/yoke.yaml, config/controllers/pd.yaml, discrete loop, Jp in [0, 0.06],
// Kp in [0, 20], Dp in [2, 10]) against a brute-force oracle that knows nothing of witnesses or ray searches:
// for every pilot of a 13 x 11 x 9 grid (edges included), the smallest stable Ja by its own bisection
// (pilotGrowth builds a fresh loop each call) to 1e-4 relative; the envelope limit is the largest of them.
// jaLimit must agree within 2 rel_tol: no grid pilot may need more than Ja_min (beyond the oracle's 1e-4), and
// Ja_min may exceed the grid maximum only by its own bisection width (rel_tol) plus what the grid can miss
// between its points (the worst pilot here lies on the grid's edges, so little). Also with the witness grid
// cut to the vertices only, so that the verifying box search and the witness loop have to find the worst pilot.
TEST(JaLimit, ThreeParameterEnvelopeMatchesBruteForcePilotGrid) {
  const std::string root = ACTIVE_YOKE_SOURCE_DIR;
  const YokeConfig y = loadYokeConfig(root + "/config/yoke.yaml");
  const ControllerConfig c = loadControllerConfig(root + "/config/controllers/pd.yaml");
  YokeLoopSpec s;
  s.plant = y.plant;
  s.admittance = y.admittance;
  s.controller.type = InnerControllerModel::Type::kPd;
  s.controller.pd = c.pd;
  s.sample_time = y.samplePeriod();
  s.command_delay = 1;
  PilotEnvelopeBox env;
  env.Jp_max = 0.06;
  env.Kp_max = 20.0;
  env.Dp_min = 2.0;
  env.Dp_max = 10.0;
  JaLimitOptions o;  // defaults: Ja in [1e-3, 10], rel_tol 1e-3, discrete

  double oracle = 0.0, oJp = 0, oKp = 0, oDp = 0;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 8; ++k) {
        const double Jp = env.Jp_max * i / 12.0, Kp = env.Kp_max * j / 10.0;
        const double Dp = env.Dp_min + (env.Dp_max - env.Dp_min) * k / 8.0;
        auto stable = [&](double Ja) { return pilotGrowth(s, LoopDomain::kDiscrete, Ja, Jp, Kp, Dp) < 0.0; };
        ASSERT_TRUE(stable(o.Ja_hi)) << "grid pilot unstable at Ja_hi: Jp " << Jp << " Kp " << Kp << " Dp " << Dp;
        if (stable(o.Ja_lo)) continue;
        double lo = o.Ja_lo, hi = o.Ja_hi;
        while (hi / lo - 1 > 1e-4) {
          const double mid = std::sqrt(lo * hi);
          (stable(mid) ? hi : lo) = mid;
        }
        if (hi > oracle) {
          oracle = hi;
          oJp = Jp;
          oKp = Kp;
          oDp = Dp;
        }
      }
  ASSERT_GT(oracle, o.Ja_lo);

  for (int grid : {5, 2}) {
    o.grid_points_per_axis = grid;
    auto t0 = std::chrono::steady_clock::now();
    const JaLimitResult r = jaLimit(s, env, o);
    const double t = msSince(t0);
    ASSERT_TRUE(r.found) << "grid " << grid;
    EXPECT_LE(oracle, r.Ja_min * (1 + 1e-4)) << "grid " << grid;
    EXPECT_LE(r.Ja_min, oracle * (1 + 2 * o.rel_tol)) << "grid " << grid;
    // The reported pilot is in the envelope and really unstable just below Ja_min.
    EXPECT_GE(r.worst_Jp, 0.0);
    EXPECT_LE(r.worst_Jp, env.Jp_max);
    EXPECT_GE(r.worst_Kp, 0.0);
    EXPECT_LE(r.worst_Kp, env.Kp_max);
    EXPECT_GE(r.worst_Dp, env.Dp_min);
    EXPECT_LE(r.worst_Dp, env.Dp_max);
    EXPECT_GE(pilotGrowth(s, LoopDomain::kDiscrete, r.Ja_min / (1 + 2 * o.rel_tol), r.worst_Jp, r.worst_Kp, r.worst_Dp),
              0.0) << "grid " << grid;
    std::printf("[ja_limit PD, Jp<=0.06, Kp<=20, Dp in [2,10], witness grid %d] Ja_min %.6f (oracle %.6f at Jp %.4f "
                "Kp %.1f Dp %.2f), worst Jp %.4f Kp %.2f Dp %.3f, %d evals, %.1f ms\n",
                grid, r.Ja_min, oracle, oJp, oKp, oDp, r.worst_Jp, r.worst_Kp, r.worst_Dp, r.evaluations, t);
  }
}

TEST(AdmittanceResponse, StaticGainsAndBand) {
  YokeLoopSpec s;
  std::vector<double> w;
  for (int i = 0; i <= 400; ++i) w.push_back(1e-3 * std::pow(1e7, i / 400.0));
  for (LoopDomain dom : {LoopDomain::kContinuous, LoopDomain::kDiscrete}) {
    const AdmittanceResponse r = admittanceResponse(s, w, dom, 0.05);
    // Static: minimal admittance theta_y / C_p = 1/Kp; with Yref: 1/Ka + 1/Kp; open loop: the free
    // two-mass has a double integrator, |G| ~ 1/((Jy + Jm) w^2).
    EXPECT_NEAR(std::abs(r.minimal[0]), 1.0 / 150.0, 1e-5);
    EXPECT_NEAR(std::abs(r.closed[0]), 1.0 + 1.0 / 150.0, 1e-4);
    EXPECT_NEAR(std::abs(r.open_loop[0]) * 0.19 * w[0] * w[0], 1.0, 1e-3);
    EXPECT_GT(r.band_max, 0.1);  // DC agreement to 1/Kp = 0.7 %
    EXPECT_LT(r.band_max, 1e3);
    std::printf("[admittance PD %s] |closed/Yref - 1| < 10%% up to %.2f rad/s\n",
                dom == LoopDomain::kContinuous ? "continuous" : "discrete", r.band_max);
  }
}

// balanceForEigenvalues(): an exact similarity (powers of 2), and the eigenvalues of a badly scaled matrix with
// a cluster near z = 1 (the closed yoke loop's situation) come out to 1e-6 against the known spectrum (the
// pair 2e-5 apart is resolved; the loop's margins to z = 1 are 1e-4 and up). Unbalanced the error here is 1e-2.
TEST(EigenBalance, ExactSimilarityAndAccurateClusterNearOne) {
  // M: upper triangular (eigenvalues on its diagonal, known exactly), a near-defective pair 0.9997, 0.99972
  // coupled strongly, scaled by D = diag(10^k) so that ||A|| ~ 1e8 like a loop with a 1e9-gain controller.
  const int n = 8;
  const double lambda[n] = {0.9997, 0.99972, 0.9989, 0.98, 0.95, 0.46, -0.02, 0.3};
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    M(i, i) = lambda[i];
    for (int j = i + 1; j < n; ++j) M(i, j) = 0.3 * std::cos(1.0 + i + 2.0 * j);
  }
  M(0, 1) = 1.0;
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = std::pow(10.0, (i * 5) % 9 - 2);
  // An orthogonal rotation mixes the triangular structure away (eigenvalues unchanged).
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::NullaryExpr(
                                n, n, [](Eigen::Index i, Eigen::Index j) { return std::sin(3.0 * i + 7.0 * j + 1.0); }))
                                .householderQ();
  const Eigen::MatrixXd A = d.asDiagonal() * (Q * M * Q.transpose()) * d.cwiseInverse().asDiagonal();
  Eigen::MatrixXd B = A;
  Eigen::VectorXd scale;
  balanceForEigenvalues(B, &scale);
  // Exact similarity: B == diag(scale)^-1 A diag(scale) bit for bit (scale entries are powers of 2).
  for (int i = 0; i < n; ++i) {
    int e = 0;
    EXPECT_EQ(std::frexp(scale(i), &e), 0.5) << "scale " << scale(i) << " is not a power of 2";
    for (int j = 0; j < n; ++j) EXPECT_EQ(B(i, j), A(i, j) / scale(i) * scale(j));
  }
  EXPECT_LT(B.norm(), 1e-4 * A.norm());
  const Eigen::VectorXcd ev = balancedEigenvalues(A);
  std::vector<double> got, want(lambda, lambda + n);
  for (int i = 0; i < n; ++i) {
    EXPECT_LT(std::abs(ev(i).imag()), 1e-6);
    got.push_back(ev(i).real());
  }
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  const Eigen::VectorXcd raw = A.eigenvalues();
  double raw_err = 0.0;
  for (int i = 0; i < n; ++i) {
    double best = 1e300;
    for (int j = 0; j < n; ++j) best = std::min(best, std::abs(raw(j) - want[i]));
    raw_err = std::max(raw_err, best);
  }
  std::printf("[balance] ||A|| %.3g -> %.3g; largest eigenvalue error unbalanced %.3g\n", A.norm(), B.norm(), raw_err);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(got[i], want[i], 1e-6) << i;
}
