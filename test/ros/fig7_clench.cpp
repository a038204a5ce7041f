// Test 8: Fig. 7 of the paper. With the PD inner loop, Ja = 0.1 kg.m^2 and the yoke uncompensated, the loop is
// stable under the relaxed grip and goes unstable when the pilot clenches (2.0 s). The instability detector must
// trip the monitor BEFORE the current limit would have: the witness yoke runs the same scenario with the
// detector unable to trip, so its first trip is the current limit's, at the cycle the oracle (the recorded
// current against peak_current / peak_tolerance_time of the config in force) says. Every limit is read from
// /<yoke>/yoke_config, none is written here.
#include "suite_fixture.h"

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
      : hw(nh, "/" + ns + "/hw/state"), safety(nh, "/" + ns + "/safety/state") {}
  Recorder<YokeState> hw;
  Recorder<SafetyState> safety;
  SafetyState::ConstPtr firstTrip() const {
    for (const auto& s : safety.snapshot())
      if (s->tripped) return s;
    return nullptr;
  }
};

// The first cycle at which |i| has stayed above `peak` [A] for more than `tolerance` cycles (the peak-current
// trip's definition), 0 if never; only cycles <= `until` are looked at.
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

TEST(Fig7, DetectorTripsBeforeTheCurrentLimit) {
  ros::NodeHandle nh;
  Yoke pilot(nh, "pilot"), witness(nh, "witness");
  LockstepGate gate(nh, [&] {
    return pilot.hw.connected() && pilot.safety.connected() && witness.hw.connected() && witness.safety.connected();
  });

  // The configuration in force: uncompensated as in the paper, the witness's detector unable to trip.
  for (const char* ns : {"pilot", "witness"})
    ASSERT_FALSE(configValue<bool>(ns, "admittance/compensate_yoke")) << ns << ": Fig. 7 runs uncompensated";
  ASSERT_GE(configValue<double>("witness", "safety/oscillation/rms_threshold"), 1e6);
  ASSERT_EQ(configValue<double>("witness", "safety/oscillation/growth_ratio"), 0.0);
  const double rate = configValue<double>("pilot", "rate_hz");
  const double peak = configValue<double>("pilot", "safety/peak_current");
  const auto tolerance =
      static_cast<std::uint64_t>(std::llround(configValue<double>("pilot", "safety/peak_tolerance_time") * rate));
  const double band_lo = configValue<double>("pilot", "safety/oscillation/band_low_hz");
  const double band_hi = configValue<double>("pilot", "safety/oscillation/band_high_hz");
  ASSERT_EQ(configValue<double>("witness", "safety/peak_current"), peak);

  const std::uint64_t k_clench = std::llround(2.0 * rate), k_limit = std::llround(6.0 * rate);
  ASSERT_TRUE(waitUntil([&] {
    const auto done = [&](const Yoke& y) { return y.firstTrip() || (y.hw.last() && y.hw.last()->cycle >= k_limit); };
    return done(pilot) && done(witness);
  }, simBudget(6.0))) << "the simulation stalled";
  const auto trip = pilot.firstTrip();
  const auto witness_trip = witness.firstTrip();
  ASSERT_TRUE(witness_trip) << "the witness never tripped: without the detector nothing stopped the oscillation";
  ASSERT_TRUE(trip) << "no trip within 4 s after the clench (PD, Ja = 0.1): the instability went unnoticed";
  ASSERT_TRUE(waitCycle(pilot.hw, trip->cycle + 50, simBudget(0.1)));
  ASSERT_TRUE(waitCycle(witness.hw, witness_trip->cycle + 1, simBudget(0.1)));

  const auto s = byCycle(pilot.hw.snapshot());
  const auto w = byCycle(witness.hw.snapshot());
  // The witness is the counterfactual of the pilot: the same run, sample for sample, up to the pilot's trip.
  for (std::uint64_t k = 0; k < trip->cycle; ++k) {
    ASSERT_TRUE(s.count(k) && w.count(k)) << k;
    ASSERT_EQ(s.at(k)->motor_current, w.at(k)->motor_current) << "the two yokes ran differently at cycle " << k;
  }

  // The current limit: the witness's trip is the peak-current (or I2t) limit, where the oracle puts it.
  EXPECT_TRUE(witness_trip->reason == SafetyState::REASON_PEAK_CURRENT || witness_trip->reason == SafetyState::REASON_I2T)
      << "witness reason " << int(witness_trip->reason) << ": " << witness_trip->detail;
  const std::uint64_t k_over = overLimitCycle(w, peak, tolerance, witness_trip->cycle + 1);
  ASSERT_NE(k_over, 0u) << "the witness's current never stayed above peak_current = " << peak << " A for "
                        << tolerance << " cycles: the oracle judges by a limit not in force";
  if (witness_trip->reason == SafetyState::REASON_PEAK_CURRENT) {
    EXPECT_LE(witness_trip->cycle, k_over + 1) << "peak-current trip later than the oracle";
    EXPECT_GE(witness_trip->cycle + 1, k_over) << "peak-current trip earlier than the oracle";
  }

  // The detector: an instability trip after the clench, before the current limit, which never ran its course.
  EXPECT_EQ(trip->reason, SafetyState::REASON_INSTABILITY) << "reason " << int(trip->reason) << ": " << trip->detail;
  EXPECT_GE(trip->cycle, k_clench) << "tripped before the clench, under the relaxed grip: " << trip->detail;
  EXPECT_LT(trip->cycle, witness_trip->cycle) << "the current limit tripped first (" << witness_trip->detail
                                              << ") - the detector (" << band_lo << "-" << band_hi << " Hz) was late";
  EXPECT_EQ(overLimitCycle(s, peak, tolerance, trip->cycle), 0u) << "the current exceeded its peak limit too long first";
  std::printf("[fig7] clench at %.3f s; pilot (detector band %g-%g Hz) first trips at %.3f s (%s); the witness's "
              "current limit at %.3f s (%s, oracle %.3f s): lead %.3f s\n",
              k_clench / rate, band_lo, band_hi, trip->cycle / rate, trip->detail.c_str(), witness_trip->cycle / rate,
              witness_trip->detail.c_str(), k_over / rate, (double(witness_trip->cycle) - double(trip->cycle)) / rate);

  for (std::uint64_t k = trip->cycle + 2; k <= trip->cycle + 50; ++k) {
    ASSERT_TRUE(s.count(k)) << k;
    EXPECT_EQ(s.at(k)->torque_applied, 0.0) << "torque after the trip at cycle " << k;
  }
}

ACTIVE_YOKE_ROSTEST_MAIN("fig7_clench_test")
