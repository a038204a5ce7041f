// Test 4: the safety monitor on injected faults (see monitor.test). Limits from config/yoke.yaml: peak 12 A for
// peak_tolerance_time 0.02 s (20 samples: the 21st consecutive sample above trips), continuous 5 A, I2t
// E[k] = max(0, E[k-1] + (i^2 - Ic^2) T) trips at E >= (Ipeak^2 - Ic^2) tau, state_timeout 0.02 s.
#include "suite_fixture.h"

#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "active_yoke/ControllerState.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {
constexpr std::uint64_t kEnd = 1600;

struct Yoke {
  Yoke(ros::NodeHandle& nh, const std::string& ns)
      : ns(ns), hw(nh, "/" + ns + "/hw/state"), safety(nh, "/" + ns + "/safety/state"),
        ctl(nh, "/" + ns + "/controller/state") {}
  bool connected() const { return hw.connected() && safety.connected() && ctl.connected(); }
  SafetyState::ConstPtr firstTrip() const {
    for (const auto& s : safety.snapshot())
      if (s->tripped) return s;
    return nullptr;
  }
  std::string ns;
  Recorder<YokeState> hw;
  Recorder<SafetyState> safety;
  Recorder<ControllerState> ctl;
};

bool callTrigger(const std::string& name, std::string& message) {
  std_srvs::Trigger srv;
  if (!ros::service::waitForService(name, ros::Duration(10.0)) || !ros::service::call(name, srv)) {
    ADD_FAILURE() << "cannot call " << name;
    return false;
  }
  message = srv.response.message;
  return srv.response.success;
}
bool callEnable(const std::string& name, bool on, std::string& message) {
  std_srvs::SetBool srv;
  srv.request.data = on;
  if (!ros::service::waitForService(name, ros::Duration(10.0)) || !ros::service::call(name, srv)) {
    ADD_FAILURE() << "cannot call " << name;
    return false;
  }
  message = srv.response.message;
  return srv.response.success;
}
}  // namespace

class Monitor : public ::testing::Test {
 protected:
  static void SetUpTestCase() {
    nh_ = new ros::NodeHandle;
    for (const char* ns : {"spike", "spike_hold", "i2t", "peak_ok", "stale", "theta_m", "nan_burst", "held", "stuck"}) yokes_[ns] = new Yoke(*nh_, ns);
    gate_ = new LockstepGate(*nh_, [] {
      for (const auto& y : yokes_) if (!y.second->connected()) return false;
      return true;
    });
    ran_ = true;
    for (const auto& y : yokes_) ran_ = ran_ && waitCycle(y.second->hw, kEnd, simBudget(2.0));
  }
  void SetUp() override { ASSERT_TRUE(ran_) << "the simulation did not reach cycle " << kEnd; }
  static Yoke& y(const std::string& ns) { return *yokes_.at(ns); }
  static ros::NodeHandle* nh_;
  static std::map<std::string, Yoke*> yokes_;
  static LockstepGate* gate_;
  static bool ran_;
};
ros::NodeHandle* Monitor::nh_ = nullptr;
std::map<std::string, Yoke*> Monitor::yokes_;
LockstepGate* Monitor::gate_ = nullptr;
bool Monitor::ran_ = false;

TEST_F(Monitor, CurrentSpikeTripsWithinToleranceAndZeroesTorque) {
  auto trip = y("spike").firstTrip();
  ASSERT_TRUE(trip) << "no trip on a 20 A spike";
  EXPECT_EQ(trip->reason, SafetyState::REASON_PEAK_CURRENT) << trip->detail;
  // Spike from cycle 1000: 20 tolerated samples (1000..1019), the 21st trips.
  EXPECT_GE(trip->cycle, 1020u);
  EXPECT_LE(trip->cycle, 1021u) << "trip later than peak_tolerance_time";

  const auto hw = byCycle(y("spike").hw.snapshot());
  for (std::uint64_t k = 900; k < 1000; ++k)
    ASSERT_GT(std::fabs(hw.at(k)->torque_applied), 0.5) << "the push should need motor torque (cycle " << k << ")";
  // The hardware sees the latched trip at most a cycle later (two in lockstep: it arrives with the command).
  for (std::uint64_t k = trip->cycle + 2; k <= 1300; ++k) {
    ASSERT_EQ(hw.at(k)->torque_applied, 0.0) << "torque after the trip, cycle " << k;
    ASSERT_EQ(hw.at(k)->drive_state, YokeState::DRIVE_DISABLED) << k;
    ASSERT_TRUE(hw.at(k)->fault_bits & YokeState::FAULT_SAFETY_TRIP) << k;
  }

  // The spike ended at 1.1 s: reset re-arms, the drive can be enabled again and the controller restarts.
  std::string msg;
  EXPECT_TRUE(callTrigger("/spike/safety/reset", msg)) << msg;
  EXPECT_TRUE(callEnable("/spike/hw/enable", true, msg)) << msg;
  const std::uint64_t k0 = y("spike").hw.last()->cycle;
  ASSERT_TRUE(waitCycle(y("spike").hw, k0 + 300, simBudget(0.3)));
  const auto after = y("spike").hw.last();
  EXPECT_EQ(after->drive_state, YokeState::DRIVE_ENABLED)
      << "fault_bits " << after->fault_bits << ", C_mes " << after->torque_measured << ", theta_y " << after->theta_y
      << " at cycle " << after->cycle << ", enabled at " << k0;
  EXPECT_FALSE(after->fault_bits & YokeState::FAULT_SAFETY_TRIP);
  EXPECT_TRUE(y("spike").ctl.last()->enabled);
  EXPECT_FALSE(y("spike").safety.last()->tripped);
}

TEST_F(Monitor, ResetRefusedWhileTheCauseIsPresent) {
  auto trip = y("spike_hold").firstTrip();
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip->reason, SafetyState::REASON_PEAK_CURRENT);
  std::string msg;
  EXPECT_FALSE(callTrigger("/spike_hold/safety/reset", msg)) << "re-armed with the 20 A spike still present: " << msg;
  EXPECT_FALSE(callEnable("/spike_hold/hw/enable", true, msg)) << "enabled while tripped: " << msg;
  const std::uint64_t k0 = y("spike_hold").hw.last()->cycle;
  ASSERT_TRUE(waitCycle(y("spike_hold").hw, k0 + 100, simBudget(0.1)));
  EXPECT_TRUE(y("spike_hold").safety.last()->tripped);
  EXPECT_EQ(y("spike_hold").hw.last()->drive_state, YokeState::DRIVE_DISABLED);
}

TEST_F(Monitor, SustainedOverCurrentTripsByI2tAtTheThermalTime) {
  auto trip = y("i2t").firstTrip();
  ASSERT_TRUE(trip) << "no trip on a sustained 11 A (continuous limit 5 A)";
  EXPECT_EQ(trip->reason, SafetyState::REASON_I2T) << trip->detail;
  // Closed form with the currents actually reported (the fault adds 11 A to the real, ~0 A, current).
  const auto hw = byCycle(y("i2t").hw.snapshot());
  const double Ic = 5.0, Ip = 12.0, tau = 0.25, T = 1e-3;
  double E = 0.0;
  std::uint64_t k_pred = 0;
  for (std::uint64_t k = 1; k <= kEnd && !k_pred; ++k) {
    const double i = hw.at(k)->motor_current;
    E = std::max(0.0, E + (i * i - Ic * Ic) * T);
    if (E >= (Ip * Ip - Ic * Ic) * tau) k_pred = k;
  }
  ASSERT_GT(k_pred, 0u);
  EXPECT_NEAR(static_cast<double>(trip->cycle), static_cast<double>(k_pred), 2.0);
  EXPECT_NEAR(static_cast<double>(k_pred), 800.0 + 310.0, 3.0);  // 29.75 A^2.s / (96 A^2 * 1 ms)
}

TEST_F(Monitor, ShortPeakBelowToleranceDoesNotTrip) {
  const auto hw = byCycle(y("peak_ok").hw.snapshot());
  int above = 0;
  for (std::uint64_t k = 790; k <= 820; ++k) above += std::fabs(hw.at(k)->motor_current) > 12.0;
  EXPECT_EQ(above, 10) << "the 15 A, 10-cycle spike was not injected as configured";
  EXPECT_FALSE(y("peak_ok").firstTrip()) << y("peak_ok").firstTrip()->detail;
  for (std::uint64_t k = 1; k <= kEnd; ++k) ASSERT_FALSE(hw.at(k)->fault_bits & YokeState::FAULT_SAFETY_TRIP) << k;
}

TEST_F(Monitor, StaleStateTrips) {
  auto trip = y("stale").firstTrip();
  ASSERT_TRUE(trip) << "no trip while hw/state was not published for 35 cycles (state_timeout 20)";
  EXPECT_EQ(trip->reason, SafetyState::REASON_STALE_STATE) << trip->detail;
  const double t = trip->header.stamp.toSec();
  // The last state published is cycle 799 (t = 0.799 s): stale from then on. The monitor's stale timer runs
  // every state_timeout / 4 with a phase set by when the node started, so the trip comes within one timer
  // period (5 ms) after 0.799 + 0.02 s.
  EXPECT_GE(t, 0.799 + 0.02 - 1e-9) << "stale trip before state_timeout";
  EXPECT_LE(t, 0.799 + 0.02 + 0.005 + 0.002) << "stale trip later than state_timeout + one timer period";
  const auto hw = byCycle(y("stale").hw.snapshot());
  for (std::uint64_t k = 800; k < 835; ++k) EXPECT_FALSE(hw.count(k)) << "published during the stale window: " << k;
  for (std::uint64_t k = 840; k <= kEnd; ++k) {
    ASSERT_EQ(hw.at(k)->drive_state, YokeState::DRIVE_DISABLED) << k;
    ASSERT_EQ(hw.at(k)->torque_applied, 0.0) << k;
  }
}

namespace {
// A limit of the configuration in force, as yoke.launch put it on the parameter server.
double configValue(const std::string& ns, const std::string& key) {
  double v = 0.0;
  if (!ros::param::get("/" + ns + "/yoke_config/" + key, v)) ADD_FAILURE() << "no /" << ns << "/yoke_config/" << key;
  return v;
}
}  // namespace

TEST_F(Monitor, ThetaMDropoutTripsAfterTheSensorFaultTime) {
  const double T = 1.0 / configValue("theta_m", "rate_hz");
  const auto n_fault = static_cast<std::uint64_t>(std::llround(configValue("theta_m", "safety/sensor_fault_time") / T));
  auto trip = y("theta_m").firstTrip();
  ASSERT_TRUE(trip) << "no trip while theta_m read NaN for 0.5 s";
  EXPECT_EQ(trip->reason, SafetyState::REASON_SENSOR_FAULT) << trip->detail;
  // The dropout starts at sample 1000; the fault has lasted sensor_fault_time at sample 1000 + n_fault.
  EXPECT_GE(trip->cycle, 1000 + n_fault) << "tripped before sensor_fault_time";
  EXPECT_LE(trip->cycle, 1000 + n_fault + 1) << "tripped later than sensor_fault_time";
  const auto hw = byCycle(y("theta_m").hw.snapshot());
  for (std::uint64_t k = 1000; k < 1000 + n_fault; ++k)
    ASSERT_TRUE(std::isnan(hw.at(k)->theta_m) && (hw.at(k)->fault_bits & YokeState::FAULT_SENSOR)) << k;
  EXPECT_TRUE(std::isfinite(hw.at(1000)->theta_y)) << "only theta_m should drop out";
  for (std::uint64_t k = trip->cycle + 2; k <= kEnd; ++k) {
    ASSERT_EQ(hw.at(k)->torque_applied, 0.0) << k;
    ASSERT_NE(hw.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
  }
  // The dropout ended at 1.5 s: the trip can be reset (a sensor fault still present would refuse it).
  std::string msg;
  EXPECT_TRUE(callTrigger("/theta_m/safety/reset", msg)) << msg;
}

// Issue 18 item 4: a stuck potentiometer (finite, in range, not flagged) is caught by the plausibility check
// of theta_y against theta_m and C_mes, while the push moves the motor. Seen failing before the check existed
// (no trip at all: the yoke ran on a frozen theta_y).
TEST_F(Monitor, AStuckThetaYTripsThePlausibilityCheck) {
  auto trip = y("stuck").firstTrip();
  ASSERT_TRUE(trip) << "no trip with theta_y stuck from 0.9 s";
  EXPECT_EQ(trip->reason, SafetyState::REASON_SENSOR_FAULT) << trip->detail;
  EXPECT_NE(trip->detail.find("implausible sensors"), std::string::npos) << trip->detail;
  const auto hw = byCycle(y("stuck").hw.snapshot());
  for (std::uint64_t k = 901; k <= trip->cycle; ++k) ASSERT_EQ(hw.at(k)->theta_y, hw.at(900)->theta_y) << k;
  EXPECT_EQ(hw.at(900)->fault_bits & YokeState::FAULT_SENSOR, 0u);
  // The push moves the motor some mrad within tens of cycles; then `time` (20 cycles).
  EXPECT_GT(trip->cycle, 900u + 20u);
  EXPECT_LT(trip->cycle, 900u + 150u);
  for (std::uint64_t k = trip->cycle + 2; k <= kEnd; ++k) {
    ASSERT_EQ(hw.at(k)->torque_applied, 0.0) << k;
    ASSERT_NE(hw.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
  }
  // Still stuck: the reset is refused naming the check.
  std::string msg;
  EXPECT_FALSE(callTrigger("/stuck/safety/reset", msg)) << msg;
  EXPECT_NE(msg.find("sensor_fault"), std::string::npos) << msg;
}

TEST_F(Monitor, NanBurstShorterThanTheSensorFaultTimeResumesWithoutAKick) {
  EXPECT_FALSE(y("nan_burst").firstTrip()) << y("nan_burst").firstTrip()->detail;
  const auto hw = byCycle(y("nan_burst").hw.snapshot());
  // The spike yoke runs the same configuration and pilot without the burst (its own fault starts at 1.0 s).
  const auto ref = byCycle(y("spike").hw.snapshot());
  for (std::uint64_t k = 800; k < 805; ++k) ASSERT_TRUE(std::isnan(hw.at(k)->theta_m)) << "burst not injected " << k;
  ASSERT_GT(std::fabs(ref.at(799)->torque_applied), 0.5) << "no torque to kick from: the test would prove nothing";
  // After the burst the law re-seeds its inner controller and ramps its output back in over as many cycles as the
  // gap lasted (n = 5). Bounds from the torque the push needed, tau0: a rise per cycle of at most 2 tau0 / n (the
  // ramp and the servo's catching up), and never more than tau0 / 2 above the run without the burst (the servo
  // makes up for n cycles without torque). A PD that took the whole gap's theta_m change as one sample would
  // command the 20 N.m limit; a 50 ms ramp after a 5 ms gap overshot the unfaulted run by 0.97 N.m.
  const double tau0 = std::fabs(ref.at(799)->torque_applied);
  const double n = 5.0;
  double excess = -1e9, step = 0.0;
  for (std::uint64_t k = 805; k < 1000; ++k) {
    excess = std::max(excess, std::fabs(hw.at(k)->torque_applied) - std::fabs(ref.at(k)->torque_applied));
    step = std::max(step, std::fabs(hw.at(k)->torque_applied) - std::fabs(hw.at(k - 1)->torque_applied));
    ASSERT_EQ(hw.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
  }
  EXPECT_LE(excess, 0.5 * tau0) << "torque above the run without the burst (tau0 = " << tau0 << " N.m)";
  EXPECT_LE(step, 2.0 * tau0 / n) << "a torque step after the burst (tau0 = " << tau0 << " N.m)";
  std::printf("[ nan burst ] tau0 %.3f N.m, largest excess over the unfaulted run %.3f N.m, largest rise %.3f N.m/cycle\n",
              tau0, excess, step);
  // And it does come back: the law is not left holding zero.
  EXPECT_NEAR(hw.at(999)->torque_applied, ref.at(999)->torque_applied, 0.1);
}

TEST_F(Monitor, EnableRefusedWhileTheYokeIsHeld) {
  // Never enabled; the pilot pushes the limp yoke from 1.65 s: C_mes is about Jm / (Jm + Jy) x 2 N.m.
  ASSERT_TRUE(waitCycle(y("held").hw, 1700, simBudget(0.2)));
  const double held_max = configValue("held", "enable_torque_max");
  ASSERT_GT(std::fabs(y("held").hw.last()->torque_measured), held_max) << "the pilot should hold the yoke now";
  ASSERT_FALSE(y("held").firstTrip()) << y("held").firstTrip()->detail;
  std::string msg;
  EXPECT_FALSE(callEnable("/held/hw/enable", true, msg)) << "enabled with the yoke held: " << msg;
  EXPECT_NE(msg.find("enable_torque_max"), std::string::npos) << msg;
  const std::uint64_t k0 = y("held").hw.last()->cycle;
  ASSERT_TRUE(waitCycle(y("held").hw, k0 + 50, simBudget(0.1)));
  const auto hw = byCycle(y("held").hw.snapshot());
  for (std::uint64_t k = 1; k <= k0 + 50; ++k) {
    if (!hw.count(k)) continue;
    ASSERT_NE(hw.at(k)->drive_state, YokeState::DRIVE_ENABLED) << k;
    ASSERT_EQ(hw.at(k)->torque_applied, 0.0) << k;
  }
}

TEST_F(Monitor, TripLatencyInCyclesForEachLimit) {
  // Bound per limit, in cycles from the sample that violated it to the one whose torque is zero because of it.
  // Lockstep: the monitor judges state k before the hardware leaves cycle k, so the trip acts in k + 1, or k + 2
  // when the verdict comes with the command. The stale trip has no violating sample: it counts from the last
  // state seen, so its bound adds state_timeout and the stale timer's period (state_timeout / 4).
  const double rate = configValue("stale", "rate_hz");
  const auto stale_bound = static_cast<std::int64_t>(
      std::llround(configValue("stale", "safety/state_timeout") * rate * 1.25)) + 2;
  const std::map<std::string, std::int64_t> bound{
      {"spike", 2}, {"spike_hold", 2}, {"i2t", 2}, {"theta_m", 2}, {"stale", stale_bound}, {"held", 2}};
  // The held yoke, never enabled, runs away under the push from 1.65 s and trips its position limit near 2.1 s.
  ASSERT_TRUE(waitUntil([&] {
    for (const auto& s : y("held").safety.snapshot())
      if (s->tripped && s->latency_cycles >= 0) return true;
    return false;
  }, simBudget(1.0))) << "the held yoke never reached its position limit (or no latency came)";
  EXPECT_EQ(y("held").firstTrip()->reason, SafetyState::REASON_POSITION_LIMIT) << y("held").firstTrip()->detail;
  for (const auto& [ns, max_cycles] : bound) {
    SafetyState::ConstPtr reported;
    for (const auto& s : y(ns).safety.snapshot())
      if (s->tripped && s->latency_cycles >= 0 && !reported) reported = s;
    ASSERT_TRUE(reported) << ns << ": no safety/state with the trip's latency";
    EXPECT_GE(reported->latency_cycles, 1) << ns;
    EXPECT_LE(reported->latency_cycles, max_cycles) << ns << ": " << reported->detail;
    EXPECT_NEAR(reported->latency, reported->latency_cycles / rate, 1e-9) << ns;
    std::printf("[ trip latency ] %-10s %s: %lld cycles (bound %lld)\n", ns.c_str(), reported->detail.c_str(),
                static_cast<long long>(reported->latency_cycles), static_cast<long long>(max_cycles));
    // The reported latency is what hw/state shows: the first cycle with the trip applied and zero torque.
    const auto hw = byCycle(y(ns).hw.snapshot());
    const std::uint64_t applied = reported->cycle + static_cast<std::uint64_t>(reported->latency_cycles);
    if (!hw.count(applied)) {  // the stale yoke's trip falls inside the window its states were not published
      EXPECT_EQ(ns, "stale") << applied;
      continue;
    }
    EXPECT_TRUE(hw.at(applied)->fault_bits & YokeState::FAULT_SAFETY_TRIP) << ns;
    EXPECT_EQ(hw.at(applied)->trip_latency_cycles, reported->latency_cycles) << ns;
    if (hw.count(applied - 1)) {
      EXPECT_FALSE(hw.at(applied - 1)->fault_bits & YokeState::FAULT_SAFETY_TRIP) << ns;
    }
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("monitor_test")
