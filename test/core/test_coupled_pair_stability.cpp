// CoupledPairStability: the two-yoke loop joined by a coupling law, against two independent references:
//  - with no coupling, the pair is each yoke on its own: its spectral radius is the larger of the two
//    DiscreteYokeLoop radii (the single-yoke model the safe-impedance check uses, built by other code);
//  - a brute-force time simulation of the runtime itself (YokePlantSim, YokeControlLaw with the PD of pd.yaml,
//    YokeRateEstimator, CouplingLaw, the node's one-cycle coupling delay), which must diverge above the
//    model's stability edge and settle below it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/config/factories.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/coupling/coupling_law.h"  // CouplingMode, CouplingGains
#include "active_yoke/core/hardware/rate_estimator.h"
#include "active_yoke/core/robust/coupled_pair_guard.h"
#include "active_yoke/core/robust/coupled_pair_stability.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

ay::YokeConfig yokeConfig() { return ay::loadYokeConfig(kRoot + "/config/yoke.yaml"); }
ay::ControllerConfig pd() { return ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml"); }

// compensate: yoke compensation of both loops (the shipped config turns it on: every Ja felt).
ay::CoupledPairSpec pairSpec(const ay::AdmittanceParams& a, bool compensate = yokeConfig().compensate_yoke) {
  ay::YokeLoopSpec loop = ay::withYokeCompensation(ay::safeImpedanceLoop(yokeConfig(), pd()), compensate);
  loop.admittance = a;
  ay::CoupledPairSpec s;
  s.pilot = s.copilot = loop;
  s.rate_filter_hz = 100.0;
  return s;
}

// One pilot point as the envelope (the grid is then that point on both yokes), no safety factor.
ay::PilotEnvelope pointEnvelope(double Jp, double Dp) {
  ay::PilotEnvelope e;
  e.Jp_max = Jp;
  e.Kp_max = 0.0;
  e.Dp_min = e.Dp_max = Dp;
  e.margin_factor = 1.0;
  return e;
}

constexpr double kStart = 0.01;  // the copilot yoke's initial displacement [rad]

struct Swing {
  double early = 0.0;  // largest |theta_p - theta_c| over [1.0, 1.5] s [rad]
  double late = 0.0;   // over the last 0.5 s [rad]
};

// Runs the runtime's pair for `seconds` from the copilot yoke displaced by 0.01 rad.
// `delay`: the torque computed from sample k is used by the controllers at sample k + delay (1: lockstep; real
// time accepts up to 3).
Swing simulatePair(ay::CouplingMode mode, const ay::CouplingGains& gains, const ay::AdmittanceParams& a,
                    const ay::PilotImpedance& pilot, double seconds, int delay = 1) {
  const ay::YokeConfig yoke = yokeConfig();
  const ay::ControllerConfig controller = pd();
  const double T = yoke.samplePeriod();
  ay::PilotModel model;
  model.impedance = ay::PilotImpedanceProfile(pilot, {});
  ay::YokePlantSim sims[2] = {ay::YokePlantSim(ay::makePlantSimConfig(yoke), model),
                              ay::YokePlantSim(ay::makePlantSimConfig(yoke), model)};
  ay::ControlLawConfig lc = ay::makeControlLawConfig(yoke);
  ay::YokeControlLaw laws[2] = {ay::YokeControlLaw(ay::makeController(controller, T), a, lc),
                                ay::YokeControlLaw(ay::makeController(controller, T), a, lc)};
  ay::YokeRateEstimator rates[2] = {ay::YokeRateEstimator(T, 100.0), ay::YokeRateEstimator(T, 100.0)};
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  x(0) = x(1) = kStart;
  sims[1].setState(x);
  double tau[2] = {0.0, 0.0};
  std::vector<std::array<double, 2>> computed;  // the coupling torques computed from each sample
  Swing swing;
  const auto n = static_cast<long>(seconds / T);
  for (long k = 0; k < n; ++k) {
    ay::PlantMeasurement m[2];
    ay::CouplingYokeInput in[2];
    for (int i = 0; i < 2; ++i) tau[i] = k >= delay ? computed[static_cast<std::size_t>(k - delay)][i] : 0.0;
    for (int i = 0; i < 2; ++i) {
      m[i] = sims[i].measure();
      if (k == 0) {
        EXPECT_EQ(laws[i].start(m[i].theta_y, m[i].theta_m, m[i].torque_measured), ay::StartResult::kStarted);
      }
      ay::ControlLawInput li;
      li.theta_y = m[i].theta_y;
      li.theta_m = m[i].theta_m;
      li.torque_measured = m[i].torque_measured;
      li.external_torque = tau[i];  // the torque of cycle k - delay (lockstep: k - 1), as the controller uses it
      sims[i].command(laws[i].step(li).torque_command);
      in[i].theta_y = m[i].theta_y;
      in[i].omega_y = rates[i].update(m[i].theta_y);
      in[i].torque_measured = m[i].torque_measured;
      in[i].fresh = true;
    }
    // The laws of coupling_law.h written out (CouplingLaw itself refuses gains beyond the schema's bounds, which
    // the oracle must cross).
    const double dth = in[1].theta_y - in[0].theta_y, dw = in[1].omega_y - in[0].omega_y;
    std::array<double, 2> out{};
    if (mode == ay::CouplingMode::kRigid) {
      const double sync = gains.sync_stiffness * dth + gains.sync_damping * dw;
      out[0] = in[1].torque_measured + sync;
      out[1] = in[0].torque_measured - sync;
    } else {
      out[0] = gains.Kc * dth + gains.Dc * dw;
      out[1] = -out[0];
    }
    computed.push_back(out);
    for (auto& s : sims) s.advance();
    const double apart = std::fabs(m[0].theta_y - m[1].theta_y), t = k * T;
    if (t >= 1.0 && t < 1.5) swing.early = std::max(swing.early, apart);
    if (t >= seconds - 0.5) swing.late = std::max(swing.late, apart);
  }
  return swing;
}

}  // namespace

TEST(CoupledPairStability, WithoutCouplingThePairIsEachYokeOnItsOwn) {
  const ay::AdmittanceParams a{0.2, 2.0, 10.0};
  ay::CoupledPairModel pair(pairSpec(a));
  const ay::YokeLoopSpec loop = pairSpec(a).pilot;
  const ay::PairPilot pilots[] = {{0.0, 0.0, 0.0}, {0.06, 0.0, 10.0}, {0.03, 50.0, 2.0}};
  for (const auto& p : pilots)
    for (const auto& c : pilots) {
      double single[2];
      const ay::PairPilot both[2] = {p, c};
      for (int i = 0; i < 2; ++i) {
        ay::DiscreteYokeLoop one(loop);
        one.setPilot(both[i].Kp, both[i].Dp);
        single[i] = one.spectralRadius(both[i].Jp / loop.plant.Jy, 0.0);
      }
      EXPECT_NEAR(pair.spectralRadius(ay::LinearCoupling{}, p, c), std::max(single[0], single[1]), 1e-9)
          << "pilots Jp " << p.Jp << " / " << c.Jp;
    }
}

TEST(CoupledPairStability, TheSpringLimitMatchesABruteForceSimulationOfTheRuntime) {
  const ay::AdmittanceParams a{0.2, 2.0, 10.0};
  const ay::PilotImpedance hand{0.06, 0.0, 0.0};  // Jp, Dp, Kp: the envelope's heaviest arm, undamped
  ay::CoupledPairStability check(pairSpec(a), pointEnvelope(hand.Jp, hand.Dp));
  const double Dc = 1.0;
  const double edge = check.largestSafe([&](double kc) { return ay::springLinearCoupling(kc, Dc); }, 500.0);
  ASSERT_GT(edge, 0.0);
  ASSERT_LT(edge, 500.0) << "no edge within the schema's range: the test needs another setting";
  std::printf("spring edge Kc = %.2f N.m/rad (Ja 0.2, Dc 1, Jp 0.06)\n", edge);
  ay::CouplingGains g;
  g.Dc = Dc;
  g.Kc = 0.85 * edge;
  const Swing below = simulatePair(ay::CouplingMode::kSpring, g, a, hand, 5.0);
  g.Kc = 1.15 * edge;
  const Swing above = simulatePair(ay::CouplingMode::kSpring, g, a, hand, 5.0);
  std::printf("|theta_p - theta_c| in [1, 1.5] s -> last 0.5 s: %.3g -> %.3g rad at 0.85 edge, %.3g -> %.3g rad at 1.15 edge\n",
              below.early, below.late, above.early, above.late);
  // From 0.01 rad apart: below the edge the difference decays; above it grows until the torque limit holds it.
  EXPECT_LT(below.late, 0.1 * kStart) << "the runtime's pair does not settle below the model's edge";
  EXPECT_LT(below.late, below.early);
  EXPECT_GT(above.late, 2.0 * kStart) << "the runtime's pair does not diverge above the model's edge";
}

TEST(CoupledPairStability, TheRigidSyncLimitMatchesABruteForceSimulationOfTheRuntime) {
  const ay::AdmittanceParams a{0.2, 2.0, 10.0};
  const ay::PilotImpedance hand{0.06, 0.0, 0.0};
  ay::CoupledPairStability check(pairSpec(a), pointEnvelope(hand.Jp, hand.Dp));
  const double Ds = 0.5;
  const double edge = check.largestSafe([&](double ks) { return ay::rigidLinearCoupling(ks, Ds); }, 500.0);
  std::printf("rigid edge sync_stiffness = %.2f N.m/rad (Ja 0.2, sync_damping 0.5, Jp 0.06)\n", edge);
  ASSERT_GT(edge, 0.0);
  ASSERT_LT(edge, 500.0);
  ay::CouplingGains g;
  g.sync_damping = Ds;
  // The schema caps sync_stiffness at 40; the law itself takes any value, so the oracle can go above it.
  g.sync_stiffness = 0.85 * edge;
  const Swing below = simulatePair(ay::CouplingMode::kRigid, g, a, hand, 5.0);
  g.sync_stiffness = 1.15 * edge;
  const Swing above = simulatePair(ay::CouplingMode::kRigid, g, a, hand, 5.0);
  std::printf("|theta_p - theta_c| in [1, 1.5] s -> last 0.5 s: %.3g -> %.3g rad at 0.85 edge, %.3g -> %.3g rad at 1.15 edge\n",
              below.early, below.late, above.early, above.late);
  EXPECT_LT(below.late, 0.1 * kStart) << "the runtime's pair does not settle below the model's edge";
  EXPECT_LT(below.late, below.early);
  EXPECT_GT(above.late, 2.0 * kStart) << "the runtime's pair does not diverge above the model's edge";
}

// Issue 18 (minor): the coupling delay the real-time path accepts. The controller takes the latest coupling torque up
// to 3 cycles old (CouplingTorqueInput::kRealtimeMaxAge). A damped spring (Dc = 6 at Ja = 0.2) shows what the
// lockstep delay alone misses: Kc = 50 N.m/rad is safe with the torque one cycle late (the model's edge 60.5), and
// the runtime simulated that way settles; with it 3 cycles late the simulated runtime diverges, and the check over
// the delays 1..3 (what the coupling node runs in real time) refuses it (its edge 25.3). Below that edge the
// simulation with 3 cycles settles. The model is conservative against the simulation at this damping (the
// simulated pair still settles somewhat above each model edge), never the other way round.
TEST(CoupledPairStability, TheRealtimeCouplingDelayIsCheckedAndAGainSafeOnlyInLockstepIsRefused) {
  const ay::AdmittanceParams a{0.2, 2.0, 10.0};
  const ay::PilotImpedance hand{0.06, 0.0, 0.0};
  const double Dc = 6.0;
  const auto family = [&](double kc) { return ay::springLinearCoupling(kc, Dc); };
  ay::CoupledPairSpec spec = pairSpec(a);
  ay::CoupledPairStability lockstep(spec, pointEnvelope(hand.Jp, hand.Dp));
  spec.max_coupling_delay = 3;  // every delay 1..3
  ay::CoupledPairStability realtime(spec, pointEnvelope(hand.Jp, hand.Dp));
  const double edge1 = lockstep.largestSafe(family, 500.0);
  const double edge_rt = realtime.largestSafe(family, 500.0);
  std::printf("spring edge Kc (Dc 6): delay 1 %.2f, delays 1..3 %.2f N.m/rad\n", edge1, edge_rt);
  ASSERT_GT(edge_rt, 0.0);
  ay::CouplingGains g;
  g.Dc = Dc;
  g.Kc = 50.0;
  ASSERT_LT(g.Kc, edge1);
  ASSERT_GT(g.Kc, edge_rt);
  EXPECT_FALSE(ay::checkCoupledPair(lockstep, "spring", "Kc", "N.m/rad", g.Kc, 500.0, family).has_value());
  const auto why = ay::checkCoupledPair(realtime, "spring", "Kc", "N.m/rad", g.Kc, 500.0, family);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("the largest safe Kc is"), std::string::npos) << *why;
  const Swing one = simulatePair(ay::CouplingMode::kSpring, g, a, hand, 5.0, 1);
  const Swing three = simulatePair(ay::CouplingMode::kSpring, g, a, hand, 5.0, 3);
  g.Kc = 0.85 * edge_rt;
  const Swing below = simulatePair(ay::CouplingMode::kSpring, g, a, hand, 5.0, 3);
  std::printf("|theta_p - theta_c| [1, 1.5] s -> last 0.5 s: Kc 50 delay 1 %.3g -> %.3g, delay 3 %.3g -> %.3g; "
              "0.85 edge delay 3 %.3g -> %.3g rad\n", one.early, one.late, three.early, three.late, below.early,
              below.late);
  EXPECT_LT(one.late, 0.1 * kStart) << "Kc 50 with the torque one cycle late should settle";
  EXPECT_GT(three.late, 2.0 * kStart) << "Kc 50 with the torque three cycles late should diverge";
  EXPECT_LT(below.late, 0.1 * kStart) << "below the real-time edge the 3-cycle runtime should settle";
}

namespace {
ay::CoupledPairStability shippedCheck(const ay::AdmittanceParams& a) {
  return ay::CoupledPairStability(pairSpec(a), yokeConfig().pilot_envelope);
}
// The same without yoke compensation (the paper's Ja, the admittance model's): where the coupling gains were chosen.
ay::CoupledPairStability uncompensatedCheck(const ay::AdmittanceParams& a) {
  return ay::CoupledPairStability(pairSpec(a, false), yokeConfig().pilot_envelope);
}
}  // namespace

TEST(CoupledPairStability, AnUnsafeKcIsRefusedNamingTheLargestSafeValueWhichIsSafeAndTheEdge) {
  ay::CoupledPairStability check = shippedCheck({0.2, 2.0, 10.0});
  const auto family = [](double kc) { return ay::springLinearCoupling(kc, 1.0); };
  const auto why = ay::checkCoupledPair(check, "spring", "Kc", "N.m/rad", 200.0, 500.0, family);
  ASSERT_TRUE(why.has_value()) << "Kc = 200 N.m/rad accepted at Ja = 0.2";
  EXPECT_NE(why->find("Kc = 200 N.m/rad is unsafe for the coupled pair (spring mode)"), std::string::npos) << *why;
  const auto at = why->find("the largest safe Kc is ");
  ASSERT_NE(at, std::string::npos) << *why;
  const double largest = std::strtod(why->c_str() + at + 23, nullptr);
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(largest, 200.0);
  // The named value is safe, 2 % above it is not (the bisection's tolerance is 0.1 %; the message rounds to 6
  // significant digits): the pair with the coupling's gains times margin_factor is at the edge there.
  EXPECT_FALSE(ay::checkCoupledPair(check, "spring", "Kc", "N.m/rad", largest, 500.0, family).has_value()) << *why;
  EXPECT_TRUE(ay::checkCoupledPair(check, "spring", "Kc", "N.m/rad", 1.02 * largest, 500.0, family).has_value());
  EXPECT_TRUE(check.stable(family(largest).scaled(check.marginFactor())));
  EXPECT_FALSE(check.stable(family(1.02 * largest).scaled(check.marginFactor())));
  EXPECT_TRUE(check.stable(family(1.02 * largest))) << "without the safety factor 2 % more is still stable";
}

TEST(CoupledPairStability, TheSyncStiffnessTheCodeCalledUnstableIsRefused) {
  // "50 N.m/rad made that differential mode unstable at Ja = 0.2 kg.m^2" (coupling_law.h): the model agrees, and
  // at Ja = 0.2 rigid coupling is unsafe for the envelope whatever the sync spring (each admittance sees both
  // pilots: the common mode feels half the Ja, the Fig. 7 regime).
  // Without yoke compensation (where that was seen).
  ay::CoupledPairStability check = uncompensatedCheck({0.2, 2.0, 10.0});
  EXPECT_FALSE(check.stable(ay::rigidLinearCoupling(50.0, 0.5)));
  const auto why = ay::checkCoupledPair(check, "rigid", "sync_stiffness", "N.m/rad", 50.0, 40.0,
                                        [](double k) { return ay::rigidLinearCoupling(k, 0.5); });
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("no sync_stiffness is safe"), std::string::npos) << *why;
  // With it (shipped, Ja = 0.2 felt) the pair takes a sync spring, but 50 N.m/rad is still refused.
  ay::CoupledPairStability felt = shippedCheck({0.2, 2.0, 10.0});
  EXPECT_FALSE(felt.stable(ay::rigidLinearCoupling(50.0, 0.5)));
  const auto why_felt = ay::checkCoupledPair(felt, "rigid", "sync_stiffness", "N.m/rad", 50.0, 40.0,
                                             [](double k) { return ay::rigidLinearCoupling(k, 0.5); });
  ASSERT_TRUE(why_felt.has_value());
  EXPECT_NE(why_felt->find("the largest safe sync_stiffness is"), std::string::npos) << *why_felt;
  // A heavier feel (Ja 2) takes a sync spring, and refuses 50 too.
  ay::CoupledPairStability heavy = shippedCheck({2.0, 4.0, 10.0});
  EXPECT_TRUE(heavy.safe(ay::rigidLinearCoupling(10.0, 0.5)));
  EXPECT_FALSE(heavy.safe(ay::rigidLinearCoupling(50.0, 0.5)));
}

TEST(CoupledPairStability, TheShippedDefaultGainsAreSafeAtTheShippedImpedance) {
  const ay::YokeConfig yoke = yokeConfig();
  ay::CoupledPairStability check = shippedCheck(yoke.admittance);
  const ay::CouplingGains g;
  EXPECT_TRUE(check.safe(ay::rigidLinearCoupling(g.sync_stiffness, g.sync_damping)));
  EXPECT_TRUE(check.safe(ay::springLinearCoupling(g.Kc, g.Dc)));
  EXPECT_TRUE(check.safe(ay::followerLinearCoupling(true, g.follow_stiffness)));
  EXPECT_TRUE(check.safe(ay::followerLinearCoupling(false, g.follow_stiffness)));
  // Without yoke compensation, where the gains were chosen, the shipped gains are safe and the former defaults 10
  // (sync) and 20 (follow) are not (compensated, both are safe: the compensated pair is the more stable one).
  ay::CoupledPairStability paper = uncompensatedCheck(yoke.admittance);
  EXPECT_TRUE(paper.safe(ay::rigidLinearCoupling(g.sync_stiffness, g.sync_damping)));
  EXPECT_TRUE(paper.safe(ay::followerLinearCoupling(true, g.follow_stiffness)));
  EXPECT_FALSE(paper.safe(ay::rigidLinearCoupling(10.0, g.sync_damping)));
  EXPECT_FALSE(paper.safe(ay::followerLinearCoupling(true, 20.0)));
}

TEST(CoupledPairStability, RefusesABadEnvelopeOrOptionNamingIt) {
  ay::PilotEnvelope e = yokeConfig().pilot_envelope;
  e.margin_factor = 0.5;
  try {
    ay::CoupledPairStability c(pairSpec({0.2, 2.0, 10.0}), e);
    ADD_FAILURE() << "margin_factor 0.5 accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("pilot_envelope.margin_factor = 0.5"), std::string::npos) << ex.what();
  }
  ay::CoupledPairSpec s = pairSpec({0.2, 2.0, 10.0});
  s.rate_filter_hz = 600.0;  // above Nyquist at 1 kHz
  EXPECT_THROW(ay::CoupledPairModel{s}, std::invalid_argument);
  ay::CoupledPairOptions o;
  o.points_per_axis = 1;
  EXPECT_THROW(ay::CoupledPairStability(pairSpec({0.2, 2.0, 10.0}), yokeConfig().pilot_envelope, o),
               std::invalid_argument);
}

// Issue 18 (minor): the coupled-pair check follows the live impedance. A spring coupling safe at the shipped
// impedance becomes unsafe when the copilot's controller takes a light, stiff feel: onImpedance names the yoke,
// the impedance and the largest safe Kc (the same as a check built directly for that impedance), and the node
// drops to independent; a coupling request is then judged against the live impedance; going back clears it.
TEST(CoupledPairGuard, ALiveImpedanceChangeThatMakesTheCouplingUnsafeDropsItAndNamesTheLargestSafeGain) {
  const ay::AdmittanceParams shipped = yokeConfig().admittance;
  const ay::AdmittanceParams light{0.2, 2.0, 10.0};
  ay::CoupledPairGuard guard(pairSpec(shipped), yokeConfig().pilot_envelope);
  ay::CoupledPairSpec light_spec = pairSpec(shipped);
  light_spec.copilot.admittance = light;
  ay::CoupledPairStability direct(light_spec, yokeConfig().pilot_envelope);
  ay::CouplingGains g;
  const auto family = [&](double kc) { return ay::springLinearCoupling(kc, g.Dc); };
  const double largest_light = direct.largestSafe(family, 500.0);
  ay::CoupledPairStability at_shipped(pairSpec(shipped), yokeConfig().pilot_envelope);
  const double largest_shipped = at_shipped.largestSafe(family, 500.0);
  std::printf("largest safe Kc: %.2f N.m/rad at the shipped impedance, %.2f with the copilot at Ja 0.2\n",
              largest_shipped, largest_light);
  ASSERT_GT(largest_light, 0.0);
  ASSERT_LT(largest_light, 0.95 * largest_shipped);
  g.Kc = 0.5 * (largest_light + largest_shipped);  // safe before the change, unsafe after it
  ASSERT_FALSE(guard.check(ay::CouplingMode::kSpring, g).has_value())
      << "the test needs a Kc safe at the shipped impedance: " << *guard.check(ay::CouplingMode::kSpring, g);
  EXPECT_FALSE(guard.onImpedance(1, shipped, ay::CouplingMode::kSpring, g).has_value()) << "unchanged";
  const auto why = guard.onImpedance(1, light, ay::CouplingMode::kSpring, g);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("the live impedance of the copilot yoke (Ja = 0.2 kg.m^2, Da = 2 N.m.s/rad, Ka = 10 N.m/rad) "
                      "makes spring coupling unsafe: Kc = "), std::string::npos) << *why;
  EXPECT_NE(why->find("coupling dropped to independent"), std::string::npos) << *why;
  const auto direct_why = ay::checkCoupledPair(direct, "spring", "Kc", "N.m/rad", g.Kc,
                                               ay::couplingGainRanges()[2].max, family);
  ASSERT_TRUE(direct_why.has_value());
  EXPECT_NE(why->find(*direct_why), std::string::npos) << "the largest safe Kc as the direct check names it:\n"
                                                       << *why << "\n" << *direct_why;
  EXPECT_EQ(guard.impedance(1).Ja, 0.2);
  EXPECT_EQ(guard.impedance(0).Ja, shipped.Ja);
  // A coupling request now: against the live impedance.
  EXPECT_TRUE(guard.check(ay::CouplingMode::kSpring, g).has_value());
  ay::CouplingGains soft = g;
  soft.Kc = 0.9 * largest_light;
  EXPECT_FALSE(guard.check(ay::CouplingMode::kSpring, soft).has_value());
  // Independent is never refused; back to the shipped feel, the coupling is safe again.
  EXPECT_FALSE(guard.onImpedance(0, light, ay::CouplingMode::kIndependent, g).has_value());
  EXPECT_FALSE(guard.onImpedance(1, shipped, ay::CouplingMode::kIndependent, g).has_value());
  EXPECT_FALSE(guard.onImpedance(0, shipped, ay::CouplingMode::kSpring, g).has_value());
  EXPECT_FALSE(guard.check(ay::CouplingMode::kSpring, g).has_value());
}
