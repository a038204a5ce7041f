// SafeImpedanceCheck: its limit is h6's jaLimit() times the safety factor, and that limit is confirmed by an
// independent brute-force oracle: the sampled closed loop assembled here from the plant model (ZOH), the PD law
// written out by hand (Tustin), Yref (Tustin) and the one-sample command delay, its spectral radius evaluated on
// a grid of the pilot envelope. Also: the refusal message, the cache, unstable controllers, the shipped files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/model/yoke_plant.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

// The independent oracle below builds the loop of eq. (2) without yoke compensation, so the check is run on the
// shipped config with compensation off (the compensated loop is checked against simulation in
// test_felt_admittance).
ay::YokeConfig shippedYoke() {
  ay::YokeConfig y = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  y.compensate_yoke = false;
  return y;
}
ay::ControllerConfig shippedController(const std::string& name) {
  return ay::loadControllerConfig(kRoot + "/config/controllers/" + name + ".yaml");
}

// ---------------------------------------------------------------- brute-force oracle (PD only)
// x = (plant 4, PD rate filter 1, Yref 2, delayed command 1). Sample k: C_mes[k] -> theta_ref[k] (Yref with
// direct feedthrough), C_m[k] = PD(theta_ref[k] - theta_y[k], theta_m[k]), applied during [k + 1, k + 2).
// With yoke compensation (Jc > 0) the admittance model runs Ja - Jc and theta_ref = theta + lead omega of its
// state: Tustin of (1 + lead s) / ((Ja - Jc) s^2 + Da s + Ka) (the trapezoid in physical coordinates has that
// transfer function).
double oracleSpectralRadius(const ay::YokePlantParams& plant, const ay::PdGains& pd, double T, double Ja, double Da,
                            double Ka, double Jp, double Kp, double Dp, double Jc = 0.0, double lead = 0.0) {
  Ja -= Jc;
  ay::PilotImpedance pilot;
  pilot.Jp = Jp;
  pilot.Kp = Kp;
  pilot.Dp = Dp;
  const ay::StateSpace P = ay::discretizeZoh(ay::yokePlantModel(plant, pilot), T);
  // PD, eq. (2): C_m = Kp e - Kv s / (tau s + 1) theta_m; state v' = (theta_m - v) / tau,
  // Kv s/(tau s + 1) theta_m = (Kv / tau) (theta_m - v).
  Eigen::MatrixXd a(1, 1), b(1, 2), c(1, 1), d(1, 2);
  a << -1.0 / pd.tau_v;
  b << 0.0, 1.0 / pd.tau_v;
  c << pd.Kv / pd.tau_v;
  d << pd.Kp, -pd.Kv / pd.tau_v;
  const ay::StateSpace K = ay::discretizeTustin(ay::StateSpace(a, b, c, d), T);
  Eigen::MatrixXd ya(2, 2), yb(2, 1), yc(1, 2), yd(1, 1);
  ya << 0.0, 1.0, -Ka / Ja, -Da / Ja;
  yb << 0.0, 1.0 / Ja;
  yc << 1.0, lead;
  yd << 0.0;
  const ay::StateSpace Y = ay::discretizeTustin(ay::StateSpace(ya, yb, yc, yd), T);

  const int n = 8;
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, n);
  // Measurements as rows of x: theta_y, theta_m, C_mes (the plant has no feedthrough).
  Eigen::MatrixXd Cm = Eigen::MatrixXd::Zero(3, n);
  Cm.leftCols(4) = P.C;
  // theta_ref[k] = Yc xy + Yd C_mes[k]
  Eigen::RowVectorXd theta_ref = Eigen::RowVectorXd::Zero(n);
  theta_ref.segment(5, 2) = Y.C.row(0);
  theta_ref += Y.D(0, 0) * Cm.row(2);
  // PD inputs: e = theta_ref - theta_y, theta_m
  Eigen::MatrixXd e(2, n);
  e.row(0) = theta_ref - Cm.row(0);
  e.row(1) = Cm.row(1);
  Eigen::RowVectorXd cmd = Eigen::RowVectorXd::Zero(n);
  cmd(4) = K.C(0, 0);
  cmd += K.D.row(0) * e;
  // Plant: driven by the delayed command (input 1 = C_m, input 0 = pilot torque, 0 here).
  Phi.block(0, 0, 4, 4) = P.A;
  Phi.block(0, 7, 4, 1) = P.B.col(1);
  Phi.row(4) = K.B.row(0) * e;
  Phi(4, 4) += K.A(0, 0);
  Phi.block(5, 0, 2, n) = Y.B * Cm.row(2);
  Phi.block(5, 5, 2, 2) += Y.A;
  Phi.row(7) = cmd;
  return Phi.eigenvalues().cwiseAbs().maxCoeff();
}

// Largest spectral radius over a grid of the envelope (Kp fixed at its only value when Kp_max = 0).
double oracleWorst(const ay::YokeConfig& y, const ay::PdGains& pd, double Ja, double Da, double Ka,
                   const ay::PilotEnvelopeBox& env, int n = 11) {
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < (env.Kp_max > 0 ? n : 1); ++k) {
        const double Jp = env.Jp_max * i / (n - 1);
        const double Dp = env.Dp_min + (env.Dp_max - env.Dp_min) * j / (n - 1);
        const double Kp = env.Kp_max * k / (n - 1);
        worst = std::max(worst, oracleSpectralRadius(y.plant, pd, y.samplePeriod(), Ja, Da, Ka, Jp, Kp, Dp));
      }
  return worst;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

// The oracle itself reproduces h6's loop at single points (so a disagreement below means the search, not the model).
TEST(SafeImpedanceOracle, MatchesThePilotGrowthOfTheAnalysisLoop) {
  const ay::YokeConfig y = shippedYoke();
  const ay::ControllerConfig pd = shippedController("pd");
  const ay::YokeLoopSpec spec = ay::safeImpedanceLoop(y, pd);
  for (double Ja : {0.05, 0.2, 1.0})
    for (double Jp : {0.0, 0.06})
      for (double Dp : {0.0, 5.5, 10.0}) {
        const double mine = oracleSpectralRadius(y.plant, pd.pd, y.samplePeriod(), Ja, 0.44, 1.0, Jp, 0.0, Dp);
        const double theirs = 1.0 + ay::pilotGrowth(spec, ay::LoopDomain::kDiscrete, Ja, Jp, 0.0, Dp);
        EXPECT_NEAR(mine, theirs, 1e-9) << "Ja " << Ja << " Jp " << Jp << " Dp " << Dp;
      }
}

// The shipped config compensates the yoke (every Ja felt): the check runs the compensated loop, which the
// oracle builds from the closed forms (Ja - Jy, lead = f/k + Kv/Kp for the PD), and its message says "felt".
TEST(SafeImpedance, ShippedCompensatedCheckIsTheCompensatedLoopAndSaysFelt) {
  const ay::YokeConfig y = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  ASSERT_TRUE(y.compensate_yoke) << "config/yoke.yaml ships admittance.compensate_yoke: true";
  const ay::ControllerConfig pd = shippedController("pd");
  const double Jc = y.plant.Jy, lead = y.plant.f / y.plant.k + pd.pd.Kv / pd.pd.Kp;
  const ay::YokeLoopSpec spec = ay::safeImpedanceLoop(y, pd);
  for (double Ja : {0.05, 0.2, 1.0})
    for (double Jp : {0.0, 0.06})
      for (double Dp : {0.0, 10.0}) {
        const double mine = oracleSpectralRadius(y.plant, pd.pd, y.samplePeriod(), Ja, 0.44, 1.0, Jp, 0.0, Dp, Jc, lead);
        const double theirs = 1.0 + ay::pilotGrowth(spec, ay::LoopDomain::kDiscrete, Ja, Jp, 0.0, Dp);
        EXPECT_NEAR(mine, theirs, 1e-9) << "Ja " << Ja << " Jp " << Jp << " Dp " << Dp;
      }
  const ay::SafeImpedanceCheck check(y, pd);
  const ay::JaLimitResult r = check.limit(0.44, 1.0);
  ASSERT_TRUE(r.found);
  const double tol = check.searchOptions().rel_tol;
  auto worst = [&](double Ja) {
    double w = 0.0;
    for (int i = 0; i <= 12; ++i)
      for (int j = 0; j <= 10; ++j)
        w = std::max(w, oracleSpectralRadius(y.plant, pd.pd, y.samplePeriod(), Ja, 0.44, 1.0, 0.06 * i / 12,
                                             0.0, 10.0 * j / 10, Jc, lead));
    return w;
  };
  EXPECT_LT(worst(r.Ja_min), 1.0);
  EXPECT_GT(std::max(worst(r.Ja_min / (1 + 2 * tol)),
                     oracleSpectralRadius(y.plant, pd.pd, y.samplePeriod(), r.Ja_min / (1 + 2 * tol), 0.44, 1.0,
                                          r.worst_Jp, r.worst_Kp, r.worst_Dp, Jc, lead)), 1.0);
  const auto why = check.check({0.5 * check.smallestSafeJa(0.44, 1.0), 0.44, 1.0});
  ASSERT_TRUE(why);
  EXPECT_TRUE(contains(*why, "kg.m^2 (felt) is below the smallest safe Ja")) << *why;
  std::printf("[safe impedance, PD, compensated] Ja_min %.4g kg.m^2 felt, safe Ja %.4g kg.m^2 felt\n", r.Ja_min,
              check.smallestSafeJa(0.44, 1.0));
}

TEST(SafeImpedance, LimitIsTheFactorTimesJaLimitAndTheOracleConfirmsIt) {
  const ay::YokeConfig y = shippedYoke();
  const ay::ControllerConfig pd = shippedController("pd");
  const ay::SafeImpedanceCheck check(y, pd);
  for (const auto& dk : {std::make_pair(0.44, 1.0), std::make_pair(2.0, 0.0), std::make_pair(1.0, 5.0), std::make_pair(0.1, 10.0)}) {
    const double Da = dk.first, Ka = dk.second;
    ay::YokeLoopSpec spec = ay::safeImpedanceLoop(y, pd);
    spec.admittance.Da = Da;
    spec.admittance.Ka = std::max(Ka, 1e-3);  // the check's neutral-mode spring for Ka = 0 (header)
    const ay::JaLimitResult direct = ay::jaLimit(spec, check.envelope(), check.searchOptions());
    EXPECT_DOUBLE_EQ(check.smallestSafeJa(Da, Ka), y.pilot_envelope.margin_factor * direct.Ja_min);
    if (!direct.found) {
      // Stable down to the bottom of the search range: every admissible Ja is safe, and really stable.
      ASSERT_DOUBLE_EQ(direct.Ja_min, check.searchOptions().Ja_lo) << "Da " << Da << " Ka " << Ka;
      EXPECT_LE(check.smallestSafeJa(Da, Ka), y.admittance_limits.Ja_min);
      EXPECT_LT(oracleWorst(y, pd.pd, direct.Ja_min, Da, spec.admittance.Ka, check.envelope()), 1.0)
          << "Da " << Da << " Ka " << Ka;
      continue;
    }

    // Independent oracle: stable on the whole grid at Ja_min (an upper bound), some pilot unstable just below.
    const double tol = check.searchOptions().rel_tol;
    EXPECT_LT(oracleWorst(y, pd.pd, direct.Ja_min, Da, spec.admittance.Ka, check.envelope()), 1.0)
        << "Da " << Da << " Ka " << Ka;
    const double below = direct.Ja_min / (1.0 + 2.0 * tol);
    const double at_worst = oracleSpectralRadius(y.plant, pd.pd, y.samplePeriod(), below, Da, spec.admittance.Ka, direct.worst_Jp,
                                                 direct.worst_Kp, direct.worst_Dp);
    EXPECT_GT(std::max(at_worst, oracleWorst(y, pd.pd, below, Da, spec.admittance.Ka, check.envelope(), 21)), 1.0)
        << "Da " << Da << " Ka " << Ka;
  }
}

// Ka = 0: the oracle shows the neutral mode (an eigenvalue at 1, not beyond), and the check does not refuse it.
TEST(SafeImpedance, NoSpringIsNeutralNotUnstable) {
  const ay::YokeConfig y = shippedYoke();
  const ay::ControllerConfig pd = shippedController("pd");
  EXPECT_NEAR(oracleSpectralRadius(y.plant, pd.pd, y.samplePeriod(), 1.0, 2.0, 0.0, 0.0, 0.0, 0.0), 1.0, 1e-9);
  const ay::SafeImpedanceCheck check(y, pd);
  EXPECT_TRUE(std::isfinite(check.smallestSafeJa(2.0, 0.0)));
  const auto why = check.check({1.0, 2.0, 0.0});
  EXPECT_FALSE(why) << *why;
}

TEST(SafeImpedance, RefusesBelowTheSafeJaWithTheLimitNamedAcceptsAbove) {
  const ay::YokeConfig y = shippedYoke();
  const ay::SafeImpedanceCheck check(y, shippedController("pd"));
  const double safe = check.smallestSafeJa(0.44, 1.0);
  ASSERT_TRUE(std::isfinite(safe));
  EXPECT_FALSE(check.check({safe * 1.001, 0.44, 1.0}));
  const auto why = check.check({safe * 0.95, 0.44, 1.0});
  ASSERT_TRUE(why);
  // The limit is printed rounded up to 3 significant digits, so asking for the printed number succeeds.
  const double scale = std::pow(10.0, std::floor(std::log10(safe)) - 2.0);
  const double printed = std::ceil(safe / scale - 1e-9) * scale;
  std::ostringstream limit;
  limit << "smallest safe Ja = " << printed << " kg.m^2";
  EXPECT_TRUE(contains(*why, limit.str())) << *why;
  EXPECT_TRUE(contains(*why, "Da = 0.44 N.m.s/rad, Ka = 1 N.m/rad")) << *why;
  EXPECT_TRUE(contains(*why, "Jp <= 0.06 kg.m^2")) << *why;
  EXPECT_TRUE(contains(*why, "safety factor 1.2")) << *why;
  EXPECT_FALSE(check.check({printed, 0.44, 1.0})) << "the printed limit " << printed << " is refused";
  // Between Ja_min and factor * Ja_min: stable for every pilot (oracle) but inside the safety factor: refused.
  const double inside = 1.1 * check.limit(0.44, 1.0).Ja_min;
  EXPECT_LT(oracleWorst(y, shippedController("pd").pd, inside, 0.44, 1.0, check.envelope()), 1.0);
  EXPECT_TRUE(check.check({inside, 0.44, 1.0}));
}

TEST(SafeImpedance, SafetyFactorScalesTheLimit) {
  ay::YokeConfig y = shippedYoke();
  y.pilot_envelope.margin_factor = 1.0;
  const ay::SafeImpedanceCheck one(y, shippedController("pd"));
  y.pilot_envelope.margin_factor = 1.5;
  const ay::SafeImpedanceCheck one_and_half(y, shippedController("pd"));
  // The search range scales with 1/factor, so the Ja_min found may differ within the tolerance.
  EXPECT_NEAR(one_and_half.smallestSafeJa(0.44, 1.0) / one.smallestSafeJa(0.44, 1.0), 1.5,
              1.5 * 2.0 * one.searchOptions().rel_tol);
}

TEST(SafeImpedance, CachesPerDampingAndStiffness) {
  const ay::SafeImpedanceCheck check(shippedYoke(), shippedController("pd"));
  EXPECT_EQ(check.computations(), 0u);
  const auto first = check.check({0.1, 0.44, 1.0});
  EXPECT_EQ(check.computations(), 1u);
  for (double Ja : {0.05, 0.1, 0.5, 2.0}) check.check({Ja, 0.44, 1.0});
  EXPECT_EQ(check.computations(), 1u) << "a new Ja with the same Da, Ka must not search again";
  EXPECT_EQ(check.check({0.1, 0.44, 1.0}), first);
  check.check({0.1, 0.5, 1.0});
  EXPECT_EQ(check.computations(), 2u);
}

TEST(SafeImpedance, ControllerUnstableForSomePilotAtEveryJaIsAlwaysRefused) {
  const ay::YokeConfig y = shippedYoke();
  // hinf_paper (eq. (5) as printed) is unstable on our plant without pilot damping.
  const ay::SafeImpedanceCheck check(y, shippedController("hinf_paper"));
  EXPECT_FALSE(std::isfinite(check.smallestSafeJa(0.44, 1.0)));
  const auto why = check.check({y.admittance_limits.Ja_max, 0.44, 1.0});
  ASSERT_TRUE(why);
  EXPECT_TRUE(contains(*why, "no Ja up to")) << *why;
  EXPECT_TRUE(contains(*why, "controller hinf_paper")) << *why;
  // The PD with a stiff pilot in the envelope: independent confirmation that even Ja = 1 is unstable.
  ay::YokeConfig stiff = y;
  stiff.pilot_envelope.Kp_max = 400.0;
  stiff.pilot_envelope.Dp_min = 2.0;
  const ay::SafeImpedanceCheck pd_stiff(stiff, shippedController("pd"));
  EXPECT_TRUE(pd_stiff.check({1.0, 0.44, 1.0}));
  EXPECT_GT(oracleSpectralRadius(y.plant, shippedController("pd").pd, y.samplePeriod(), 1.0, 0.44, 1.0, 0.03, 200.0,
                                 6.0),
            1.0);
}

TEST(SafeImpedance, ShippedDefaultsStartAndThePaperVerdictsHold) {
  const ay::YokeConfig y = shippedYoke();
  // The default start-up (PD, config admittance) must pass, or the suite would not start.
  const ay::SafeImpedanceCheck pd(y, shippedController("pd"));
  const auto startup = pd.check(y.admittance);
  EXPECT_FALSE(startup) << *startup;
  // Fig. 7: the PD at the performance objective Ja = 0.1 is refused, and some envelope pilot does destabilize it.
  EXPECT_TRUE(pd.check({0.1, 0.44, 1.0}));
  EXPECT_GT(oracleWorst(y, shippedController("pd").pd, 0.1, 0.44, 1.0, pd.envelope()), 1.0);
  // Fig. 15 (the shipped config: compensation on, Ja felt): the shipped H-infinity controller reaches Ja = 0.1
  // safely; the PD, compensated, is refused there (by a hair: its safe felt Ja is about 0.1005).
  const ay::YokeConfig compensated = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  ASSERT_TRUE(compensated.compensate_yoke);
  const ay::SafeImpedanceCheck hinf(compensated, shippedController("hinf"));
  const auto hinf_01 = hinf.check({0.1, 0.44, 1.0});
  EXPECT_FALSE(hinf_01) << *hinf_01;
  const auto hinf_start = hinf.check(compensated.admittance);
  EXPECT_FALSE(hinf_start) << *hinf_start;
  const auto pd_01 = ay::SafeImpedanceCheck(compensated, shippedController("pd")).check({0.1, 0.44, 1.0});
  ASSERT_TRUE(pd_01);
  EXPECT_TRUE(contains(*pd_01, "(felt)")) << *pd_01;
  // The shipped H-inf was designed for the compensated loop: without compensation Ja = 0.1 is refused for it.
  const auto hinf_off = ay::SafeImpedanceCheck(y, shippedController("hinf")).check({0.1, 0.44, 1.0});
  ASSERT_TRUE(hinf_off);
  EXPECT_TRUE(contains(*hinf_off, "(of the admittance model")) << *hinf_off;
}

TEST(SafeImpedance, RejectsBadInputAndBadConfiguration) {
  const ay::YokeConfig y = shippedYoke();
  const ay::SafeImpedanceCheck check(y, shippedController("pd"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(check.check({nan, 0.44, 1.0}));
  EXPECT_TRUE(check.check({1.0, -1.0, 1.0}));
  EXPECT_TRUE(check.check({0.0, 0.44, 1.0}));
  ay::YokeConfig bad = y;
  bad.pilot_envelope.margin_factor = 0.9;
  try {
    ay::SafeImpedanceCheck c(bad, shippedController("pd"));
    FAIL() << "margin_factor 0.9 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "pilot_envelope.margin_factor = 0.9")) << e.what();
  }
  bad = y;
  bad.pilot_envelope.Dp_max = -1.0;
  EXPECT_THROW(ay::SafeImpedanceCheck(bad, shippedController("pd")), std::invalid_argument);
}
