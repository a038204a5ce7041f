// Test 2: live reconfigure of the impedance through a real dynamic_reconfigure::Client.
//  - Ja 1.0 -> 0.2 (felt, the shipped config compensates the yoke) mid-run: the admittance model's state
//    (theta = theta_ref - lead omega_ref, omega_ref) and theta_ref have no jump (each step stays within what the
//    rates allow), Ja in force moves to 0.2 (first-order smoothing, smoothing_time 0.2 s), the model runs
//    Ja_internal = Ja - plant.Jy, and the admittance dynamics identified from controller/state (least squares of
//    J in J domega/dt = C - Da omega - Ka theta on the Tustin midpoints) give Ja_internal before and after.
//  - Ja = 0, Ja = NaN and Da = -1 are refused: the reply holds the old values and so does the controller.
#include "suite_fixture.h"

#include <dynamic_reconfigure/client.h>

#include <limits>

#include "active_yoke/ControllerReconfigureConfig.h"
#include "reconfigure_request.h"
#include "active_yoke/ControllerState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {
constexpr double kT = 1e-3;  // [s], rate_hz 1000 of config/yoke.yaml
constexpr double kJy = 0.03;  // [kg.m^2], plant.Jy of config/yoke.yaml: what compensation removes from every Ja

using Ctl = ControllerState::ConstPtr;

// The admittance model's own position: theta_ref carries the compensation's velocity feed-forward.
double modelTheta(const Ctl& s) { return s->theta_ref - s->compensation_lead * s->omega_ref; }

// What drives the model's acceleration: J domega/dt = this [N.m].
double modelResidual(const Ctl& s, double Da, double Ka) {
  return s->torque_input + s->external_torque - Da * s->omega_ref - Ka * modelTheta(s);
}

// Least-squares inertia of the admittance model over cycles [k0, k1] (needs every cycle).
double identifyJa(const std::map<std::uint64_t, Ctl>& c, std::uint64_t k0, std::uint64_t k1, double Da, double Ka) {
  double num = 0.0, den = 0.0;
  for (std::uint64_t k = k0 + 1; k <= k1; ++k) {
    const auto& a = c.at(k - 1);
    const auto& b = c.at(k);
    auto residual = [&](const Ctl& s) { return modelResidual(s, Da, Ka); };
    const double wdot = (b->omega_ref - a->omega_ref) / kT;
    const double r = 0.5 * (residual(a) + residual(b));
    num += wdot * r;
    den += wdot * wdot;
  }
  return num / den;
}

}  // namespace

TEST(Reconfigure, LiveJaChangeAndRefusals) {
  ros::NodeHandle nh;
  Recorder<ControllerState> ctl(nh, "/pilot/controller/state");
  LockstepGate gate(nh, [&] { return ctl.connected(); });
  dynamic_reconfigure::Client<ControllerReconfigureConfig> client("/pilot/controller");
  ASSERT_TRUE(ros::service::waitForService("/pilot/controller/set_parameters", ros::Duration(kStartTimeout)));

  // Let the sine (from 0.6 s) drive the admittance with Ja = 1.0 for a while.
  ASSERT_TRUE(waitCycle(ctl, 2000, simBudget(2.0)));
  // The last state received lags the loop: take the cycle before the request, so every later cycle is a
  // candidate for the change.
  const std::uint64_t k_request = ctl.last()->cycle;
  ControllerReconfigureConfig cfg = request(0.2, 0.44, 1.0, 0.2);
  ASSERT_TRUE(client.setConfiguration(cfg));
  EXPECT_DOUBLE_EQ(cfg.Ja, 0.2);
  EXPECT_DOUBLE_EQ(cfg.Da, 0.44);
  EXPECT_DOUBLE_EQ(cfg.Ka, 1.0);

  // Find where the change took effect, then let it settle (5 smoothing time constants) and run on.
  std::uint64_t k_change = 0;
  ASSERT_TRUE(waitUntil([&] {
    for (const auto& kv : byCycle(ctl.snapshot()))
      if (kv.first >= k_request && kv.second->Ja < 1.0 - 1e-9) { k_change = kv.first; return true; }
    return false;
  }, simBudget(0.5))) << "Ja in force never left 1.0 after the accepted request";
  const std::uint64_t k_settled = k_change + 1000, k_end = k_settled + 2000;
  ASSERT_TRUE(waitCycle(ctl, k_end, simBudget(3.0)));

  // Refused requests, made while it keeps running: the reply carries the old (accepted) values.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& bad : {request(0.0, 0.44, 1.0, 0.2), request(nan, 0.44, 1.0, 0.2), request(0.2, -1.0, 1.0, 0.2)}) {
    ControllerReconfigureConfig reply = bad;
    ASSERT_TRUE(client.setConfiguration(reply));
    EXPECT_DOUBLE_EQ(reply.Ja, 0.2) << "requested Ja " << bad.Ja << ", Da " << bad.Da;
    EXPECT_DOUBLE_EQ(reply.Da, 0.44) << "requested Ja " << bad.Ja << ", Da " << bad.Da;
    EXPECT_DOUBLE_EQ(reply.Ka, 1.0) << "requested Ja " << bad.Ja << ", Da " << bad.Da;
  }
  const std::uint64_t k_refused = ctl.last()->cycle;
  ASSERT_TRUE(waitCycle(ctl, k_refused + 500, simBudget(0.5)));

  const auto c = byCycle(ctl.snapshot());
  for (std::uint64_t k = 1000; k <= k_refused + 500; ++k) ASSERT_TRUE(c.count(k)) << "controller/state " << k;

  // The shipped config compensates the yoke: Ja is the felt inertia, the model runs Ja - plant.Jy, and
  // theta_ref leads the model's position by lead * omega_ref (a constant of the inner law, so a Ja change
  // leaves it alone).
  const double lead = c.at(1000)->compensation_lead;
  ASSERT_TRUE(c.at(1000)->yoke_compensated) << "config/yoke.yaml ships admittance.compensate_yoke: true";
  EXPECT_GT(lead, 0.0);
  for (std::uint64_t k = 1000; k <= k_end; ++k) {
    ASSERT_DOUBLE_EQ(c.at(k)->compensation_lead, lead) << k;
    ASSERT_NEAR(c.at(k)->Ja_internal, c.at(k)->Ja - kJy, 1e-12) << k;
  }
  // No jump: the model's position steps by what its rate allows (Tustin: T (w_k + w_k-1) / 2), its rate by
  // what its acceleration allows (T (a_k + a_k-1) / 2, a = residual / Ja_internal), and theta_ref by the sum.
  for (std::uint64_t k = 1001; k <= k_end; ++k) {
    const auto& a = c.at(k - 1);
    const auto& b = c.at(k);
    const double d_theta = 1.5 * kT * std::max(std::fabs(a->omega_ref), std::fabs(b->omega_ref)) + 1e-7;
    const double d_omega = 1.5 * kT *
        std::max(std::fabs(modelResidual(a, a->Da, a->Ka)) / a->Ja_internal,
                 std::fabs(modelResidual(b, b->Da, b->Ka)) / b->Ja_internal) + 1e-7;
    ASSERT_LE(std::fabs(modelTheta(b) - modelTheta(a)), d_theta) << "model position jump at cycle " << k
        << " (change took effect at " << k_change << ")";
    ASSERT_LE(std::fabs(b->omega_ref - a->omega_ref), d_omega) << "omega_ref jump at cycle " << k
        << " (change took effect at " << k_change << ")";
    ASSERT_LE(std::fabs(b->theta_ref - a->theta_ref), d_theta + lead * d_omega) << "theta_ref jump at cycle " << k
        << " (change took effect at " << k_change << ")";
  }
  // Ja in force: 1.0 before, smoothly (monotonically) down to 0.2; Da, Ka untouched.
  EXPECT_DOUBLE_EQ(c.at(k_change - 1)->Ja, 1.0);
  for (std::uint64_t k = k_change; k <= k_settled; ++k) ASSERT_LE(c.at(k)->Ja, c.at(k - 1)->Ja + 1e-12) << k;
  EXPECT_GT(c.at(k_change + 10)->Ja, 0.5) << "the change is a step, not smoothed over smoothing_time = 0.2 s";
  EXPECT_NEAR(c.at(k_settled)->Ja, 0.2, 0.01);
  EXPECT_NEAR(c.at(k_end)->Ja, 0.2, 1e-3);
  EXPECT_DOUBLE_EQ(c.at(k_end)->Da, 0.44);
  EXPECT_DOUBLE_EQ(c.at(k_end)->Ka, 1.0);

  // The new dynamics act: the inertia identified from the admittance's own trajectory.
  const double Ja_before = identifyJa(c, 1200, k_change - 1, 0.44, 1.0);
  const double Ja_after = identifyJa(c, k_settled, k_end, 0.44, 1.0);
  EXPECT_NEAR(Ja_before, 1.0 - kJy, 0.05) << "identified before the change (the model's: felt 1.0 - plant.Jy)";
  EXPECT_NEAR(Ja_after, 0.2 - kJy, 0.01) << "identified after the change (the model's: felt 0.2 - plant.Jy)";

  // After the refused requests the impedance in force is still the accepted one.
  for (std::uint64_t k = k_refused; k <= k_refused + 500; ++k) {
    ASSERT_TRUE(std::isfinite(c.at(k)->Ja) && std::isfinite(c.at(k)->theta_ref)) << k;
    ASSERT_NEAR(c.at(k)->Ja, 0.2, 1e-3) << k;
    ASSERT_DOUBLE_EQ(c.at(k)->Da, 0.44) << k;
    ASSERT_DOUBLE_EQ(c.at(k)->Ka, 1.0) << k;
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("reconfigure_test")
