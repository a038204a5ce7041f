// Test 3: pilot/copilot coupling in lockstep (three pairs in one launch, see coupling.test). Expected values are
// the static equilibria of the two admittances (Ka = 10 N.m/rad each) with the coupling law's torque added:
//  rigid:    both inputs are C_p + C_c (+ sync spring)     -> theta_p = theta_c = C_p / Ka = 0.1 rad
//  spring:   Ka th_c = Kc (th_p - th_c)                   -> th_c / th_p = Kc / (Ka + Kc) = 2/3,
//            Ka th_p = C_p - Kc (th_p - th_c)             -> th_p = C_p (Ka + Kc) / (Ka (Ka + 2 Kc)) = 0.06 rad
//  priority: master alone th_p = C_p / Ka = 0.1 rad; follower Ka th_c = Kf (th_p - th_c) -> th_c = 2/3 th_p
#include "suite_fixture.h"

#include "active_yoke/CouplingState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {
constexpr double kKa = 10.0, kKc = 20.0, kFollow = 20.0, kPush = 1.0;
constexpr std::uint64_t kEnd = 3800;  // last cycle looked at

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
  const double target = kPush / kKa;
  EXPECT_LT(worst(*rigid_, 2000, 2500, [](const YokeState& p, const YokeState& c) { return p.theta_y - c.theta_y; }),
            0.05 * target) << "|theta_p - theta_c| not small in rigid mode";
  EXPECT_LT(worst(*rigid_, 2000, 2500, [&](const YokeState&, const YokeState& c) { return c.theta_y - target; }),
            0.05 * target) << "the copilot does not follow to C_p / Ka";
  for (const auto& s : rigid_->state.snapshot())
    if (stamp(s) >= 2.0 && stamp(s) <= 2.5) {
      ASSERT_EQ(s->mode, CouplingState::MODE_RIGID);
      ASSERT_TRUE(s->link_healthy);
    }
}

TEST_F(Coupling, SpringStaticRatio) {
  const double th_p = kPush * (kKa + kKc) / (kKa * (kKa + 2 * kKc)), ratio = kKc / (kKa + kKc);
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
  const double th_p = kPush / kKa, th_c = kFollow / (kKa + kFollow) * th_p;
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
  // While lost, the pilot gets no coupling torque (independent).
  for (const auto& t : rigid_->torque_pilot.snapshot())
    if (t->cycle >= 2600 && t->cycle < 2612) {
      EXPECT_EQ(t->torque, 0.0) << "cycle " << t->cycle;
    }
  // The outage (12 cycles) is shorter than the monitor's state_timeout (20 cycles): no trip.
  for (const auto& s : rigid_->safety_copilot.snapshot()) EXPECT_FALSE(s->tripped) << s->detail;
}

ACTIVE_YOKE_ROSTEST_MAIN("coupling_test")
