// Test 3: pilot/copilot coupling in lockstep (three pairs in one launch, see coupling.test). Expected values are
// the static equilibria of the two admittances (Ka = 10 N.m/rad each) with the coupling law's torque added, and
// of the PD servo under it: holding a pilot's torque C costs the servo a tracking error C / Ks (Ks = the PD's
// proportional gain, read from config/controllers/pd.yaml), so theta_y = theta_ref + C / Ks on a pushed yoke and
// theta_y = theta_ref on a hands-off one (C_mes = 0 at rest):
//  rigid:    both inputs are C_p + C_c (+ sync spring)  -> theta_ref = C_p / Ka on both yokes; the sync spring
//            only pulls the two together, so |theta_p - theta_c| <= C_p / Ks and theta_c ~ C_p / Ka
//  spring:   Ka th_c = Kc (th_p - th_c)                  -> th_c / th_p = r = Kc / (Ka + Kc) = 2/3,
//            Ka (th_p - C_p / Ks) = C_p - Kc (1 - r) th_p -> th_p = C_p (1/Ka + 1/Ks) / (1 + Kc (1 - r) / Ka)
//  priority: master alone th_p = C_p (1/Ka + 1/Ks); follower Ka th_c = Kf (th_p - th_c) -> th_c = Kf/(Ka+Kf) th_p
#include "suite_fixture.h"

#include "active_yoke/CouplingState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/config/config.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {
constexpr double kKa = 10.0, kKc = 20.0, kFollow = 20.0, kPush = 1.0;
constexpr std::uint64_t kEnd = 3800;  // last cycle looked at

// The PD servo stiffness the controllers run with (coupling.test runs the default controller, pd.yaml).
double servoStiffness() {
  static const double ks =
      loadControllerConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/controllers/pd.yaml").pd.Kp;
  return ks;
}

struct Pair {
  Pair(ros::NodeHandle& nh, const std::string& ns)
      : pilot(nh, "/" + ns + "/pilot/hw/state"),
        copilot(nh, "/" + ns + "/copilot/hw/state"),
        state(nh, "/" + ns + "/coupling/state"),
        torque_pilot(nh, "/" + ns + "/pilot/coupling/torque"),
        torque_copilot(nh, "/" + ns + "/copilot/coupling/torque"),
        safety_copilot(nh, "/" + ns + "/copilot/safety/state") {}
  bool connected() const {
    return pilot.connected() && copilot.connected() && state.connected() && torque_pilot.connected() &&
           torque_copilot.connected();
  }
  Recorder<YokeState> pilot, copilot;
  Recorder<CouplingState> state;
  Recorder<CouplingTorque> torque_pilot, torque_copilot;
  Recorder<SafetyState> safety_copilot;
};

// Worst |f(pilot, copilot)| over cycles [k0, k1] of the pair's hw/state.
template <class F>
double worst(const Pair& p, std::uint64_t k0, std::uint64_t k1, F f) {
  const auto a = byCycle(p.pilot.snapshot()), b = byCycle(p.copilot.snapshot());
  double w = 0.0;
  for (std::uint64_t k = k0; k <= k1; ++k) {
    if (!a.count(k) || !b.count(k)) {
      ADD_FAILURE() << "missing hw/state cycle " << k;
      return 1e9;
    }
    w = std::max(w, std::fabs(f(*a.at(k), *b.at(k))));
  }
  return w;
}

double stamp(const CouplingState::ConstPtr& s) { return s->header.stamp.toSec(); }
}  // namespace

class Coupling : public ::testing::Test {
 protected:
  static void SetUpTestCase() {
    nh_ = new ros::NodeHandle;
    rigid_ = new Pair(*nh_, "rigid");
    spring_ = new Pair(*nh_, "spring");
    prio_ = new Pair(*nh_, "prio");
    gate_ = new LockstepGate(*nh_, [] { return rigid_->connected() && spring_->connected() && prio_->connected(); });
    ran_ = waitCycle(rigid_->pilot, kEnd, 330.0) && waitCycle(spring_->pilot, kEnd, 30.0) &&
           waitCycle(prio_->pilot, kEnd, 30.0) && waitCycle(rigid_->torque_pilot, kEnd, 30.0);
  }
  void SetUp() override { ASSERT_TRUE(ran_) << "the simulation did not reach cycle " << kEnd; }
  static ros::NodeHandle* nh_;
  static Pair *rigid_, *spring_, *prio_;
  static LockstepGate* gate_;
  static bool ran_;
};
ros::NodeHandle* Coupling::nh_ = nullptr;
Pair *Coupling::rigid_ = nullptr, *Coupling::spring_ = nullptr, *Coupling::prio_ = nullptr;
LockstepGate* Coupling::gate_ = nullptr;
bool Coupling::ran_ = false;

TEST_F(Coupling, RigidCopilotFollowsThePilot) {
  const double target = kPush / kKa, servo_error = kPush / servoStiffness();
  EXPECT_LT(worst(*rigid_, 2000, 2500, [](const YokeState& p, const YokeState& c) { return p.theta_y - c.theta_y; }),
            servo_error) << "|theta_p - theta_c| not small in rigid mode";
  EXPECT_LT(worst(*rigid_, 2000, 2500, [&](const YokeState&, const YokeState& c) { return c.theta_y - target; }),
            0.05 * target) << "the copilot does not follow to C_p / Ka";
  for (const auto& s : rigid_->state.snapshot())
    if (stamp(s) >= 2.0 && stamp(s) <= 2.5) {
      ASSERT_EQ(s->mode, CouplingState::MODE_RIGID);
      ASSERT_TRUE(s->link_healthy);
    }
}

TEST_F(Coupling, SpringStaticRatio) {
  const double ratio = kKc / (kKa + kKc);
  const double th_p = kPush * (1.0 / kKa + 1.0 / servoStiffness()) / (1.0 + kKc * (1.0 - ratio) / kKa);
  EXPECT_LT(worst(*spring_, 2000, 2500, [&](const YokeState& p, const YokeState&) { return p.theta_y - th_p; }),
            0.05 * th_p);
  EXPECT_LT(worst(*spring_, 2000, 2500, [&](const YokeState& p, const YokeState& c) {
              return c.theta_y / p.theta_y - ratio; }), 0.03 * ratio);
}

TEST_F(Coupling, DualInputFlag) {
  bool before = false, during = false;
  for (const auto& s : spring_->state.snapshot()) {
    if (stamp(s) >= 1.0 && stamp(s) < 2.99) before = before || s->dual_input;
    if (stamp(s) >= 3.15 && stamp(s) < 3.6 && s->dual_input) {
      during = true;
      EXPECT_GT(s->torque_pilot, 2.0);
      EXPECT_LT(s->torque_copilot, -2.0);
      EXPECT_FALSE(s->alert.empty());
    }
  }
  EXPECT_FALSE(before) << "dual input raised while only the pilot pushed";
  EXPECT_TRUE(during) << "no dual-input flag while pilot +3 N.m and copilot -3 N.m pushed against each other";
}

TEST_F(Coupling, PriorityPilotIsMaster) {
  const double th_p = kPush * (1.0 / kKa + 1.0 / servoStiffness()), th_c = kFollow / (kKa + kFollow) * th_p;
  EXPECT_LT(worst(*prio_, 2000, 2500, [&](const YokeState& p, const YokeState&) { return p.theta_y - th_p; }),
            0.05 * th_p);
  EXPECT_LT(worst(*prio_, 2000, 2500, [&](const YokeState&, const YokeState& c) { return c.theta_y - th_c; }),
            0.05 * th_c);
  for (const auto& t : prio_->torque_pilot.snapshot())
    if (t->cycle >= 1000 && t->cycle <= kEnd) {
      ASSERT_EQ(t->torque, 0.0) << "the master gets a coupling torque";
    }
  for (const auto& s : prio_->state.snapshot())
    if (stamp(s) >= 2.0 && stamp(s) <= 2.5) {
      ASSERT_EQ(s->mode, CouplingState::MODE_PRIORITY);
      ASSERT_EQ(s->priority, "pilot");
    }
}

TEST_F(Coupling, LinkLossFallsBackToIndependentWithAlert) {
  bool lost = false, recovered = false;
  for (const auto& s : rigid_->state.snapshot()) {
    const double t = stamp(s);
    if (t < 2.55 && t > 1.0) {
      EXPECT_TRUE(s->link_healthy) << "t = " << t;
    }
    if (t >= 2.6 && t < 2.612 && !s->link_healthy) {
      lost = true;
      EXPECT_EQ(s->mode, CouplingState::MODE_INDEPENDENT) << "t = " << t;
      EXPECT_EQ(s->requested_mode, CouplingState::MODE_RIGID);
      EXPECT_NE(s->alert.find("copilot"), std::string::npos) << "alert '" << s->alert << "'";
    }
    if (t >= 3.2 && s->link_healthy && s->mode == CouplingState::MODE_RIGID) recovered = true;
  }
  EXPECT_TRUE(lost) << "no link-loss state while the copilot's hw/state was stale (2.600-2.612 s)";
  EXPECT_TRUE(recovered) << "the rigid coupling did not come back after the link recovered";
  // While lost, the pilot's coupling torque fades out (release_time 0.1 s = 100 cycles), never a step.
  std::map<std::uint64_t, double> tau;
  for (const auto& t : rigid_->torque_pilot.snapshot()) tau[t->cycle] = t->torque;
  ASSERT_TRUE(tau.count(2599));
  const double before = tau[2599];
  // A hands-off copilot: the pilot's rigid torque is its sync spring, small but not 0.
  ASSERT_GT(std::fabs(before), 1e-3) << "the rigid link carried no torque to see the fade";
  for (std::uint64_t k = 2600; k < 2612; ++k) {
    ASSERT_TRUE(tau.count(k)) << k;
    EXPECT_LE(std::fabs(tau[k] - tau[k - 1]), 1.1 * std::fabs(before) / 100.0 + 1e-9) << "a step at cycle " << k;
    EXPECT_LE(std::fabs(tau[k]), std::fabs(before) + 1e-9) << "cycle " << k;
  }
  EXPECT_GT(std::fabs(tau[2611]), 0.5 * std::fabs(before)) << "dropped at once, not faded (release_time 0.1 s)";
  // The outage (12 cycles) is shorter than the monitor's state_timeout (20 cycles): no trip.
  for (const auto& s : rigid_->safety_copilot.snapshot()) EXPECT_FALSE(s->tripped) << s->detail;
}

ACTIVE_YOKE_ROSTEST_MAIN("coupling_test")
