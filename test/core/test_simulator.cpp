// YokePlantSim and Simulator against independent references: RK4 integration of the continuous model,
// energy conservation, exact sample shifts for the command delay, the closed-form second-order step
// response of Yref (Fig. 5/6 of the paper) and the static equilibrium with a pilot attached.
#include <cmath>
#include <cstdlib>
#include <new>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/sim/simulator.h"
#include "active_yoke/core/model/yoke_plant.h"

#include "allocation_counter.h"

using namespace active_yoke;
using Eigen::Vector2d;
using Eigen::Vector4d;

namespace {

// Classic RK4 of x' = A(t) x + B(t) u with the model rebuilt from the pilot impedance at each stage.
Vector4d rk4(const YokePlantParams& plant, const PilotImpedanceProfile& pilot, Vector4d x, const Vector2d& u,
             double t0, double t1, double h) {
  auto f = [&](double t, const Vector4d& s) -> Vector4d {
    const StateSpace c = yokePlantModel(plant, pilot.at(t));
    return c.A * s + c.B * u;
  };
  const int n = static_cast<int>(std::llround((t1 - t0) / h));
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    const Vector4d k1 = f(t, x);
    const Vector4d k2 = f(t + h / 2, x + h / 2 * k1);
    const Vector4d k3 = f(t + h / 2, x + h / 2 * k2);
    const Vector4d k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

PilotModel pilotWith(const PilotImpedance& imp, std::vector<ImpedanceEvent> events = {},
                     std::vector<TorqueComponent> torque = {}) {
  PilotModel p;
  p.impedance = PilotImpedanceProfile(imp, std::move(events));
  p.torque = PilotTorqueProfile(std::move(torque));
  return p;
}

TorqueComponent step(double t_start, double amplitude) {
  TorqueComponent c;
  c.shape = TorqueShape::kStep;
  c.t_start = t_start;
  c.amplitude = amplitude;
  return c;
}

std::unique_ptr<Simulator> pdSim(const AdmittanceParams& adm, int delay, const PilotModel& pilot = {},
                                 const SensorModelSpec& sensors = {}) {
  SimulatorConfig cfg;
  cfg.plant.rate_hz = 1000.0;
  cfg.plant.command_delay = delay;
  cfg.plant.sensors = sensors;
  cfg.control.sample_time = 1e-3;
  PdGains g;
  g.Kp = 150.0;
  g.Kv = 4.8;
  g.tau_v = 1e-3;
  return std::make_unique<Simulator>(cfg, pilot, std::make_unique<PdController>(g, 1e-3), adm);
}

// 10-90 % rise time of the unit-normalized step response of 1 / (J s^2 + D s + K), from its closed form.
double secondOrderRiseTime(double J, double D, double K) {
  const double wn = std::sqrt(K / J), zeta = D / (2 * std::sqrt(K * J));
  EXPECT_LT(zeta, 1.0);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  auto y = [&](double t) {
    return 1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
  };
  double t10 = -1, t90 = -1;
  for (double t = 0; t < 100; t += 1e-5) {
    if (t10 < 0 && y(t) >= 0.1) t10 = t;
    if (y(t) >= 0.9) {
      t90 = t;
      break;
    }
  }
  return t90 - t10;
}

}  // namespace

// ---------------------------------------------------------------- YokePlantSim

TEST(YokePlantSim, ConstantImpedanceZohMatchesRk4) {
  PlantSimConfig cfg;
  cfg.command_delay = 0;
  const PilotModel pilot = pilotWith({0.02, 5.5, 10.0}, {}, {step(0.0, 0.5)});
  YokePlantSim sim(cfg, pilot);
  sim.setState(Vector4d(0.05, 0.02, -0.3, 0.1));
  Vector4d x = sim.state();
  for (int k = 0; k < 50; ++k) {
    sim.measure();
    sim.command(1.0);
    sim.advance();
  }
  const Vector4d ref = rk4(cfg.plant, pilot.impedance, x, Vector2d(0.5, 1.0), 0.0, 0.05, 1e-6);
  EXPECT_LT((sim.state() - ref).cwiseAbs().maxCoeff(), 1e-9) << sim.state().transpose() << " vs " << ref.transpose();
  EXPECT_EQ(sim.cycle(), 50u);
  EXPECT_NEAR(sim.time(), 0.05, 1e-15);
}

TEST(YokePlantSim, FreeUndampedPlantConservesEnergy) {
  PlantSimConfig cfg;
  cfg.plant.f = 0.0;
  YokePlantSim sim(cfg, PilotModel{});
  sim.setState(Vector4d(0.1, -0.05, 2.0, -1.0));
  const YokePlantParams& p = cfg.plant;
  auto energy = [&](const Vector4d& x) {
    const double twist = x(0) - x(1);
    return 0.5 * p.Jy * x(2) * x(2) + 0.5 * p.Jm * x(3) * x(3) + 0.5 * p.k * twist * twist;
  };
  auto momentum = [&](const Vector4d& x) { return p.Jy * x(2) + p.Jm * x(3); };
  const double e0 = energy(sim.state()), m0 = momentum(sim.state());
  double twist_max = 0.0;
  for (int k = 0; k < 20000; ++k) {
    sim.advance();
    EXPECT_NEAR(energy(sim.state()), e0, 1e-9 * e0);
    twist_max = std::max(twist_max, std::abs(sim.state()(0) - sim.state()(1)));
  }
  EXPECT_NEAR(momentum(sim.state()), m0, 1e-9);  // exact up to rounding over 20000 steps
  EXPECT_GT(twist_max, 0.01);  // it really oscillates
}

TEST(YokePlantSim, SubsteppingAClenchConvergesToFineReference) {
  const PilotImpedance relaxed{0.02, 5.5, 2.0}, clenched{0.06, 5.5, 400.0};
  // Entirely inside the first period [0, 1 ms).
  const PilotImpedanceProfile prof(relaxed, {PilotImpedanceProfile::clench(3e-4, clenched, 5e-4)});
  const Vector4d x0(0.1, 0.1, 0.5, 0.5);
  PlantSimConfig cfg;
  const Vector4d ref = rk4(cfg.plant, prof, x0, Vector2d::Zero(), 0.0, 2e-3, 1e-7);

  auto runWith = [&](int substeps) {
    cfg.substeps = substeps;
    PilotModel pilot;
    pilot.impedance = prof;
    YokePlantSim sim(cfg, pilot);
    sim.setState(x0);
    sim.advance();
    sim.advance();
    return Vector4d(sim.state());
  };
  const double e1 = (runWith(1) - ref).norm();
  const double e10 = (runWith(10) - ref).norm();
  const double e1000 = (runWith(1000) - ref).norm();

  // No sub-stepping: the impedance at the period start held over the whole clench period.
  const StateSpace before = discretizeZoh(yokePlantModel(cfg.plant, relaxed), 1e-3);
  const StateSpace after = discretizeZoh(yokePlantModel(cfg.plant, clenched), 1e-3);
  const Vector4d naive = after.A * (before.A * x0);
  const double e_naive = (naive - ref).norm();

  EXPECT_GT(e_naive, 1e-3);          // the clench matters within that period
  EXPECT_LT(e10, 0.05 * e_naive);
  EXPECT_LT(e1000, 1e-3 * e10 + 1e-12);  // second-order convergence: 100x finer, ~1e4 smaller
  EXPECT_LT(e1000, 1e-6);
  EXPECT_LT(e10, e1);
}

TEST(YokePlantSim, CommandDelayShiftsTheResponseByExactlyDSamples) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> dist(-2.0, 2.0);
  std::vector<double> u(300);
  for (double& v : u) v = dist(gen);

  auto history = [&](int d) {
    PlantSimConfig cfg;
    cfg.command_delay = d;
    YokePlantSim sim(cfg, PilotModel{});
    std::vector<Vector4d> x;
    std::vector<double> applied;
    for (double v : u) {
      const PlantMeasurement m = sim.measure();
      x.push_back(m.x_true);
      sim.command(v);
      applied.push_back(sim.torqueApplied());
      sim.advance();
    }
    return std::make_pair(x, applied);
  };
  const auto h0 = history(0);
  for (int d : {1, 3}) {
    const auto hd = history(d);
    for (int k = 0; k < d + 1; ++k) EXPECT_EQ(hd.first[k], Vector4d::Zero()) << "d=" << d << " k=" << k;
    for (int k = 0; k < d; ++k) EXPECT_EQ(hd.second[k], 0.0);  // the line starts at 0
    for (std::size_t k = 0; k + d < u.size(); ++k) {
      for (int i = 0; i < 4; ++i) ASSERT_DOUBLE_EQ(hd.first[k + d](i), h0.first[k](i)) << "d=" << d << " k=" << k;
      ASSERT_EQ(hd.second[k + d], u[k]);
      ASSERT_EQ(h0.second[k], u[k]);
    }
  }
}

TEST(YokePlantSim, MeasurementCurrentAndHeldCommand) {
  PlantSimConfig cfg;
  cfg.command_delay = 2;
  cfg.motor_kt = 0.08;
  YokePlantSim sim(cfg, pilotWith({}, {}, {step(0.0, 0.7)}));
  sim.setState(Vector4d(0.01, 0.005, 0.0, 0.0));
  PlantMeasurement m = sim.measure();
  EXPECT_NEAR(m.torque_measured, 800.0 * 0.005, 1e-12);
  EXPECT_EQ(m.pilot_torque, 0.7);
  sim.command(3.0);  // sent at k = 0, acts over [2, 3) and is then held (no further commands)
  for (int k = 0; k < 5; ++k) {
    m = sim.measure();
    EXPECT_EQ(m.torque_applied, k >= 2 ? 3.0 : 0.0) << k;
    EXPECT_NEAR(m.motor_current, m.torque_applied / (100.0 * 0.08), 1e-15);
    sim.advance();
  }
  EXPECT_NEAR(sim.motorCurrent(2.0), 0.25, 1e-15);
  sim.command(NAN);  // replaced by 0
  for (int k = 0; k < 3; ++k) sim.advance();
  EXPECT_EQ(sim.torqueApplied(), 0.0);
}

TEST(YokePlantSim, AllocationFreeWhileTheImpedanceIsConstant) {
  TorqueComponent sine;
  sine.shape = TorqueShape::kSine;
  sine.amplitude = 0.5;
  sine.frequency_hz = 2.0;
  // Clench over [0.1, 0.3) s, constant before and after.
  const PilotModel pilot = pilotWith({0.02, 5.5, 2.0}, {PilotImpedanceProfile::clench(0.1, {0.06, 5.5, 400.0})}, {sine});
  PlantSimConfig cfg;
  cfg.sensors.torque.noise_std = 0.01;
  YokePlantSim sim(cfg, pilot);
  auto cycles = [&](int n) {
    for (int k = 0; k < n; ++k) {
      const PlantMeasurement m = sim.measure();
      sim.command(-0.1 * m.theta_y);
      sim.advance();
    }
  };
  g_allocations = 0;
  g_counting = true;
  cycles(100);  // [0, 0.1) s: relaxed, cached ZOH
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  // Through the clench and a few periods beyond (t = k T may round either side of its end); the first
  // constant period after it discretizes once.
  cycles(205);
  g_allocations = 0;
  g_counting = true;
  cycles(1000);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(sim.cycle(), 1305u);
}

TEST(YokePlantSim, RejectsBadConfigNamingTheField) {
  auto message = [](PlantSimConfig c) {
    try {
      YokePlantSim s(c, PilotModel{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PlantSimConfig c;
  c.rate_hz = 0.0;
  EXPECT_NE(message(c).find("rate_hz = 0"), std::string::npos) << message(c);
  c = {};
  c.command_delay = -1;
  EXPECT_NE(message(c).find("command_delay = -1"), std::string::npos) << message(c);
  c = {};
  c.substeps = 0;
  EXPECT_NE(message(c).find("substeps = 0"), std::string::npos) << message(c);
  c = {};
  c.motor_kt = -0.1;
  EXPECT_NE(message(c).find("motor_kt = -0.1"), std::string::npos) << message(c);
  c = {};
  c.plant.Jy = 0.0;
  EXPECT_NE(message(c).find("Jy"), std::string::npos) << message(c);
}

// ---------------------------------------------------------------- summarize

TEST(Summarize, FirstOrderResponseRiseTimeIsTauLn9) {
  const double tau = 0.3, T = 1e-3;
  std::vector<SimSample> s;
  for (int k = 0; k <= 6000; ++k) {
    SimSample x;
    x.t = k * T;
    x.theta_y = -2.0 * (1 - std::exp(-x.t / tau));  // negative step
    x.motor_current = k == 100 ? -7.0 : 1.0;
    s.push_back(x);
  }
  const SimSummary r = summarize(s, -2.0, 3.0);
  EXPECT_NEAR(r.rise_time, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(r.final_theta_y, -2.0, 1e-7);
  EXPECT_NEAR(r.steady_state_error, 0.0, 1e-7);
  EXPECT_NEAR(r.peak_abs_theta_y, 2.0 * (1 - std::exp(-6.0 / tau)), 1e-12);
  EXPECT_EQ(r.peak_abs_current, 7.0);
  EXPECT_FALSE(r.diverged);
  EXPECT_TRUE(summarize(s, NAN, 1.5).diverged);  // beyond the bound
  s[10].theta_y = NAN;
  EXPECT_TRUE(summarize(s, NAN, 3.0).diverged);
  std::vector<SimSample> flat(100);
  EXPECT_EQ(summarize(flat, NAN, 3.0).rise_time, -1.0);
}

// ---------------------------------------------------------------- Simulator

TEST(Simulator, SameSeedIdenticalDifferentSeedDifferent) {
  SensorModelSpec sensors;
  sensors.theta_y.noise_std = 1e-4;
  sensors.theta_m.noise_std = 1e-4;
  sensors.torque.noise_std = 0.01;
  sensors.seed = 11;
  auto run = [&](std::uint64_t seed) {
    sensors.seed = seed;
    auto sim = pdSim({1.0, 0.44, 1.0}, 1, PilotModel{}, sensors);
    sim->setExternalTorque(PilotTorqueProfile({step(0.0, 1.0)}));
    return sim->run(0.5);
  };
  const auto a = run(11), b = run(11), c = run(12);
  ASSERT_EQ(a.size(), 500u);
  ASSERT_EQ(b.size(), a.size());
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].theta_y, b[k].theta_y);
    EXPECT_EQ(a[k].theta_m, b[k].theta_m);
    EXPECT_EQ(a[k].torque_measured, b[k].torque_measured);
    EXPECT_EQ(a[k].torque_command, b[k].torque_command);
    differ += a[k].torque_measured != c[k].torque_measured;
  }
  EXPECT_GT(differ, 490);
}

TEST(Simulator, ClosedLoopMotorFirstMovesDPlusOneSamplesAfterTheFirstCommand) {
  std::vector<std::size_t> first_cmd;
  for (int d : {0, 1, 3}) {
    auto sim = pdSim({1.0, 0.44, 1.0}, d);
    sim->setExternalTorque(PilotTorqueProfile({step(0.0105, 1.0)}));  // first seen at sample 11
    const auto s = sim->run(0.1);
    std::size_t j = s.size(), m = s.size(), a = s.size();
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (j == s.size() && s[k].torque_command != 0.0) j = k;
      if (a == s.size() && s[k].torque_applied != 0.0) a = k;
      if (m == s.size() && s[k].theta_m != 0.0) m = k;
    }
    ASSERT_LT(j, s.size());
    EXPECT_GE(j, 11u);
    EXPECT_EQ(a, j + d) << "d=" << d;
    EXPECT_EQ(m, j + d + 1) << "d=" << d;
    first_cmd.push_back(j);
  }
  EXPECT_EQ(first_cmd[0], first_cmd[1]);
  EXPECT_EQ(first_cmd[0], first_cmd[2]);
}

// Sec. 3.2, Fig. 5: free yoke, PD inner loop, torque step at the admittance input, Ka = 1, Da = 0.44.
TEST(Simulator, FreeYokeRiseTimeFallsWithApparentInertia) {
  const double jas[] = {1.0, 0.7, 0.4, 0.2, 0.1};
  double previous = 1e9;
  for (double ja : jas) {
    auto sim = pdSim({ja, 0.44, 1.0}, 1);
    sim->setExternalTorque(PilotTorqueProfile({step(0.0, 1.0)}));
    const auto s = sim->run(30.0);
    const SimSummary r = summarize(s, 1.0, 3.0);
    ASSERT_FALSE(r.diverged) << "Ja=" << ja;
    ASSERT_GT(r.rise_time, 0.0) << "Ja=" << ja;
    EXPECT_LT(r.rise_time, previous) << "Ja=" << ja;
    // The inner loop is fast against Yref: the rise time is that of Yref's closed-form step response.
    EXPECT_NEAR(r.rise_time, secondOrderRiseTime(ja, 0.44, 1.0), 0.05 * r.rise_time) << "Ja=" << ja;
    previous = r.rise_time;
  }
}

// Sec. 3.2, Fig. 6: Ja = 1, the steady state follows step / Ka.
TEST(Simulator, FreeYokeSteadyStateIsStepOverKa) {
  for (double ka : {0.7, 1.0, 2.0, 3.0, 4.0}) {
    auto sim = pdSim({1.0, 0.44, ka}, 1);
    sim->setExternalTorque(PilotTorqueProfile({step(0.0, 1.0)}));
    const auto s = sim->run(40.0);
    const SimSummary r = summarize(s, 1.0 / ka, 3.0);
    ASSERT_FALSE(r.diverged) << "Ka=" << ka;
    EXPECT_NEAR(r.final_theta_y, 1.0 / ka, 0.02 / ka) << "Ka=" << ka;
    EXPECT_LT(std::abs(r.steady_state_error), 0.02 / ka);
  }
}

// Sec. 3.3: a pilot (Jp 0.02, Dp 5.5, Kp 10) pushing 1 N.m on the PD-controlled yoke at Ja = 1.
// At rest the yoke spring carries C_mes = C_p - Kp theta and the admittance gives theta = C_mes / Ka, so
// theta = C_p / (Ka + Kp).
TEST(Simulator, PilotAttachedStaysBoundedAndSettlesAtStaticEquilibrium) {
  const PilotModel pilot = pilotWith({0.02, 5.5, 10.0}, {}, {step(0.5, 1.0)});
  auto sim = pdSim({1.0, 0.44, 1.0}, 1, pilot);
  const auto s = sim->run(15.0);
  const SimSummary r = summarize(s, 1.0 / 11.0, 3.0);
  ASSERT_EQ(s.size(), 15000u);
  EXPECT_FALSE(r.diverged);
  EXPECT_LT(r.peak_abs_theta_y, 0.2);
  EXPECT_NEAR(r.final_theta_y, 1.0 / 11.0, 0.02 / 11.0);
  const double n_kt = 100.0 * 0.1;
  for (const SimSample& x : s) {
    ASSERT_NEAR(x.motor_current, x.torque_applied / n_kt, 1e-12);
    ASSERT_EQ(x.pilot_torque, x.t >= 0.5 ? 1.0 : 0.0);
  }
  EXPECT_NEAR(r.peak_abs_current, [&] {
    double p = 0;
    for (const SimSample& x : s) p = std::max(p, std::abs(x.torque_applied));
    return p / n_kt;
  }(), 1e-12);
}

TEST(Simulator, StepIsAllocationFree) {
  auto sim = pdSim({1.0, 0.44, 1.0}, 1, pilotWith({0.02, 5.5, 10.0}));
  sim->setExternalTorque(PilotTorqueProfile({step(0.0, 1.0)}));
  sim->step();
  g_allocations = 0;
  g_counting = true;
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) sum += sim->step().theta_y;
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_GT(sum, 0.0);  // it moved
}

TEST(Simulator, RejectsMismatchedSampleTime) {
  SimulatorConfig cfg;
  cfg.control.sample_time = 2e-3;
  try {
    Simulator sim(cfg, PilotModel{}, std::make_unique<PdController>(PdGains{}, 2e-3), AdmittanceParams{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control.sample_time"), std::string::npos) << e.what();
  }
}

TEST(Simulator, RunStopsAtDivergence) {
  // An absurdly stiff proportional gain with a 3-sample delay cannot be stable.
  SimulatorConfig cfg;
  cfg.plant.command_delay = 3;
  cfg.control.torque_limit = 1e6;
  cfg.divergence_bound_rad = 0.5;
  PdGains g;
  g.Kp = 5e4;
  g.Kv = 0.0;
  Simulator sim(cfg, PilotModel{}, std::make_unique<PdController>(g, 1e-3), AdmittanceParams{1.0, 0.44, 1.0});
  sim.setExternalTorque(PilotTorqueProfile({step(0.0, 1.0)}));
  const auto s = sim.run(10.0);
  ASSERT_LT(s.size(), 10000u);
  EXPECT_TRUE(isDiverged(s.back(), 0.5));
  for (std::size_t k = 0; k + 1 < s.size(); ++k) EXPECT_FALSE(isDiverged(s[k], 0.5));
  EXPECT_TRUE(summarize(s, NAN, 0.5).diverged);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
