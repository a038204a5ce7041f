// The static force the pilot feels through the spring and priority couplings (core/feel/coupled_feel_reference.h),
// against independent computations: the linear feel's closed form, a brute-force scan of the copilot yoke's
// equilibrium, and the core simulator of two coupled yokes (two simulated plants and sensors, two control laws
// each rendering its profile, the CouplingLaw of core/coupling with the coupling node's one-cycle delay, a rig
// sweeping the pilot's yoke slowly, the copilot's hands off), whose rig force is read where the pilot's yoke is.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/config/factories.h"
#include "active_yoke/core/config/feel_profile_config.h"
#include "active_yoke/core/coupling/coupling_law.h"
#include "active_yoke/core/feel/coupled_feel_reference.h"
#include "active_yoke/core/feel/feel_system.h"
#include "active_yoke/core/hardware/rate_estimator.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

ay::FeelProfile shipped(const std::string& name) {
  return ay::loadFeelProfile(ay::resolveFeelProfile(name, kRoot), 1e-3);
}

TEST(FeelCoupledReference, SpringOnTheLinearFeelIsItsClosedForm) {
  const double K = 3.0, Kc = 7.0;
  const ay::FeelProfile p = ay::linearProfile(0.5, 0.4, K);
  for (double th : {-0.4, -0.1, 0.05, 0.3}) {
    const ay::CoupledStaticForce r = ay::springCoupledStatic(p, p, 0.0, Kc, th, 0.0);
    EXPECT_NEAR(r.theta_copilot, Kc * th / (K + Kc), 1e-11) << th;
    EXPECT_NEAR(r.force, K * th * (K + 2 * Kc) / (K + Kc), 1e-10) << th;
    EXPECT_NEAR(r.stiffness, K * (K + 2 * Kc) / (K + Kc), 1e-12) << th;
  }
  // From the independent feel (a soft spring) to two linked feel units (a stiff one).
  EXPECT_NEAR(ay::springCoupledStatic(p, p, 0.0, 1e-6, 0.2, 0.0).force, K * 0.2, 1e-6);
  EXPECT_NEAR(ay::springCoupledStatic(p, p, 0.0, 1e6, 0.2, 0.0).force, 2 * K * 0.2, 1e-5);
  EXPECT_THROW(ay::springCoupledStatic(p, p, 0.0, 0.0, 0.2, 0.0), std::invalid_argument);
  EXPECT_THROW(ay::springCoupledStatic(p, p, 0.0, 5.0, std::nan(""), 0.0), std::invalid_argument);
}

// The copilot's yoke found by scanning theta2 on a 1e-5 rad grid for the sign change of its balance (no
// bisection, no assumption of monotony), the pilot's force from it; the stiffness by a central difference.
TEST(FeelCoupledReference, SpringEquilibriumAgainstABruteForceScan) {
  const ay::FeelProfile light = shipped("light_aircraft_pitch"), transport = shipped("transport_pitch");
  const double q = 4000.0;  // transport's gradient and damping scheduled up
  auto scan = [&](const ay::FeelProfile& pilot, const ay::FeelProfile& copilot, double Kc, double th1, double dir) {
    auto g = [&](double th2) { return ay::feelStaticForce(copilot, q, th2, dir) + Kc * (th2 - th1); };
    double prev = g(-1.0);
    for (long i = 1; i <= 200000; ++i) {
      const double th2 = -1.0 + i * 1e-5, cur = g(th2);
      if (prev < 0.0 && cur >= 0.0) {
        const double root = th2 - 1e-5 * cur / (cur - prev);
        return std::array<double, 2>{ay::feelStaticForce(pilot, q, th1, dir) + Kc * (th1 - root), root};
      }
      prev = cur;
    }
    return std::array<double, 2>{std::nan(""), std::nan("")};
  };
  int checked = 0;
  for (const auto& pair : {std::make_pair(&light, &transport), std::make_pair(&transport, &light)})
    for (double Kc : {2.0, 20.0, 200.0})
      for (double th1 : {-0.38, -0.2, -0.07, 0.006, 0.12, 0.26, 0.4})
        for (double dir : {-1.0, 0.0, 1.0}) {
          const ay::CoupledStaticForce r = ay::springCoupledStatic(*pair.first, *pair.second, q, Kc, th1, dir);
          const auto b = scan(*pair.first, *pair.second, Kc, th1, dir);
          EXPECT_NEAR(r.theta_copilot, b[1], 2e-6) << Kc << " " << th1 << " " << dir;
          EXPECT_NEAR(r.force, b[0], 2e-6 * Kc + 1e-9) << Kc << " " << th1 << " " << dir;
          const double h = 1e-6;
          const double fd = (ay::springCoupledStatic(*pair.first, *pair.second, q, Kc, th1 + h, dir).force -
                             ay::springCoupledStatic(*pair.first, *pair.second, q, Kc, th1 - h, dir).force) / (2 * h);
          EXPECT_NEAR(r.stiffness, fd, 1e-4 * std::abs(fd) + 1e-6) << Kc << " " << th1 << " " << dir;
          ++checked;
        }
  EXPECT_EQ(checked, 126);
}

TEST(FeelCoupledReference, PriorityFollowerIsHisFeelPlusTheBoundedFollowSpring) {
  const ay::FeelProfile light = shipped("light_aircraft_pitch");
  for (double th : {-0.4, -0.1, 0.0, 0.2, 0.35}) {
    const ay::CoupledStaticForce r = ay::priorityFollowerStatic(light, light, 0.0, 8.0, 2.0, th, 1.0);
    EXPECT_NEAR(r.theta_copilot, 0.0, 1e-12);  // the master's yoke rests at its neutral
    EXPECT_NEAR(r.force, ay::feelStaticForce(light, 0.0, th, 1.0) + std::clamp(8.0 * th, -2.0, 2.0), 1e-12);
  }
  EXPECT_THROW(ay::priorityFollowerStatic(light, light, 0.0, -1.0, 2.0, 0.1, 0.0), std::invalid_argument);
}

// ---- the core simulator of two coupled yokes ----

struct PairRun {
  std::vector<double> t, theta1, theta2, force;  // the pilot's yoke (truth), the copilot's, the rig's force on the pilot's
  bool diverged = false;
};

constexpr double kKr = 8.0, kDr = 1.0;  // the rig, as yoke_feel_test's [N.m/rad], [N.m.s/rad]
constexpr double kLead = 2.0, kLeg = 8.0;  // rest, then each quarter of the sweep 0 -> +R -> -R -> 0 [s]

double rigPosition(double t, double R) {
  const double s = t - kLead;
  if (s <= 0.0) return 0.0;
  if (s <= kLeg) return R * s / kLeg;
  if (s <= 3 * kLeg) return R * (1.0 - 2.0 * (s - kLeg) / (2 * kLeg));
  if (s <= 4 * kLeg) return -R * (1.0 - (s - 3 * kLeg) / kLeg);
  return 0.0;
}

// The rig as the plant's pilot: an impedance (0, Dr, Kr) to 0 plus the intended torque Kr path + Dr path'.
ay::PilotModel rigPilot(double R) {
  ay::PilotModel p;
  p.impedance = ay::PilotImpedanceProfile(ay::PilotImpedance{0.0, kDr, kKr}, {});
  std::vector<ay::TorqueComponent> c;
  const double knots[] = {kLead, kLead + kLeg, kLead + 3 * kLeg, kLead + 4 * kLeg};
  const double at[] = {0.0, R, -R, 0.0};
  for (int i = 1; i < 4; ++i) {
    ay::TorqueComponent r;
    r.shape = ay::TorqueShape::kRampHold;
    r.t_start = knots[i - 1];
    r.ramp_time = knots[i] - knots[i - 1];
    r.amplitude = kKr * (at[i] - at[i - 1]);
    c.push_back(r);
    ay::TorqueComponent d;
    d.shape = ay::TorqueShape::kStep;
    d.t_start = knots[i - 1];
    d.duration = r.ramp_time;
    d.amplitude = kDr * (at[i] - at[i - 1]) / r.ramp_time;
    c.push_back(d);
  }
  p.torque = ay::PilotTorqueProfile(c);
  return p;
}

PairRun flyPair(const ay::FeelProfile& pilot_profile, const ay::FeelProfile& copilot_profile, double q,
                ay::CouplingMode mode, const ay::CouplingGains& gains, ay::Priority priority, double R) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::ControllerConfig pd = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  const double T = yoke.samplePeriod();
  ay::PilotModel hands_off;
  hands_off.impedance = ay::PilotImpedanceProfile(ay::PilotImpedance{0.0, 0.0, 0.0}, {});
  ay::YokePlantSim sims[2] = {ay::YokePlantSim(ay::makePlantSimConfig(yoke), rigPilot(R)),
                              ay::YokePlantSim(ay::makePlantSimConfig(yoke), hands_off)};
  const ay::FeelProfile* profiles[2] = {&pilot_profile, &copilot_profile};
  const ay::ControlLawConfig lc = ay::makeControlLawConfig(yoke);
  auto law = [&](int i) {
    const ay::ForceLawParams& f = profiles[i]->force;
    return ay::YokeControlLaw(ay::makeController(pd, T),
                              ay::AdmittanceParams{profiles[i]->inertia, f.damping, f.gradient.positive.segments[0].slope}, lc);
  };
  ay::YokeControlLaw laws[2] = {law(0), law(1)};
  ay::FeelSystemConfig fc;
  fc.sample_time = T;
  fc.fallback_on_stale_link = false;
  ay::FeelSystem feels[2] = {ay::FeelSystem(pilot_profile, pilot_profile, fc),
                             ay::FeelSystem(copilot_profile, copilot_profile, fc)};
  for (int i = 0; i < 2; ++i) laws[i].setForceLaw(&feels[i]);
  ay::YokeRateEstimator rates[2] = {ay::YokeRateEstimator(T, 100.0), ay::YokeRateEstimator(T, 100.0)};
  ay::CouplingLawConfig cc;
  cc.sample_time = T;
  cc.gains = gains;
  ay::CouplingLaw coupling(cc);
  coupling.setMode(mode);
  if (mode == ay::CouplingMode::kPriority) coupling.setPriority(priority);
  ay::FeelInputs in;
  in.dynamic_pressure = q;
  in.on_ground = true;
  PairRun run;
  double tau[2] = {0.0, 0.0};  // the coupling node's answer to cycle k - 1, used at cycle k (lockstep)
  const long n = std::lround((kLead + 4 * kLeg + 0.5) / T);
  for (long k = 0; k < n; ++k) {
    ay::PlantMeasurement m[2];
    ay::CouplingYokeInput ci[2];
    for (int i = 0; i < 2; ++i) {
      m[i] = sims[i].measure();
      if (k == 0) laws[i].start(m[i].theta_y, m[i].theta_m, m[i].torque_measured);
      in.flight_stamp = in.autopilot_stamp = in.trim_stamp = m[i].t;
      feels[i].update(m[i].t, in, laws[i].admittance().theta(), m[i].torque_measured);
      ay::ControlLawInput li;
      li.theta_y = m[i].theta_y;
      li.theta_m = m[i].theta_m;
      li.torque_measured = m[i].torque_measured;
      li.external_torque = tau[i];
      sims[i].command(laws[i].step(li).torque_command);
      ci[i].theta_y = m[i].theta_y;
      ci[i].omega_y = rates[i].update(m[i].theta_y);
      ci[i].torque_measured = m[i].torque_measured;
      ci[i].fresh = true;
    }
    const ay::CouplingOutput out = coupling.update(ci[0], ci[1]);
    tau[0] = out.torque_pilot;
    tau[1] = out.torque_copilot;
    const double t = m[0].t, th = m[0].x_true(0), om = m[0].x_true(2);
    const double path = rigPosition(t, R), rate = (rigPosition(t + 1e-4, R) - rigPosition(t - 1e-4, R)) / 2e-4;
    run.t.push_back(t);
    run.theta1.push_back(th);
    run.theta2.push_back(m[1].x_true(0));
    run.force.push_back(kKr * (path - th) + kDr * (rate - om));
    if (!std::isfinite(th) || std::abs(th) > 3.0 || std::abs(m[1].x_true(0)) > 3.0) {
      run.diverged = true;
      break;
    }
    for (auto& s : sims) s.advance();
  }
  return run;
}

// The rig's force where the pilot's yoke first passes x within [t0, t1), moving in `dir`, interpolated.
double forceAt(const PairRun& r, double t0, double t1, double x, double dir) {
  for (std::size_t i = 1; i < r.t.size(); ++i) {
    if (r.t[i] < t0 || r.t[i] >= t1) continue;
    const double a = dir * (r.theta1[i - 1] - x), b = dir * (r.theta1[i] - x);
    if (a < 0.0 && b >= 0.0) return r.force[i - 1] + a / (a - b) * (r.force[i] - r.force[i - 1]);
  }
  return std::nan("");
}

// The static force at x: the mean of the sweep's way out and way back (friction and damping cancel, as in the
// feel test's gradients).
double staticForceAt(const PairRun& r, double x) {
  const double L = kLead, Q = kLeg;
  if (x >= 0.0) return 0.5 * (forceAt(r, L, L + Q, x, 1.0) + forceAt(r, L + Q, L + 2 * Q, x, -1.0));
  return 0.5 * (forceAt(r, L + 2 * Q, L + 3 * Q, x, -1.0) + forceAt(r, L + 3 * Q, L + 4 * Q + 0.5, x, 1.0));
}

// The rig's path end for a largest pilot angle `reach`, from a static force law `f`.
template <class F>
double pathEnd(double reach, const F& f) {
  return reach + f(reach) / kKr;
}

// The bench's force reads a little low against any reference (the PD servo's finite stiffness in series,
// docs/force_feel.md: 0.993 for Ka = 1, 4-7 % for the shipped profiles' gradients): 8 % of the reference plus
// 0.05 N.m of rounding around the breakout. The references it must be told apart from differ by > 25 %.
constexpr double kRelTol = 0.08, kAbsTol = 0.05;

TEST(FeelCoupledReference, SpringCoupledPairOnTheCoreSimulatorFeelsTheDerivedForce) {
  const ay::FeelProfile light = shipped("light_aircraft_pitch"), transport = shipped("transport_pitch");
  ay::CouplingGains g;
  g.Kc = 20.0;
  g.Dc = 1.0;
  // The pilot on light_aircraft_pitch, the copilot's yoke on transport_pitch at q = 8000 Pa (its gradient 1.8 x
  // 8-12 N.m/rad, light's 5-9 unscheduled): the reference must use the copilot's own profile, not the pilot's.
  const double q = 8000.0, reach = 0.36;
  const double R = pathEnd(reach, [&](double x) { return ay::springCoupledStatic(light, transport, q, g.Kc, x, 1.0).force; });
  const PairRun run = flyPair(light, transport, q, ay::CouplingMode::kSpring, g, ay::Priority::kNone, R);
  ASSERT_FALSE(run.diverged);
  int checked = 0;
  for (double x : {-0.3, -0.2, -0.1, 0.1, 0.2, 0.3}) {
    const double measured = staticForceAt(run, x);
    const ay::CoupledStaticForce ref = ay::springCoupledStatic(light, transport, q, g.Kc, x, 0.0);
    const double own = ay::feelStaticForce(light, q, x, 0.0);
    const double both_light = ay::springCoupledStatic(light, light, q, g.Kc, x, 0.0).force;
    EXPECT_NEAR(measured, ref.force, kRelTol * std::abs(ref.force) + kAbsTol) << "theta1 " << x;
    // The derived force is told apart from the pilot's own feel and from the pair on his profile.
    EXPECT_GT(std::abs(ref.force - own), 0.25 * std::abs(ref.force)) << x;
    EXPECT_GT(std::abs(ref.force - both_light), 2 * (kRelTol * std::abs(ref.force) + kAbsTol)) << x;
    std::printf("spring theta1 %+.2f: rig %+.4f N.m, reference %+.4f (own feel %+.4f), copilot's yoke at %+.4f rad\n",
                x, measured, ref.force, own, ref.theta_copilot);
    ++checked;
  }
  EXPECT_EQ(checked, 6);
  // Where the copilot's yoke is, at the end of the way out (the rig slow: near the equilibrium).
  const std::size_t i = static_cast<std::size_t>(std::lround((kLead + kLeg) / 1e-3));
  const double th2 = ay::springCoupledStatic(light, transport, q, g.Kc, run.theta1[i], 1.0).theta_copilot;
  EXPECT_NEAR(run.theta2[i], th2, 0.1 * std::abs(th2)) << "the copilot's yoke";
}

TEST(FeelCoupledReference, PriorityCoupledPairOnTheCoreSimulatorFeelsTheDerivedForce) {
  const ay::FeelProfile light = shipped("light_aircraft_pitch");
  ay::CouplingGains g;
  g.follow_stiffness = 8.0;
  g.follow_torque_max = 2.0;  // reached at 0.25 rad: both the spring and its bound are in the sweep
  const double q = 0.0, reach = 0.36;
  // The pilot the master: his own feel; the copilot's yoke follows his.
  {
    const double R = pathEnd(reach, [&](double x) { return ay::feelStaticForce(light, q, x, 1.0); });
    const PairRun run = flyPair(light, light, q, ay::CouplingMode::kPriority, g, ay::Priority::kPilot, R);
    ASSERT_FALSE(run.diverged);
    for (double x : {-0.3, -0.1, 0.1, 0.3}) {
      const double own = ay::feelStaticForce(light, q, x, 0.0);
      EXPECT_NEAR(staticForceAt(run, x), own, kRelTol * std::abs(own) + kAbsTol) << "pilot master, theta1 " << x;
    }
    // The follower's yoke at the end of the way out: where its own feel balances the bounded follow spring,
    // F(theta2) = clamp(Kf (theta1 - theta2), +-tau_max) (a scan for the sign change).
    const std::size_t i = static_cast<std::size_t>(std::lround((kLead + kLeg) / 1e-3));
    double follower = std::nan("");
    for (double th2 = 0.0; th2 <= run.theta1[i]; th2 += 1e-5) {
      const double pull = std::clamp(g.follow_stiffness * (run.theta1[i] - th2), -g.follow_torque_max, g.follow_torque_max);
      if (ay::feelStaticForce(light, q, th2, 1.0) >= pull) {
        follower = th2;
        break;
      }
    }
    EXPECT_NEAR(run.theta2[i], follower, 0.1 * follower) << "the follower's yoke follows the master's";
  }
  // The copilot the master, hands off: the pilot follows, his feel plus the bounded follow spring toward it.
  {
    auto ref = [&](double x, double dir) {
      return ay::priorityFollowerStatic(light, light, q, g.follow_stiffness, g.follow_torque_max, x, dir);
    };
    const double R = pathEnd(reach, [&](double x) { return ref(x, 1.0).force; });
    const PairRun run = flyPair(light, light, q, ay::CouplingMode::kPriority, g, ay::Priority::kCopilot, R);
    ASSERT_FALSE(run.diverged);
    for (double x : {-0.33, -0.15, -0.05, 0.05, 0.15, 0.33}) {
      const double measured = staticForceAt(run, x), r = ref(x, 0.0).force;
      const double own = ay::feelStaticForce(light, q, x, 0.0);
      EXPECT_NEAR(measured, r, kRelTol * std::abs(r) + kAbsTol) << "copilot master, theta1 " << x;
      EXPECT_GT(std::abs(r - own), 2 * (kRelTol * std::abs(r) + kAbsTol)) << x;
      std::printf("priority (copilot master) theta1 %+.2f: rig %+.4f N.m, reference %+.4f (own feel %+.4f)\n", x,
                  measured, r, own);
    }
  }
}

}  // namespace
