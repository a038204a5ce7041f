// Coupling safety (issue 9) in lockstep, two pairs (coupling_safety.test):
//  live (spring): a large live Kc change 2 -> 30 N.m/rad with the yokes apart (the 20 -> 200 is
//    refused at Ja 0.2: the largest safe Kc there is about 33) gives no torque step (the per-cycle
//    change of the coupling torque stays below a bound far under the step the change would be unfiltered); a Kc
//    the coupled pair is unstable with is refused, the reply keeps the old Kc and the refusal names the largest
//    safe Kc, which is then accepted; a second publisher of pilot/coupling/torque is ignored by the controller
//    and counted in its diagnostics.
//  trip (rigid): the copilot's monitor trips; the coupling falls to independent with the alert "copilot yoke
//    tripped", and the pilot's coupling torque fades out over release_time instead of stepping to 0.
#include "suite_fixture.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/client.h>
#include <rosgraph_msgs/Log.h>

#include <cstdlib>
#include <string>

#include "active_yoke/ControllerState.h"
#include "active_yoke/ControllerReconfigureConfig.h"
#include "active_yoke/CouplingConfig.h"
#include "active_yoke/CouplingState.h"
#include "active_yoke/CouplingTorque.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {
constexpr std::uint64_t kEnd = 4000;  // last cycle looked at
constexpr double kOldKc = 2.0, kNewKc = 30.0, kUnsafeKc = 200.0;  // [N.m/rad]
constexpr double kFakeTorque = 7.77;  // [N.m] what the second publisher sends: never a real coupling torque here
constexpr double kStepBound = 0.5;    // [N.m] largest accepted per-cycle change of the coupling torque
constexpr std::uint64_t kReleaseCycles = 100;  // the coupling node's release_time 0.1 s at 1 kHz
const char kLargestText[] = "the largest safe Kc is ";

double largestNamed(const Recorder<rosgraph_msgs::Log>& log, std::string* text) {
  for (const auto& m : log.snapshot()) {
    const auto at = m->msg.find(kLargestText);
    if (m->level < rosgraph_msgs::Log::ERROR || at == std::string::npos) continue;
    if (text) *text = m->msg;
    return std::strtod(m->msg.c_str() + at + sizeof(kLargestText) - 1, nullptr);
  }
  return -1.0;
}

CouplingConfig request(double Kc) {
  CouplingConfig c = CouplingConfig::__getDefault__();
  c.mode = CouplingState::MODE_SPRING;
  c.Kc = Kc;
  c.Dc = 1.0;
  return c;
}

// The value of `key` in the newest diagnostics status whose name contains `name`, or "" when none.
std::string diagnosticValue(const Recorder<diagnostic_msgs::DiagnosticArray>& diag, const std::string& name,
                            const std::string& key) {
  std::string value;
  for (const auto& a : diag.snapshot())
    for (const auto& s : a->status)
      if (s.name.find(name) != std::string::npos)
        for (const auto& kv : s.values)
          if (kv.key == key) value = kv.value;
  return value;
}
}  // namespace

class CouplingSafety : public ::testing::Test {
 protected:
  static void SetUpTestCase() {
    nh_ = new ros::NodeHandle;
    live_pilot_ = new Recorder<YokeState>(*nh_, "/live/pilot/hw/state");
    live_copilot_ = new Recorder<YokeState>(*nh_, "/live/copilot/hw/state");
    live_torque_ = new Recorder<CouplingTorque>(*nh_, "/live/pilot/coupling/torque");
    live_ctl_ = new Recorder<ControllerState>(*nh_, "/live/pilot/controller/state");
    trip_torque_ = new Recorder<CouplingTorque>(*nh_, "/trip/pilot/coupling/torque");
    trip_state_ = new Recorder<CouplingState>(*nh_, "/trip/coupling/state");
    trip_safety_ = new Recorder<SafetyState>(*nh_, "/trip/copilot/safety/state");
    trip_copilot_ = new Recorder<YokeState>(*nh_, "/trip/copilot/hw/state");
    log_ = new Recorder<rosgraph_msgs::Log>(*nh_, "/rosout");
    live_state_ = new Recorder<CouplingState>(*nh_, "/live/coupling/state");
    diag_ = new Recorder<diagnostic_msgs::DiagnosticArray>(*nh_, "/diagnostics");
    // The second voice: for every torque of the coupling node, a fake one for the same cycle right after it, so
    // that without the publisher check it would overwrite the real one before the next state uses it.
    fake_ = new ros::Publisher(nh_->advertise<CouplingTorque>("/live/pilot/coupling/torque", 16));
    clock_ = new ros::Subscriber(nh_->subscribe<CouplingTorque>("/live/pilot/coupling/torque", 16,
        [](const CouplingTorque::ConstPtr& real) {
          if (real->torque == kFakeTorque) return;  // our own
          CouplingTorque t = *real;
          t.torque = kFakeTorque;
          fake_->publish(t);
        }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    gate_ = new LockstepGate(*nh_, [] {
      return live_pilot_->connected() && live_copilot_->connected() && live_torque_->connected() &&
             live_ctl_->connected() && trip_torque_->connected() && trip_state_->connected() &&
             trip_copilot_->connected() && log_->connected();
    });
  }
  static ros::NodeHandle* nh_;
  static Recorder<YokeState>*live_pilot_, *live_copilot_, *trip_copilot_;
  static Recorder<CouplingTorque>*live_torque_, *trip_torque_;
  static Recorder<ControllerState>* live_ctl_;
  static Recorder<CouplingState>* trip_state_;
  static Recorder<CouplingState>* live_state_;
  static Recorder<SafetyState>* trip_safety_;
  static Recorder<rosgraph_msgs::Log>* log_;
  static Recorder<diagnostic_msgs::DiagnosticArray>* diag_;
  static ros::Publisher* fake_;
  static ros::Subscriber* clock_;
  static LockstepGate* gate_;
};
ros::NodeHandle* CouplingSafety::nh_ = nullptr;
Recorder<YokeState>*CouplingSafety::live_pilot_ = nullptr, *CouplingSafety::live_copilot_ = nullptr,
                    *CouplingSafety::trip_copilot_ = nullptr;
Recorder<CouplingTorque>*CouplingSafety::live_torque_ = nullptr, *CouplingSafety::trip_torque_ = nullptr;
Recorder<ControllerState>* CouplingSafety::live_ctl_ = nullptr;
Recorder<CouplingState>* CouplingSafety::trip_state_ = nullptr;
Recorder<CouplingState>* CouplingSafety::live_state_ = nullptr;
Recorder<SafetyState>* CouplingSafety::trip_safety_ = nullptr;
Recorder<rosgraph_msgs::Log>* CouplingSafety::log_ = nullptr;
Recorder<diagnostic_msgs::DiagnosticArray>* CouplingSafety::diag_ = nullptr;
ros::Publisher* CouplingSafety::fake_ = nullptr;
ros::Subscriber* CouplingSafety::clock_ = nullptr;
LockstepGate* CouplingSafety::gate_ = nullptr;

// Only the coupling node's torque counts: theirs is the pilot's own real torque, and the real one never equals
// the fake value (so a cycle using 7.77 N.m is the fake one getting through).
static std::uint64_t g_kc_change_cycle = 0;

TEST_F(CouplingSafety, LargeLiveKcChangeGivesNoTorqueStepAndAnUnsafeKcIsRefusedWithTheLargestSafeValue) {
  dynamic_reconfigure::Client<CouplingConfig> client("/live/coupling");
  ASSERT_TRUE(ros::service::waitForService("/live/coupling/set_parameters", ros::Duration(kStartTimeout)));
  ASSERT_TRUE(waitCycle(*live_pilot_, 1500, simBudget(1.5)));

  // 2 -> 30 with the yokes apart: accepted.
  CouplingConfig reply;
  ASSERT_TRUE(client.setConfiguration(request(kNewKc)));
  ASSERT_TRUE(client.getCurrentConfiguration(reply, ros::Duration(5.0)));
  EXPECT_DOUBLE_EQ(reply.Kc, kNewKc) << "Kc = 30 N.m/rad refused; the test expects it safe for Ja 0.2";
  g_kc_change_cycle = live_pilot_->last()->cycle;
  ASSERT_TRUE(waitCycle(*live_pilot_, g_kc_change_cycle + 600, simBudget(0.6)));

  // Within the schema's bound but unstable for the pair: refused, naming the largest safe Kc.
  ASSERT_TRUE(client.setConfiguration(request(kUnsafeKc)));
  ASSERT_TRUE(client.getCurrentConfiguration(reply, ros::Duration(5.0)));
  std::string text;
  double largest = -1.0;
  if (reply.Kc == kUnsafeKc) {
    ADD_FAILURE() << "Kc = 200 N.m/rad accepted: the test needs a Kc the pair is unstable with";
  } else {
    EXPECT_DOUBLE_EQ(reply.Kc, kNewKc) << "the old Kc is not kept";
    ASSERT_TRUE(waitUntil([&] { return (largest = largestNamed(*log_, &text)) >= 0.0; }, 10.0))
        << "no refusal naming the largest safe Kc on /rosout";
    std::printf("refusal: %s\n", text.c_str());
    EXPECT_GT(largest, kNewKc) << text;
    EXPECT_LT(largest, kUnsafeKc) << text;
    // The value named is accepted.
    ASSERT_TRUE(client.setConfiguration(request(largest)));
    ASSERT_TRUE(client.getCurrentConfiguration(reply, ros::Duration(5.0)));
    EXPECT_NEAR(reply.Kc, largest, 1e-9 * largest) << "the named largest safe Kc is refused: " << text;
  }
}

TEST_F(CouplingSafety, NoTorqueStepAcrossTheLiveKcChange) {
  ASSERT_GT(g_kc_change_cycle, 0u);
  ASSERT_TRUE(waitCycle(*live_torque_, kEnd, simBudget(4.0)));
  const auto p = byCycle(live_pilot_->snapshot()), c = byCycle(live_copilot_->snapshot());
  // Only the coupling node's torques: the fake ones all read exactly kFakeTorque.
  std::map<std::uint64_t, double> tau;
  for (const auto& t : live_torque_->snapshot())
    if (t->torque != kFakeTorque) tau[t->cycle] = t->torque;
  double worst = 0.0, apart = 0.0;
  std::uint64_t worst_k = 0;
  for (std::uint64_t k = 1000; k < kEnd; ++k) {
    ASSERT_TRUE(tau.count(k) && tau.count(k + 1)) << "missing coupling torque at cycle " << k;
    const double step = std::fabs(tau[k + 1] - tau[k]);
    if (step > worst) {
      worst = step;
      worst_k = k;
    }
  }
  ASSERT_TRUE(p.count(g_kc_change_cycle) && c.count(g_kc_change_cycle));
  apart = std::fabs(c.at(g_kc_change_cycle)->theta_y - p.at(g_kc_change_cycle)->theta_y);
  const double unfiltered = (kNewKc - kOldKc) * apart;
  std::printf("yokes %.3f rad apart at the Kc change (cycle %llu): unfiltered step %.1f N.m; worst per-cycle change "
              "of the coupling torque %.3f N.m at cycle %llu\n",
              apart, static_cast<unsigned long long>(g_kc_change_cycle), unfiltered, worst,
              static_cast<unsigned long long>(worst_k));
  EXPECT_GT(unfiltered, 10.0 * kStepBound) << "the yokes were not apart: the test could not see a step";
  EXPECT_LT(worst, kStepBound) << "a coupling torque step at cycle " << worst_k;
}

TEST_F(CouplingSafety, ASecondCouplingTorquePublisherIsIgnoredAndCounted) {
  ASSERT_TRUE(waitCycle(*live_ctl_, kEnd, simBudget(4.0)));
  std::size_t looked = 0;
  for (const auto& s : live_ctl_->snapshot()) {
    ++looked;
    ASSERT_NE(s->external_torque, kFakeTorque) << "the fake coupling torque reached the admittance at cycle " << s->cycle;
  }
  EXPECT_GT(looked, 3000u);
  std::string refused;
  ASSERT_TRUE(waitUntil([&] {
    refused = diagnosticValue(*diag_, "live/pilot/controller",
                              "refused coupling torques (not the coupling node, non-finite)");
    return !refused.empty() && std::strtoull(refused.c_str(), nullptr, 10) > 1000;
  }, 15.0)) << "the controller's diagnostics do not count the fake publisher's torques (read '" << refused << "')";
}

TEST_F(CouplingSafety, ATrippedCopilotInRigidDropsThePilotToIndependentWithAFade) {
  ASSERT_TRUE(waitCycle(*trip_torque_, kEnd, simBudget(4.0)));
  // The cycle from which the copilot's hw/state reports the trip.
  std::uint64_t k_trip = 0;
  for (const auto& s : trip_copilot_->snapshot())
    if ((s->fault_bits & YokeState::FAULT_SAFETY_TRIP) && (k_trip == 0 || s->cycle < k_trip)) k_trip = s->cycle;
  ASSERT_GT(k_trip, 2000u) << "the copilot did not trip (or tripped before its fault)";
  ASSERT_LT(k_trip, 2100u);
  std::map<std::uint64_t, double> tau;
  for (const auto& t : trip_torque_->snapshot()) tau[t->cycle] = t->torque;
  ASSERT_TRUE(tau.count(k_trip - 1));
  const double before = tau[k_trip - 1];
  std::printf("copilot tripped from cycle %llu; pilot coupling torque before %.3f N.m\n",
              static_cast<unsigned long long>(k_trip), before);
  ASSERT_GT(std::fabs(before), 0.5) << "rigid coupling carried too little torque to see a fade";
  double previous = before;
  for (std::uint64_t k = k_trip; k < k_trip + kReleaseCycles + 20; ++k) {
    ASSERT_TRUE(tau.count(k)) << k;
    EXPECT_LE(std::fabs(tau[k] - previous), 1.1 * std::fabs(before) / kReleaseCycles + 1e-9)
        << "a step of the pilot's coupling torque at cycle " << k;
    previous = tau[k];
  }
  EXPECT_GT(std::fabs(tau[k_trip + kReleaseCycles / 2]), 0.3 * std::fabs(before)) << "dropped, not faded";
  EXPECT_EQ(tau[k_trip + kReleaseCycles + 5], 0.0) << "not faded out after release_time";
  bool alert = false;
  for (const auto& s : trip_state_->snapshot()) {
    const double t = s->header.stamp.toSec();
    if (t >= (k_trip + 1) * 1e-3 && t <= (k_trip + 200) * 1e-3) {
      EXPECT_EQ(s->mode, CouplingState::MODE_INDEPENDENT) << "t = " << t;
      EXPECT_FALSE(s->link_healthy) << "t = " << t;
      alert = alert || s->alert == "link lost: copilot yoke tripped";
    }
  }
  EXPECT_TRUE(alert) << "no 'link lost: copilot yoke tripped' alert after the trip";
}

// Issue 18 (minor): the coupled-pair check follows the live impedance (core/robust/coupled_pair_guard.h). With Kc
// at the largest safe value for the start-up impedance, the copilot's controller accepts a live Da 2 -> 0.5
// N.m.s/rad (safe for the copilot alone), which lowers the pair's edge: the coupling node drops to independent
// with the alert naming the yoke and the impedance, the reconfigure server shows independent, and a new spring
// request at the old Kc is refused against the live impedance, naming a smaller largest safe Kc.
TEST_F(CouplingSafety, ALiveImpedanceThatMakesTheCouplingUnsafeDropsItToIndependentWithTheAlert) {
  dynamic_reconfigure::Client<CouplingConfig> coupling("/live/coupling");
  CouplingConfig reply;
  ASSERT_TRUE(coupling.setConfiguration(request(kUnsafeKc)));  // refused, naming the largest safe Kc
  double largest = -1.0;
  ASSERT_TRUE(waitUntil([&] { return (largest = largestNamed(*log_, nullptr)) > 0.0; }, 10.0));
  ASSERT_TRUE(coupling.setConfiguration(request(largest)));
  ASSERT_TRUE(coupling.getCurrentConfiguration(reply, ros::Duration(5.0)));
  ASSERT_EQ(reply.mode, CouplingState::MODE_SPRING);
  ASSERT_NEAR(reply.Kc, largest, 1e-9 * largest);
  const std::size_t log_seen = log_->snapshot().size();
  dynamic_reconfigure::Client<ControllerReconfigureConfig> copilot("/live/copilot/controller");
  ControllerReconfigureConfig imp;
  ASSERT_TRUE(copilot.getCurrentConfiguration(imp, ros::Duration(5.0)));
  imp.Da = 0.5;
  ASSERT_TRUE(copilot.setConfiguration(imp));
  ControllerReconfigureConfig imp_reply;
  ASSERT_TRUE(copilot.getCurrentConfiguration(imp_reply, ros::Duration(5.0)));
  ASSERT_DOUBLE_EQ(imp_reply.Da, 0.5) << "the copilot's controller refused Da 0.5: the test needs it accepted";
  const std::string alert = "the live impedance of the copilot yoke (Ja = 0.2 kg.m^2, Da = 0.5 N.m.s/rad, Ka = 10 "
                            "N.m/rad) makes spring coupling unsafe: ";
  std::string seen;
  ASSERT_TRUE(waitUntil([&] {
    for (const auto& s : live_state_->snapshot())
      if (s->mode == CouplingState::MODE_INDEPENDENT && s->alert.rfind(alert, 0) == 0) {
        seen = s->alert;
        return true;
      }
    return false;
  }, 20.0)) << "coupling/state never showed independent with the pair check's alert";
  std::printf("alert: %s\n", seen.c_str());
  EXPECT_NE(seen.find("coupling dropped to independent"), std::string::npos) << seen;
  // The server's update reaches the client's cache asynchronously.
  EXPECT_TRUE(waitUntil([&] {
    return coupling.getCurrentConfiguration(reply, ros::Duration(1.0)) && reply.mode == CouplingState::MODE_INDEPENDENT;
  }, 10.0)) << "the reconfigure server does not show the mode in force (mode " << reply.mode << ")";
  // A spring request at the old Kc: judged against the live impedance, refused with a smaller largest safe Kc.
  ASSERT_TRUE(coupling.setConfiguration(request(largest)));
  ASSERT_TRUE(coupling.getCurrentConfiguration(reply, ros::Duration(5.0)));
  EXPECT_EQ(reply.mode, CouplingState::MODE_INDEPENDENT) << "an unsafe spring request was accepted";
  double now_largest = -1.0;
  EXPECT_TRUE(waitUntil([&] {
    const auto all = log_->snapshot();
    for (std::size_t i = log_seen; i < all.size(); ++i) {
      const auto at = all[i]->msg.find(kLargestText);
      if (all[i]->level >= rosgraph_msgs::Log::ERROR && at != std::string::npos &&
          all[i]->msg.find("coupling refused") != std::string::npos) {
        now_largest = std::strtod(all[i]->msg.c_str() + at + sizeof(kLargestText) - 1, nullptr);
        return true;
      }
    }
    return false;
  }, 10.0)) << "no refusal of the spring request against the live impedance";
  EXPECT_GT(now_largest, 0.0);
  EXPECT_LT(now_largest, largest);
}

ACTIVE_YOKE_ROSTEST_MAIN("coupling_safety_test")
