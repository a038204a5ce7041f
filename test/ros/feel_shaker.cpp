// Issue 20: with a stick shaker running, the oscillation detector is not fooled by it (no trip under the relaxed
// grip, where the shaker is all that vibrates) and still catches the Fig. 7 instability after the clench, before
// the current limit: the witness yoke, identical but with a detector unable to trip, shows when the current limit
// would have tripped. Limits are read from /<yoke>/yoke_config.
#include "feel_timeline.h"

#include <cstdio>

#include "active_yoke/FeelFlightState.h"
#include "active_yoke/SafetyState.h"
#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

template <class T>
T configValue(const std::string& ns, const std::string& key) {
  T v{};
  if (!ros::param::get("/" + ns + "/yoke_config/" + key, v)) ADD_FAILURE() << "no /" << ns << "/yoke_config/" << key;
  return v;
}

struct Yoke {
  Yoke(ros::NodeHandle& nh, const std::string& ns)
      : hw(nh, "/" + ns + "/hw/state"), safety(nh, "/" + ns + "/safety/state"), feel(nh, "/" + ns + "/controller/feel_state"),
        flight(nh.advertise<FeelFlightState>("/" + ns + "/feel/flight_state", 16)) {}
  Recorder<YokeState> hw;
  Recorder<SafetyState> safety;
  Recorder<FeelState> feel;
  ros::Publisher flight;
  SafetyState::ConstPtr firstTrip() const {
    for (const auto& s : safety.snapshot())
      if (s->tripped) return s;
    return nullptr;
  }
  bool ready() const { return hw.connected() && safety.connected() && feel.connected() && flight.getNumSubscribers() > 0; }
};

// The first cycle at which |i| has stayed above `peak` [A] for more than `tolerance` cycles, 0 if never.
std::uint64_t overLimitCycle(const std::map<std::uint64_t, YokeState::ConstPtr>& s, double peak, std::uint64_t tolerance,
                             std::uint64_t until) {
  std::uint64_t run = 0;
  for (const auto& kv : s) {
    if (kv.first > until) break;
    run = std::fabs(kv.second->motor_current) > peak ? run + 1 : 0;
    if (run > tolerance) return kv.first;
  }
  return 0;
}

}  // namespace

TEST(FeelShaker, DetectorIgnoresTheShakerAndStillTripsBeforeTheCurrentLimit) {
  ros::NodeHandle nh;
  Yoke pilot(nh, "pilot"), witness(nh, "witness");
  SimTimeline timeline(nh, 20, [&](long t, const ros::Time& stamp) {
    if (t < 300) return;
    FeelFlightState f;
    f.header.stamp = stamp;
    f.dynamic_pressure = 2000.0;
    f.stall_warning = true;
    f.on_ground = false;
    pilot.flight.publish(f);
    witness.flight.publish(f);
  });
  LockstepGate gate(nh, [&] { return pilot.ready() && witness.ready(); });
  ASSERT_GE(configValue<double>("witness", "safety/oscillation/rms_threshold"), 1e6);
  const double rate = configValue<double>("pilot", "rate_hz");
  const double peak = configValue<double>("pilot", "safety/peak_current");
  const auto tolerance =
      static_cast<std::uint64_t>(std::llround(configValue<double>("pilot", "safety/peak_tolerance_time") * rate));
  const std::uint64_t k_clench = std::llround(2.0 * rate), k_limit = std::llround(6.0 * rate);
  ASSERT_TRUE(waitUntil([&] {
    const auto done = [&](const Yoke& y) { return y.firstTrip() || (y.hw.last() && y.hw.last()->cycle >= k_limit); };
    return done(pilot) && done(witness);
  }, kStartTimeout + simBudget(6.0))) << "the simulation stalled";

  // The shaker ran before the clench, on both yokes.
  for (Yoke* y : {&pilot, &witness}) {
    const auto m = stateAt(y->feel.snapshot(), 1.9);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->profile, "rostest_fig7_shaker");
    EXPECT_DOUBLE_EQ(m->shaker_level, 1.0);
    EXPECT_FALSE(m->flight_stale);
  }
  // And it acted on the loop: the sampled cue torque reaches the 1 N.m amplitude (50 Hz samples of 14 Hz).
  double cue_max = 0.0;
  for (const auto& m : pilot.feel.snapshot()) {
    const double t = m->header.stamp.toSec();
    if (t > 1.0 && t < 1.9) cue_max = std::max(cue_max, std::abs(m->cue_torque));
  }
  EXPECT_GT(cue_max, 0.8);
  EXPECT_LE(cue_max, 1.0 + 1e-9);

  const auto trip = pilot.firstTrip();
  const auto witness_trip = witness.firstTrip();
  ASSERT_TRUE(witness_trip) << "the witness never tripped";
  ASSERT_TRUE(trip) << "no trip within 4 s after the clench with the shaker on: the instability went unnoticed";
  EXPECT_EQ(trip->reason, SafetyState::REASON_INSTABILITY) << "reason " << int(trip->reason) << ": " << trip->detail;
  EXPECT_GE(trip->cycle, k_clench) << "tripped under the relaxed grip: the shaker was taken for an instability: "
                                   << trip->detail;
  EXPECT_TRUE(witness_trip->reason == SafetyState::REASON_PEAK_CURRENT || witness_trip->reason == SafetyState::REASON_I2T)
      << "witness reason " << int(witness_trip->reason) << ": " << witness_trip->detail;
  EXPECT_LT(trip->cycle, witness_trip->cycle) << "the current limit tripped first";
  ASSERT_TRUE(waitCycle(pilot.hw, trip->cycle, simBudget(0.1)));
  EXPECT_EQ(overLimitCycle(byCycle(pilot.hw.snapshot()), peak, tolerance, trip->cycle), 0u)
      << "the current exceeded its peak limit too long before the detector tripped";
  std::printf("[feel_shaker] clench at %.3f s; the detector trips at %.3f s (%s); the witness's current limit at "
              "%.3f s (%s): lead %.3f s\n",
              k_clench / rate, trip->cycle / rate, trip->detail.c_str(), witness_trip->cycle / rate,
              witness_trip->detail.c_str(), (double(witness_trip->cycle) - double(trip->cycle)) / rate);
}

ACTIVE_YOKE_ROSTEST_MAIN("feel_shaker_test")
