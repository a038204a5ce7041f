// Pilot impedance and torque profiles against their closed-form definitions.
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "active_yoke/core/model/pilot_model.h"

using namespace active_yoke;

namespace {

TorqueComponent component(TorqueShape shape, double t_start, double duration, double amplitude) {
  TorqueComponent c;
  c.shape = shape;
  c.t_start = t_start;
  c.duration = duration;
  c.amplitude = amplitude;
  return c;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PilotImpedanceProfile, ConstantWithoutEvents) {
  const PilotImpedance p{0.02, 5.5, 10.0};
  PilotImpedanceProfile prof(p, {});
  for (double t : {0.0, 1.0, 100.0}) {
    EXPECT_EQ(prof.at(t).Jp, 0.02);
    EXPECT_EQ(prof.at(t).Dp, 5.5);
    EXPECT_EQ(prof.at(t).Kp, 10.0);
  }
  EXPECT_FALSE(prof.changesWithin(0.0, 100.0));
  EXPECT_TRUE(prof.attached());
  EXPECT_FALSE(PilotImpedanceProfile().attached());
}

TEST(PilotImpedanceProfile, RaisedCosineClench) {
  const PilotImpedance relaxed{0.02, 5.5, 2.0}, clenched{0.06, 5.5, 400.0};
  const double t0 = 1.0, rise = 0.2;
  PilotImpedanceProfile prof(relaxed, {PilotImpedanceProfile::clench(t0, clenched)});
  EXPECT_DOUBLE_EQ(PilotImpedanceProfile::clench(t0, clenched).rise_time, 0.2);  // documented default

  EXPECT_EQ(prof.at(t0 - 1e-9).Kp, 2.0);
  EXPECT_EQ(prof.at(t0).Kp, 2.0);
  // Mid-rise: the raised cosine is exactly at the mean of the end points.
  EXPECT_NEAR(prof.at(t0 + rise / 2).Kp, 0.5 * (2.0 + 400.0), 1e-9);
  EXPECT_NEAR(prof.at(t0 + rise / 2).Jp, 0.5 * (0.02 + 0.06), 1e-15);
  // Quarter rise: 0.5 (1 - cos(pi/4)).
  const double w = 0.5 * (1.0 - std::cos(M_PI / 4));
  EXPECT_NEAR(prof.at(t0 + rise / 4).Kp, 2.0 + w * 398.0, 1e-9);
  EXPECT_EQ(prof.at(t0 + rise).Kp, 400.0);
  EXPECT_EQ(prof.at(t0 + 10.0).Kp, 400.0);
  EXPECT_EQ(prof.at(t0 + 10.0).Dp, 5.5);
  // Smooth start: the slope vanishes at t_start (second-order small change just after it).
  EXPECT_LT(prof.at(t0 + 1e-4).Kp - 2.0, 398.0 * 1e-6);
}

TEST(PilotImpedanceProfile, ChangesWithinOverlapsRiseWindow) {
  PilotImpedanceProfile prof({0.02, 5.5, 2.0}, {PilotImpedanceProfile::clench(1.0, {0.02, 5.5, 400.0}, 0.2)});
  EXPECT_FALSE(prof.changesWithin(0.0, 0.999));
  EXPECT_FALSE(prof.changesWithin(0.999, 1.0));  // ends exactly where the rise starts
  EXPECT_TRUE(prof.changesWithin(0.9995, 1.0005));
  EXPECT_TRUE(prof.changesWithin(1.1, 1.101));
  EXPECT_TRUE(prof.changesWithin(0.5, 2.0));     // window containing the whole rise
  EXPECT_FALSE(prof.changesWithin(1.2, 1.201));  // starts exactly where it ends
  EXPECT_FALSE(prof.changesWithin(3.0, 4.0));
}

TEST(PilotImpedanceProfile, ZeroRiseIsAStep) {
  ImpedanceEvent e = PilotImpedanceProfile::clench(0.5, {0.0, 5.5, 100.0}, 0.0);
  PilotImpedanceProfile prof({}, {e});
  EXPECT_EQ(prof.at(0.4999).Kp, 0.0);
  EXPECT_EQ(prof.at(0.5).Kp, 100.0);
  EXPECT_TRUE(prof.changesWithin(0.4995, 0.5005));
  EXPECT_FALSE(prof.changesWithin(0.5, 0.501));  // already in force over the whole window
  EXPECT_FALSE(prof.changesWithin(0.499, 0.5));
  EXPECT_TRUE(prof.attached());
}

TEST(PilotImpedanceProfile, SecondEventStartsFromTheCurrentValue) {
  // Events given out of order; the release starts mid-clench, so it blends from the mid-clench value.
  const ImpedanceEvent release = PilotImpedanceProfile::clench(1.1, {0.02, 5.5, 2.0}, 0.2);
  const ImpedanceEvent clench = PilotImpedanceProfile::clench(1.0, {0.02, 5.5, 402.0}, 0.2);
  PilotImpedanceProfile prof({0.02, 5.5, 2.0}, {release, clench});
  const double k_at_release = 2.0 + 0.5 * 400.0;  // clench at its mid-rise
  EXPECT_NEAR(prof.at(1.1).Kp, k_at_release, 1e-9);
  EXPECT_NEAR(prof.at(1.2).Kp, 0.5 * (k_at_release + 2.0), 1e-9);
  EXPECT_EQ(prof.at(1.3).Kp, 2.0);
  ASSERT_EQ(prof.events().size(), 2u);
  EXPECT_EQ(prof.events()[0].t_start, 1.0);
}

TEST(PilotImpedanceProfile, RejectsBadValuesNamingThem) {
  ImpedanceEvent e = PilotImpedanceProfile::clench(1.0, {0.02, 5.5, 10.0}, -0.1);
  const std::string m = messageOf([&] { PilotImpedanceProfile({}, {e}); });
  EXPECT_NE(m.find("rise_time"), std::string::npos) << m;
  EXPECT_NE(m.find("-0.1"), std::string::npos) << m;
  e.rise_time = 0.1;
  e.target.Kp = -5.0;
  const std::string m2 = messageOf([&] { PilotImpedanceProfile({}, {e}); });
  EXPECT_NE(m2.find("Kp"), std::string::npos) << m2;
  EXPECT_THROW(PilotImpedanceProfile({-1.0, 0.0, 0.0}, {}), std::invalid_argument);
  e.target.Kp = 1.0;
  e.t_start = NAN;
  EXPECT_THROW(PilotImpedanceProfile({}, {e}), std::invalid_argument);
}

TEST(PilotTorqueProfile, StepWithAndWithoutDuration) {
  PilotTorqueProfile forever({component(TorqueShape::kStep, 1.0, 0.0, 2.5)});
  EXPECT_EQ(forever.at(0.999), 0.0);
  EXPECT_EQ(forever.at(1.0), 2.5);
  EXPECT_EQ(forever.at(1e6), 2.5);
  PilotTorqueProfile pulse({component(TorqueShape::kStep, 1.0, 0.5, -1.0)});
  EXPECT_EQ(pulse.at(1.25), -1.0);
  EXPECT_EQ(pulse.at(1.5), 0.0);
}

TEST(PilotTorqueProfile, RampAndHold) {
  TorqueComponent c = component(TorqueShape::kRampHold, 2.0, 0.0, 3.0);
  c.ramp_time = 0.5;
  PilotTorqueProfile p({c});
  EXPECT_EQ(p.at(1.9), 0.0);
  EXPECT_NEAR(p.at(2.1), 3.0 * 0.1 / 0.5, 1e-12);
  EXPECT_NEAR(p.at(2.25), 1.5, 1e-12);
  EXPECT_EQ(p.at(2.5), 3.0);
  EXPECT_EQ(p.at(10.0), 3.0);
}

TEST(PilotTorqueProfile, SineAndSum) {
  TorqueComponent s = component(TorqueShape::kSine, 0.5, 0.0, 2.0);
  s.frequency_hz = 3.0;
  PilotTorqueProfile p({s, component(TorqueShape::kStep, 0.0, 0.0, 1.0)});
  for (double t : {0.6, 0.77, 1.234, 5.0}) {
    EXPECT_NEAR(p.at(t), 1.0 + 2.0 * std::sin(2 * M_PI * 3.0 * (t - 0.5)), 1e-12) << t;
  }
  EXPECT_EQ(p.at(0.4), 1.0);
}

TEST(PilotTorqueProfile, LinearChirpPhase) {
  TorqueComponent c = component(TorqueShape::kChirp, 1.0, 4.0, 1.5);
  c.frequency_hz = 0.5;
  c.frequency_end_hz = 8.5;
  PilotTorqueProfile p({c});
  // phi(tau) = 2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)): with f0 = 0.5, rate = 2 Hz/s.
  for (double tau : {0.1, 1.0, 2.345, 3.9}) {
    const double phi = 2 * M_PI * (0.5 * tau + 1.0 * tau * tau);
    EXPECT_NEAR(p.at(1.0 + tau), 1.5 * std::sin(phi), 1e-9) << tau;
  }
  // Zero crossings where the phase is a multiple of pi: tau^2 + 0.5 tau = n / 2, n = 7.
  const double tau7 = (-0.5 + std::sqrt(0.25 + 4 * 3.5)) / 2;
  EXPECT_NEAR(p.at(1.0 + tau7), 0.0, 1e-9);
  EXPECT_EQ(p.at(5.0), 0.0);  // over after the duration
  EXPECT_EQ(p.at(0.99), 0.0);
}

TEST(PilotTorqueProfile, BurstsOnAndOff) {
  TorqueComponent c = component(TorqueShape::kBursts, 8.0, 4.0, 1.0);
  c.frequency_hz = 5.0;
  c.period = 1.0;
  c.burst_on = 0.4;
  PilotTorqueProfile p({c});
  EXPECT_NEAR(p.at(8.05), std::sin(2 * M_PI * 5.0 * 0.05), 1e-12);         // first burst
  EXPECT_NEAR(p.at(10.33), std::sin(2 * M_PI * 5.0 * 0.33), 1e-9);         // third burst, restarted phase
  EXPECT_EQ(p.at(8.45), 0.0);                                              // off part of the period
  EXPECT_EQ(p.at(9.99), 0.0);
  EXPECT_EQ(p.at(12.05), 0.0);                                             // after duration
  EXPECT_EQ(p.at(7.9), 0.0);
}

TEST(PilotTorqueProfile, ValidationNamesFieldAndValue) {
  TorqueComponent chirp = component(TorqueShape::kChirp, 0.0, 0.0, 1.0);
  std::string m = messageOf([&] { PilotTorqueProfile({chirp}); });
  EXPECT_NE(m.find("duration"), std::string::npos) << m;
  EXPECT_NE(m.find("torque_components[0]"), std::string::npos) << m;

  TorqueComponent bursts = component(TorqueShape::kBursts, 0.0, 0.0, 1.0);
  bursts.period = 0.5;
  bursts.burst_on = 0.75;
  m = messageOf([&] { PilotTorqueProfile({component(TorqueShape::kStep, 0, 0, 1), bursts}); });
  EXPECT_NE(m.find("torque_components[1].burst_on"), std::string::npos) << m;
  EXPECT_NE(m.find("0.75"), std::string::npos) << m;

  TorqueComponent ramp = component(TorqueShape::kRampHold, 0.0, -2.0, 1.0);
  m = messageOf([&] { PilotTorqueProfile({ramp}); });
  EXPECT_NE(m.find("duration = -2"), std::string::npos) << m;

  TorqueComponent sine = component(TorqueShape::kSine, 0.0, 0.0, INFINITY);
  m = messageOf([&] { PilotTorqueProfile({sine}); });
  EXPECT_NE(m.find("amplitude"), std::string::npos) << m;
}

TEST(TorqueShapeNames, RoundTripAndError) {
  for (TorqueShape s : {TorqueShape::kNone, TorqueShape::kStep, TorqueShape::kRampHold, TorqueShape::kSine,
                        TorqueShape::kChirp, TorqueShape::kBursts}) {
    EXPECT_EQ(torqueShapeFromString(toString(s)), s);
  }
  const std::string m = messageOf([] { torqueShapeFromString("square"); });
  EXPECT_NE(m.find("square"), std::string::npos);
  EXPECT_NE(m.find("chirp"), std::string::npos);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
