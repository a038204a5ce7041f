// The complete yoke control law: fade-in, tare, impedance smoothing, input rejection, activity, saturation,
// closed-loop statics and allocation-freeness of step().
#include <cmath>
#include <complex>
#include <string>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/control/control_law.h"
#include "active_yoke/core/lti/discretization.h"
#include "active_yoke/core/control/pd_controller.h"
#include "active_yoke/core/control/state_space_controller.h"
#include "active_yoke/core/model/yoke_plant.h"

#include "allocation_counter.h"

namespace active_yoke {
namespace {

constexpr double kT = 1e-3;
const AdmittanceParams kPaper{0.1, 0.44, 1.0};

ControlLawConfig config(double T = kT) {
  ControlLawConfig c;
  c.sample_time = T;
  return c;
}

std::unique_ptr<YokeControlLaw> pdLaw(const ControlLawConfig& c, const AdmittanceParams& p = kPaper) {
  return std::make_unique<YokeControlLaw>(std::make_unique<PdController>(PdGains{}, c.sample_time), p, c);
}

ControlLawInput measured(double theta_y, double theta_m, double torque, double external = 0.0) {
  ControlLawInput in;
  in.theta_y = theta_y;
  in.theta_m = theta_m;
  in.torque_measured = torque;
  in.external_torque = external;
  return in;
}

TEST(ControlLaw, FadeInRampsLinearly) {
  ControlLawConfig c = config();
  c.fade_in_time = 0.1;
  auto law = pdLaw(c);
  law->start(0.0, 0.0, 2.0);
  for (int k = 0; k < 150; ++k) {
    const ControlLawOutput out = law->step(measured(0.0, 0.0, 2.0));
    const double expected = std::min(1.0, k * kT / 0.1);
    EXPECT_NEAR(out.fade, expected, 1e-12) << k;
    EXPECT_NEAR(out.torque_input, expected * 2.0, 1e-12) << k;
  }
  // A restart begins the ramp again; without fade-in the input is there from the first cycle.
  law->start(0.0, 0.0, 2.0);
  EXPECT_EQ(law->step(measured(0.0, 0.0, 2.0)).fade, 0.0);
  auto instant = pdLaw(config());
  instant->start(0.0, 0.0, 2.0);
  const ControlLawOutput out = instant->step(measured(0.0, 0.0, 2.0));
  EXPECT_EQ(out.fade, 1.0);
  EXPECT_EQ(out.torque_input, 2.0);
}

TEST(ControlLaw, TareRemovesTheTorqueReadAtStart) {
  ControlLawConfig c = config();
  c.tare_on_start = true;
  auto law = pdLaw(c);
  law->start(0.0, 0.0, 1.5);
  EXPECT_EQ(law->tare(), 1.5);
  EXPECT_EQ(law->step(measured(0.0, 0.0, 1.5)).torque_input, 0.0);
  EXPECT_DOUBLE_EQ(law->step(measured(0.0, 0.0, 2.5, 0.25)).torque_input, 1.0 + 0.25);
  auto plain = pdLaw(config());
  plain->start(0.0, 0.0, 1.5);
  EXPECT_EQ(plain->tare(), 0.0);
  EXPECT_EQ(plain->step(measured(0.0, 0.0, 1.5)).torque_input, 1.5);
}

TEST(ControlLaw, StartIsBumpless) {
  auto law = pdLaw(config());
  law->start(0.3, 0.29, 0.0);
  const ControlLawOutput out = law->step(measured(0.3, 0.29, 0.0));
  EXPECT_TRUE(out.active);
  EXPECT_NEAR(out.theta_ref, 0.3, 1e-5);   // only the spring's pull over one sample
  EXPECT_NEAR(out.torque_command, 0.0, 1e-2);  // no derivative kick from theta_m, no error step
  EXPECT_FALSE(out.saturated);
}

// Time for the in-force Ja to cover 1 - 1/e of a 1.0 -> 0.2 step, at a given loop rate.
double measuredTimeConstant(double T, double smoothing) {
  ControlLawConfig c = config(T);
  c.smoothing_time = smoothing;
  auto law = pdLaw(c, {1.0, 0.44, 1.0});
  law->start(0.0, 0.0, 0.0);
  AdmittanceParams target{0.2, 0.44, 1.0};
  EXPECT_TRUE(law->setTarget(target));
  EXPECT_EQ(law->target().Ja, 0.2);
  const double gap0 = 0.8;
  double prev_t = 0.0, prev_gap = gap0;
  for (int k = 1; k < 100000; ++k) {
    law->step(measured(0.0, 0.0, 0.0));
    const double t = k * T, gap = law->inForce().Ja - 0.2;
    EXPECT_NEAR(gap / gap0, std::exp(-t / smoothing), 1e-9) << "T = " << T << " k = " << k;
    if (gap <= gap0 / M_E) return prev_t + (prev_gap - gap0 / M_E) / (prev_gap - gap) * T;  // interpolated
    prev_t = t;
    prev_gap = gap;
  }
  return -1.0;
}

TEST(ControlLaw, SmoothingIsRateIndependent) {
  const double tau = 0.05;
  const double t500 = measuredTimeConstant(2e-3, tau), t2000 = measuredTimeConstant(0.5e-3, tau);
  // An exponential sampled exactly, interpolated linearly inside one sample: error far below a sample.
  EXPECT_NEAR(t500, tau, 0.1 * 2e-3);
  EXPECT_NEAR(t2000, tau, 0.1 * 0.5e-3);
  EXPECT_NEAR(t500, t2000, 0.1 * 2e-3);
}

TEST(ControlLaw, SmoothingSnapsOntoTargetAndZeroIsImmediate) {
  ControlLawConfig c = config();
  c.smoothing_time = 0.01;
  auto law = pdLaw(c);
  law->start(0.0, 0.0, 0.0);
  const AdmittanceParams target{0.3, 1.0, 0.0};  // Ka -> 0 exercises the absolute floor
  ASSERT_TRUE(law->setTarget(target));
  for (int k = 0; k < 2000; ++k) law->step(measured(0.0, 0.0, 0.0));
  EXPECT_EQ(law->inForce().Ja, 0.3);
  EXPECT_EQ(law->inForce().Da, 1.0);
  EXPECT_EQ(law->inForce().Ka, 0.0);
  ASSERT_TRUE(law->setSmoothingTime(0.0));
  ASSERT_TRUE(law->setTarget(kPaper));
  law->step(measured(0.0, 0.0, 0.0));
  EXPECT_EQ(law->inForce().Ja, kPaper.Ja);
  EXPECT_EQ(law->inForce().Ka, kPaper.Ka);
  EXPECT_FALSE(law->setSmoothingTime(-1.0));
  EXPECT_FALSE(law->setSmoothingTime(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(law->config().smoothing_time, 0.0);
}

TEST(ControlLaw, SetTargetRefusesBadValues) {
  auto law = pdLaw(config());
  law->start(0.0, 0.0, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const AdmittanceParams& bad : {AdmittanceParams{0.0, 0.44, 1.0}, AdmittanceParams{-1.0, 0.44, 1.0},
                                      AdmittanceParams{0.1, -0.1, 1.0}, AdmittanceParams{0.1, 0.44, -2.0},
                                      AdmittanceParams{nan, 0.44, 1.0}}) {
    EXPECT_FALSE(law->setTarget(bad));
    EXPECT_EQ(law->target().Ja, kPaper.Ja);
    EXPECT_EQ(law->target().Da, kPaper.Da);
    EXPECT_EQ(law->target().Ka, kPaper.Ka);
    law->step(measured(0.0, 0.0, 0.0));
    EXPECT_EQ(law->inForce().Ja, kPaper.Ja);
  }
}

TEST(ControlLaw, NonFiniteMeasurementGivesZeroTorqueAndHoldsState) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ControlLawConfig c = config();
  c.fade_in_time = 0.05;
  auto law = pdLaw(c), twin = pdLaw(c);
  law->start(0.0, 0.0, 0.0);
  twin->start(0.0, 0.0, 0.0);
  auto input = [](int k) { return measured(0.001 * std::sin(0.01 * k), 0.0011 * std::sin(0.01 * k), 1.0); };
  for (int k = 0; k < 30; ++k) {
    law->step(input(k));
    twin->step(input(k));
  }
  for (int field = 0; field < 3; ++field) {
    ControlLawInput bad = input(30);
    (field == 0 ? bad.theta_y : field == 1 ? bad.theta_m : bad.torque_measured) = nan;
    const ControlLawOutput out = law->step(bad);
    EXPECT_EQ(out.torque_command, 0.0);
    EXPECT_TRUE(out.input_rejected);
    EXPECT_TRUE(out.active);
  }
  ControlLawInput inf = input(30);
  inf.theta_y = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(law->step(inf).input_rejected);
  // The outer loop held: the same theta_ref and fade as a twin that never saw the bad samples. The inner
  // controller was re-seeded at the first good sample (its derivative restarts there instead of differentiating
  // across the gap), so its command joins the twin's once the derivative filter (tau_v = T) has settled.
  for (int k = 30; k < 200; ++k) {
    const ControlLawOutput a = law->step(input(k)), b = twin->step(input(k));
    EXPECT_EQ(a.theta_ref, b.theta_ref) << k;
    EXPECT_EQ(a.fade, b.fade) << k;
    if (k >= 70) {
      EXPECT_NEAR(a.torque_command, b.torque_command, 1e-9) << k;
    }
    EXPECT_FALSE(a.input_rejected);
  }
}

TEST(ControlLaw, NonFiniteExternalTorqueCountsAsZeroButIsFlagged) {
  auto law = pdLaw(config()), twin = pdLaw(config());
  law->start(0.0, 0.0, 0.5);
  twin->start(0.0, 0.0, 0.5);
  for (int k = 0; k < 50; ++k) {
    const ControlLawOutput a = law->step(measured(0.0, 0.0, 0.5, std::numeric_limits<double>::quiet_NaN()));
    const ControlLawOutput b = twin->step(measured(0.0, 0.0, 0.5, 0.0));
    EXPECT_TRUE(a.input_rejected);
    EXPECT_FALSE(b.input_rejected);
    EXPECT_EQ(a.torque_command, b.torque_command);
    EXPECT_EQ(a.theta_ref, b.theta_ref);
  }
  EXPECT_NE(law->step(measured(0.0, 0.0, 0.5)).torque_command, 0.0);  // the cycle kept running
}

TEST(ControlLaw, InactiveCommandsNothing) {
  auto law = pdLaw(config());
  EXPECT_FALSE(law->active());
  ControlLawOutput out = law->step(measured(1.0, -1.0, 10.0, 5.0));
  EXPECT_EQ(out.torque_command, 0.0);
  EXPECT_FALSE(out.active);
  law->start(0.0, 0.0, 0.0);
  EXPECT_TRUE(law->active());
  out = law->step(measured(0.1, 0.0, 0.0));
  EXPECT_NE(out.torque_command, 0.0);
  law->stop();
  EXPECT_FALSE(law->active());
  out = law->step(measured(0.1, 0.0, 0.0));
  EXPECT_EQ(out.torque_command, 0.0);
  EXPECT_FALSE(out.active);
  // A start with a non-finite reading is refused.
  law->start(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  EXPECT_FALSE(law->active());
}

TEST(ControlLaw, SaturationIsFlagged) {
  ControlLawConfig c = config();
  c.torque_limit = 20.0;
  auto law = pdLaw(c);
  law->start(0.0, 0.0, 0.0);
  ControlLawOutput out = law->step(measured(1.0, 1.0, 0.0));  // Kp * (-1 rad) = -150 N.m
  EXPECT_EQ(out.torque_command, -20.0);
  EXPECT_TRUE(out.saturated);
  out = law->step(measured(-1.0, -1.0, 0.0));
  EXPECT_EQ(out.torque_command, 20.0);
  EXPECT_TRUE(out.saturated);
  law->start(0.0, 0.0, 0.0);
  out = law->step(measured(0.01, 0.0, 0.0));  // theta_m unchanged: no derivative kick
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(out.torque_command, 150.0 * (out.theta_ref - 0.01), 1e-12);
}

TEST(ControlLaw, MinimalModeHoldsReference) {
  auto law = pdLaw(config());
  law->start(0.2, 0.2, 0.0);
  law->setAdmittanceMode(AdmittanceMode::kMinimal);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(law->step(measured(0.2, 0.2, 5.0)).theta_ref, 0.2);
}

TEST(ControlLaw, ClosedLoopSettlesOnReferencePlusServoCompliance) {
  // Pilot pushes with a constant Cp on the ZOH plant, 1-sample command delay. Statics: C_mes = Cp,
  // theta_ref = Cp/Ka, motor torque -Cp = Kp (theta_ref - theta_y)  =>  theta_y = Cp/Ka + Cp/Kp.
  using namespace plant_index;
  const StateSpace plant = discretizeZoh(yokePlantModel(YokePlantParams{}), kT);
  auto law = pdLaw(config());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  law->start(0.0, 0.0, 0.0);
  const double Cp = 0.5;
  double delayed = 0.0, th = 0.0;
  for (int k = 0; k < 25000; ++k) {
    const Eigen::VectorXd y = plant.C * x;
    th = y(kOutThetaY);
    const ControlLawOutput out = law->step(measured(y(kOutThetaY), y(kOutThetaM), y(kOutTorque)));
    ASSERT_FALSE(out.saturated);
    x = plant.A * x + plant.B.col(kMotorTorque) * delayed + plant.B.col(kPilotTorque) * Cp;
    delayed = out.torque_command;
  }
  EXPECT_NEAR(th, Cp / kPaper.Ka + Cp / 150.0, 1e-6);
}

TEST(ControlLaw, ConstructorRejectsBadConfiguration) {
  auto pd = [] { return std::make_unique<PdController>(PdGains{}, kT); };
  ControlLawConfig c = config();
  c.torque_limit = 0.0;
  EXPECT_THROW(YokeControlLaw(pd(), kPaper, c), std::invalid_argument);
  c = config();
  c.fade_in_time = -1.0;
  EXPECT_THROW(YokeControlLaw(pd(), kPaper, c), std::invalid_argument);
  c = config();
  c.smoothing_time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(YokeControlLaw(pd(), kPaper, c), std::invalid_argument);
  EXPECT_THROW(YokeControlLaw(std::make_unique<PdController>(PdGains{}, 2e-3), kPaper, config()),
               std::invalid_argument);
  EXPECT_THROW(YokeControlLaw(nullptr, kPaper, config()), std::invalid_argument);
  try {
    YokeControlLaw(pd(), AdmittanceParams{0.1, -1.0, 1.0}, config());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Da"), std::string::npos) << e.what();
  }
}

TEST(ControlLaw, CounterSeesAllocations) {  // the allocation check below can fail
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<double>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations, 1);
#if defined(__GLIBC__)
  g_allocations = 0;
  g_counting = true;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(50);  // Eigen goes through malloc, not operator new
  g_counting = false;
  EXPECT_GE(g_allocations, 1);
  EXPECT_EQ(e.size(), 50);
#endif
}

void expectAllocationFree(YokeControlLaw& law) {
  std::vector<ControlLawOutput> outs(3000);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const AdmittanceParams next{0.3, 0.6, 2.0};
  g_allocations = 0;
  g_counting = true;
  law.start(0.01, 0.01, 0.2);  // enabling (seeding the inner controller) is on the control thread too
  for (int k = 0; k < 3000; ++k) {
    if (k == 2500) {
      law.stop();
      law.start(0.012, 0.012, 0.1);
    }
    if (k == 500) law.setTarget(next);
    if (k == 1500) law.setAdmittanceMode(AdmittanceMode::kMinimal);
    if (k == 1600) law.setAdmittanceMode(AdmittanceMode::kNormal);
    ControlLawInput in = measured(0.01 * std::sin(0.003 * k), 0.0101 * std::sin(0.003 * k), 0.2 + std::cos(0.002 * k),
                                  k % 97 == 0 ? nan : 0.1);
    if (k % 211 == 0) in.theta_m = nan;
    outs[k] = law.step(in);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(law.inForce().Ja, next.Ja);  // the smoothing did run inside the counted region
  EXPECT_TRUE(outs[211].input_rejected);
}

TEST(ControlLaw, StepDoesNotAllocatePd) {
  ControlLawConfig c = config();
  c.fade_in_time = 0.2;
  c.smoothing_time = 0.05;
  c.tare_on_start = true;
  auto law = pdLaw(c);
  expectAllocationFree(*law);
}

TEST(ControlLaw, StepDoesNotAllocateStateSpace) {
  StateSpaceControllerSpec spec;
  Eigen::MatrixXd A(2, 2), B(2, 3), C(1, 2), D(1, 3);
  A << -14.85, 388.1, -1.099, -120.8;
  B << -1854, -29.4, 20.79, 471, 12.31, 2.032;
  C << -0.03916, 3.374;
  D << 0.3516, -0.3053, -0.02547;
  spec.system = StateSpace(A, B, C, D);
  ControlLawConfig c = config();
  c.fade_in_time = 0.2;
  c.smoothing_time = 0.05;
  YokeControlLaw law(std::make_unique<StateSpaceController>(spec, kT), kPaper, c);
  expectAllocationFree(law);
}

TEST(ControlLaw, StartRefusedWhileTheYokeIsHeldAndTheTareIsBounded) {
  ControlLawConfig c = config();
  c.tare_on_start = true;
  c.enable_torque_max = 1.0;
  auto law = pdLaw(c);
  EXPECT_EQ(law->start(0.0, 0.0, 2.5), StartResult::kTorqueHeld);
  EXPECT_FALSE(law->active());
  EXPECT_EQ(law->start(0.0, 0.0, -1.01), StartResult::kTorqueHeld);
  EXPECT_EQ(law->start(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0), StartResult::kNonFinite);
  EXPECT_EQ(law->start(0.0, 0.0, 0.4), StartResult::kStarted);
  EXPECT_TRUE(law->active());
  EXPECT_EQ(law->tare(), 0.4);
  EXPECT_NE(std::string(startResultText(StartResult::kTorqueHeld)).find("held"), std::string::npos);
}

TEST(ControlLaw, OutputRampsInAfterStartExactly) {
  // The inner controller's inputs do not depend on its output here, so the ramped command is exactly
  // min(1, (n + 1) T / resume_time) times the command of the same law without a ramp.
  ControlLawConfig plain = config(), ramped = config();
  ramped.resume_time = 0.01;  // 10 samples
  auto a = pdLaw(plain), b = pdLaw(ramped);
  a->start(0.0, 0.0, 0.0);
  b->start(0.0, 0.0, 0.0);
  for (int n = 0; n < 30; ++n) {
    const ControlLawInput in = measured(0.0, 0.001 * n, 0.5);
    const double full = a->step(in).torque_command;
    const ControlLawOutput o = b->step(in);
    const double w = std::min(1.0, (n + 1) / 10.0);
    EXPECT_NEAR(o.output_fade, w, 1e-12) << n;
    EXPECT_NEAR(o.torque_command, w * full, 1e-12) << n;
  }
}

TEST(ControlLaw, RecoveryAfterANonFiniteBurstDoesNotKick) {
  // theta_m moves 0.05 rad while the measurements are NaN (50 cycles). Differentiating that as one sample would
  // ask Kv * 0.05 / T-ish torque (the 20 N.m clamp); re-seeded at the first good sample, the command stays small.
  for (double resume : {0.0, 0.05}) {
    ControlLawConfig c = config();
    c.resume_time = resume;
    auto law = pdLaw(c);
    law->start(0.0, 0.0, 0.0);
    double before = 0.0;
    for (int k = 0; k < 200; ++k) before = law->step(measured(0.0, 0.0, 0.0)).torque_command;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 50; ++k) {
      const ControlLawOutput o = law->step(measured(nan, nan, nan));
      EXPECT_TRUE(o.input_rejected);
      EXPECT_EQ(o.torque_command, 0.0);
    }
    double worst = 0.0;
    for (int k = 0; k < 100; ++k) {
      const ControlLawOutput o = law->step(measured(0.05, 0.05, 0.0));
      EXPECT_FALSE(o.input_rejected);
      worst = std::max(worst, std::abs(o.torque_command));
    }
    // Kp (theta_ref - theta_y) = 150 * 0.05 = 7.5 N.m is the honest answer to a yoke that moved 0.05 rad.
    EXPECT_LE(worst, 150.0 * 0.05 + 0.5) << "resume_time " << resume << ", before " << before;
  }
}

TEST(ControlLaw, AfterAGapTheOutputRampsBackOverTheGapsLengthResumeTimeAtMost) {
  // resume_time 50 ms = 50 samples. The output fade reported by the law is the oracle: (n + 1) / ramp samples.
  for (const int gap : {1, 5, 20, 200}) {
    ControlLawConfig c = config();
    c.resume_time = 0.05;
    auto law = pdLaw(c);
    law->start(0.0, 0.0, 0.0);
    for (int k = 0; k < 100; ++k) law->step(measured(0.0, 0.0, 0.0));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < gap; ++k) law->step(measured(nan, nan, nan));
    const int ramp = std::min(gap, 50);
    for (int n = 0; n < ramp + 2; ++n) {
      const ControlLawOutput o = law->step(measured(0.0, 0.0, 0.0));
      EXPECT_NEAR(o.output_fade, std::min(1.0, (n + 1.0) / ramp), 1e-12) << "gap " << gap << ", sample " << n;
    }
  }
  // After start() the ramp is the whole resume_time, whatever gap came before.
  ControlLawConfig c = config();
  c.resume_time = 0.05;
  auto law = pdLaw(c);
  law->start(0.0, 0.0, 0.0);
  law->step(measured(std::nan(""), 0.0, 0.0));
  law->stop();
  law->start(0.0, 0.0, 0.0);
  EXPECT_NEAR(law->step(measured(0.0, 0.0, 0.0)).output_fade, 1.0 / 50.0, 1e-12);
}

// Yoke compensation against its closed form. With the servo replaced by an ideal one (theta_y = theta_ref, no
// lag: a P-only law has servo lag 0), the yoke equation of eq. (1) gives the pilot torque
//   C_p = Jy theta_y'' + C_mes + f (omega_y - omega_m) = Jy theta_y'' + (1 + (f/k) s) C_mes,
// so with theta_ref = Y_int (1 + (f/k) s) C_mes and Y_int = 1/((Ja - Jy) s^2 + Da s + Ka) the free yoke feels
// exactly Yref. The law is driven with a sine of C_mes; theta_ref is fitted; the felt impedance C_p/theta_y is
// formed from the closed form above and compared with Zref (Tustin warping is O((wT)^2) = 1e-5 here).
std::complex<double> feltWithIdealServo(bool compensate, const AdmittanceParams& p, double w) {
  const double Jy = 0.03, f = 2.5, k = 800.0;
  ControlLawConfig c = config();
  c.compensate_yoke = compensate;
  c.yoke_inertia = Jy;
  c.friction_lead = f / k;
  PdGains p_only;
  p_only.Kv = 0.0;
  YokeControlLaw law(std::make_unique<PdController>(p_only, kT), p, c);
  EXPECT_DOUBLE_EQ(law.compensationLead(), compensate ? f / k : 0.0);
  law.start(0.0, 0.0, 0.0);
  const double amp = 0.5, settle = 40.0, span = 4.0 * 2.0 * M_PI / w;
  double ss = 0, sc = 0, cs = 0, cc = 0;
  const long n0 = std::lround(settle / kT), n1 = n0 + std::lround(span / kT);
  for (long i = 0; i < n1; ++i) {
    const double t = i * kT;
    const ControlLawOutput out = law.step(measured(0.0, 0.0, amp * std::sin(w * t)));
    if (i >= n0) {
      ss += out.theta_ref * std::sin(w * t);
      sc += out.theta_ref * std::cos(w * t);
      cs += std::sin(w * t) * std::sin(w * t);
      cc += std::cos(w * t) * std::cos(w * t);
    }
  }
  // theta_ref = Re(theta e^{jwt}) with C_mes = Re(amp e^{jwt}) (sin/cos fit over whole periods).
  const std::complex<double> theta(ss / cs, sc / cc);
  const std::complex<double> s(0.0, w);
  const std::complex<double> Cp = Jy * s * s * theta + (1.0 + (f / k) * s) * amp;
  return Cp / theta;
}

TEST(ControlLaw, YokeCompensationWithAnIdealServoFeelsExactlyYref) {
  const AdmittanceParams p{0.1, 0.44, 1.0};
  for (double w : {1.0, 3.0, 10.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> zref = p.Ja * s * s + p.Da * s + p.Ka;
    const std::complex<double> z = feltWithIdealServo(true, p, w);
    EXPECT_LT(std::abs(z / zref - 1.0), 2e-3) << "w " << w << " felt " << z << " ref " << zref;
    // Without compensation the yoke is felt on top (and the unseen friction adds (f/k) s (Da s + Ka)).
    const std::complex<double> z_off = feltWithIdealServo(false, p, w);
    const std::complex<double> zoff_ref = 0.03 * s * s + (1.0 + 2.5 / 800.0 * s) * zref;
    EXPECT_LT(std::abs(z_off / zoff_ref - 1.0), 2e-3) << "w " << w;
    EXPECT_GT(std::abs(z_off / zref - 1.0), 0.02) << "w " << w;  // the test can tell the two apart (3 % at 1 rad/s)
  }
}

TEST(ControlLaw, YokeCompensationRefusesJaAtOrBelowTheYokeAndIsBumpless) {
  ControlLawConfig c = config();
  c.compensate_yoke = true;
  c.yoke_inertia = 0.03;
  c.friction_lead = 2.5 / 800.0;
  try {
    YokeControlLaw bad(std::make_unique<PdController>(PdGains{}, kT), AdmittanceParams{0.02, 0.44, 1.0}, c);
    ADD_FAILURE() << "Ja 0.02 below Jy 0.03 was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("admittance.Ja = 0.02"), std::string::npos) << m;
    EXPECT_NE(m.find("0.03"), std::string::npos) << m;
    EXPECT_NE(m.find("felt"), std::string::npos) << m;
  }
  auto law = std::make_unique<YokeControlLaw>(std::make_unique<PdController>(PdGains{}, kT),
                                              AdmittanceParams{0.2, 0.44, 1.0}, c);
  // PD lag Kv/Kp = 0.032 s on top of f/k.
  EXPECT_NEAR(law->compensationLead(), 2.5 / 800.0 + 4.8 / 150.0, 1e-15);
  EXPECT_FALSE(law->setTarget(AdmittanceParams{0.03, 0.44, 1.0}));
  EXPECT_TRUE(law->setTarget(AdmittanceParams{0.031, 0.44, 1.0}));
  EXPECT_TRUE(law->setTarget(AdmittanceParams{0.2, 0.44, 1.0}));
  law->start(0.0, 0.0, 0.0);
  double prev = 0.0, max_jump = 0.0;
  for (int i = 0; i < 3000; ++i) {
    if (i == 1500) {
      ASSERT_TRUE(law->setTarget(AdmittanceParams{0.05, 0.44, 1.0}));  // live change mid-motion
    }
    const ControlLawOutput out = law->step(measured(prev, prev, 1.0));
    if (i > 0) max_jump = std::max(max_jump, std::abs(out.theta_ref - prev));
    prev = out.theta_ref;
  }
  // In force: felt Ja (the target), the model running Ja - Jy.
  EXPECT_NEAR(law->inForce().Ja, 0.05, 1e-9);
  EXPECT_NEAR(law->internalInForce().Ja, 0.02, 1e-9);
  // Bumpless: no sample-to-sample step in theta_ref beyond what the motion itself makes (|omega| T < 5e-3 rad).
  EXPECT_LT(max_jump, 5e-3);
}

}  // namespace
}  // namespace active_yoke
