// The FlightGear link against closed forms: the first-order filters of the scheduled quantities (a held target
// reached as 1 - exp(-t/tau), never a step at a datagram), staleness and pause (nothing published, so the feel
// fades itself), the autopilot owning the pitch axis (no elevator sent, the yoke's target its command), a pilot
// override (the pitch lock sent off for a while, the pilot's elevator sent again), and the yoke axis mapping
// (pull = negative elevator, trim, the round trip).
#include <cmath>

#include <gtest/gtest.h>

#include "active_yoke/core/flightgear/flight_link.h"

namespace fg = active_yoke::flightgear;

namespace {

fg::FlightLinkConfig config() {
  fg::FlightLinkConfig c;
  c.stale_time = 1.0;
  c.smoothing_time = 0.3;
  c.override_release_time = 0.5;
  c.axis.travel = 0.5;
  c.axis.pull_sign = 1.0;
  return c;
}

fg::FlightState cruise(double q) {
  fg::FlightState s;
  s.airspeed = 50.0;
  s.q = q;
  s.q_from_fdm = true;
  return s;
}

}  // namespace

TEST(YokeAxis, PullIsNoseUpAndTrimIsTakenOffTheElevatorSent) {
  fg::YokeAxis a;
  a.travel = 0.5;
  a.pull_sign = 1.0;
  EXPECT_DOUBLE_EQ(a.elevatorFor(0.25, 0.0), -0.5);  // half pull = half nose-up elevator
  EXPECT_DOUBLE_EQ(a.elevatorFor(-0.5, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(a.elevatorFor(2.0, 0.0), -1.0);    // clamped
  EXPECT_DOUBLE_EQ(a.elevatorFor(0.25, -0.1), -0.4);  // FlightGear adds its -0.1 trim: total -0.5
  a.pull_sign = -1.0;
  EXPECT_DOUBLE_EQ(a.elevatorFor(0.25, 0.0), 0.5);
  for (double sign : {1.0, -1.0}) {
    a.pull_sign = sign;
    for (double theta : {-0.4, -0.1, 0.0, 0.2, 0.45}) {
      for (double trim : {-0.2, 0.0, 0.15}) {
        if (std::fabs(a.pull(theta) + trim) > 1.0) {  // beyond full elevator: saturated, shown at full travel
          EXPECT_DOUBLE_EQ(std::fabs(a.elevatorFor(theta, trim)), 1.0);
          continue;
        }
        EXPECT_NEAR(a.thetaFor(a.elevatorFor(theta, trim), trim), theta, 1e-12) << theta << " " << trim;
      }
    }
  }
}

TEST(FlightLink, ScheduledQuantitiesFollowAFirstOrderLagNeverAStep) {
  fg::FlightLink link(config());
  link.onState(0.0, cruise(0.0));
  EXPECT_EQ(link.update(0.0).q, 0.0);
  // q steps to 2000 Pa in the datagrams (8 Hz); the published q at 1 kHz is 2000 (1 - exp(-t / 0.3)).
  double last = 0.0, worst_step = 0.0;
  for (int ms = 1; ms <= 900; ++ms) {
    const double t = ms * 1e-3;
    if (ms % 125 == 1) link.onState(t, cruise(2000.0));
    const fg::FeelInputs in = link.update(t);
    ASSERT_EQ(in.status, fg::LinkStatus::kLive);
    const double expected = 2000.0 * (1.0 - std::exp(-t / 0.3));  // the new target held from the last update
    EXPECT_NEAR(in.q, expected, 1e-9 * 2000.0) << t;
    worst_step = std::max(worst_step, std::fabs(in.q - last));
    last = in.q;
  }
  // Each millisecond moves q by at most 2000 * (1 - exp(-1 ms / 0.3 s)) = 6.66 Pa, never the whole step.
  EXPECT_LE(worst_step, 2000.0 * (1.0 - std::exp(-1e-3 / 0.3)) + 1e-9);
}

TEST(FlightLink, StaleAfterStaleTimeAndPausedPublishNothing) {
  fg::FlightLink link(config());
  EXPECT_EQ(link.update(0.0).status, fg::LinkStatus::kNeverSeen);
  double e = 0.0;
  EXPECT_FALSE(link.elevatorToSend(0.0, 0.1, &e));  // nothing known of the peer: nothing sent
  link.onState(0.0, cruise(1000.0));
  EXPECT_EQ(link.update(0.999).status, fg::LinkStatus::kLive);
  EXPECT_EQ(link.update(1.001).status, fg::LinkStatus::kStale);
  EXPECT_EQ(link.counters().stale_events, 1u);
  // Back: the filters start again from the first datagram (the feel fades back in on its side).
  link.onState(4.4, cruise(500.0));  // after a 3.4 s gap, as measured with FlightGear rendering
  const fg::FeelInputs back = link.update(4.4);
  EXPECT_EQ(back.status, fg::LinkStatus::kLive);
  EXPECT_EQ(back.q, 500.0);
  fg::FlightState paused = cruise(500.0);
  paused.paused = true;
  link.onState(4.5, paused);
  EXPECT_EQ(link.update(4.5).status, fg::LinkStatus::kPaused);
  EXPECT_EQ(link.counters().stale_events, 1u);  // a pause is not a lost link
}

TEST(FlightLink, TheAutopilotOwnsThePitchAxisUntilThePilotOverrides) {
  fg::FlightLink link(config());
  fg::FlightState s = cruise(1000.0);
  s.has_trim = true;
  s.elevator_trim = -0.1;
  s.has_elevator = true;
  s.elevator = -0.05;
  link.onState(0.0, s);
  double e = 0.0;
  ASSERT_TRUE(link.elevatorToSend(0.0, 0.1, &e));  // pilot flying: 0.1 rad pull = -0.2, less the trim
  EXPECT_DOUBLE_EQ(e, -0.2 + 0.1);
  const fg::FeelInputs pilot = link.update(0.0);
  EXPECT_FALSE(pilot.ap_pitch);
  EXPECT_DOUBLE_EQ(pilot.trim_theta, 0.05);  // FlightGear's -0.1 trim = 0.05 rad of pull neutral

  s.ap_pitch = true;
  s.elevator = -0.3;  // the autopilot's command
  link.onState(0.1, s);
  EXPECT_FALSE(link.elevatorToSend(0.1, 0.1, &e));  // a generic input would fight the autopilot
  const fg::FeelInputs ap = link.update(0.1);
  EXPECT_TRUE(ap.ap_pitch);
  EXPECT_DOUBLE_EQ(ap.ap_theta, 0.5 * 0.4);  // total elevator -0.4 = 0.2 rad of pull
  EXPECT_FALSE(link.sendAutopilotRelease(0.1));

  link.onPilotOverride(0.2);
  EXPECT_TRUE(link.sendAutopilotRelease(0.2));
  EXPECT_TRUE(link.sendAutopilotRelease(0.7));
  EXPECT_TRUE(link.sendAutopilotRelease(0.71));  // past the release time, FlightGear still says engaged: held
  ASSERT_TRUE(link.elevatorToSend(0.3, 0.12, &e));  // FlightGear still says engaged: the pilot's elevator goes out
  EXPECT_DOUBLE_EQ(e, -0.24 + 0.1);
  EXPECT_FALSE(link.update(0.3).ap_pitch);
  // FlightGear took the release: the pilot flies.
  s.ap_pitch = false;
  link.onState(0.9, s);
  EXPECT_TRUE(link.elevatorToSend(0.9, 0.12, &e));
  EXPECT_EQ(link.counters().overrides, 1u);
}

// The flight of docs/flightgear.md: 0.5 s after the bridge's 0.5 s release the KAP140 re-asserted its own pitch lock
// for 0.3 s, and the feel back-drove the yoke the pilot had just taken. Within override_hold_time (2 s) of the lock
// last seen off, a lock reported again is released again and never shown to the feel; after the hold, an engagement
// is the pilot's own and the autopilot owns the axis again.
TEST(FlightLink, ALockTheAutopilotReassertsByItselfAfterAnOverrideIsReleasedAgainNotFollowed) {
  fg::FlightLink link(config());  // release 0.5 s, hold 2 s
  fg::FlightState s = cruise(1000.0);
  s.has_elevator = true;
  s.elevator = -0.3;
  s.ap_pitch = true;
  link.onState(0.0, s);
  ASSERT_TRUE(link.update(0.0).ap_pitch);
  link.onPilotOverride(0.1);
  double t = 0.1;
  auto datagram = [&](bool engaged) {  // FlightGear at 50 Hz
    s.ap_pitch = engaged;
    link.onState(t, s);
    const fg::FeelInputs in = link.update(t);
    t += 0.02;
    return in;
  };
  while (t < 0.2) EXPECT_FALSE(datagram(true).ap_pitch);   // FlightGear takes the release after 0.1 s
  while (t < 1.1) EXPECT_FALSE(datagram(false).ap_pitch);  // off; the release ends at 0.6 s of link time
  while (t < 1.4) {                                         // the KAP140 re-asserts its lock for 0.3 s
    EXPECT_FALSE(datagram(true).ap_pitch) << t;             // the feel is never told "engaged"
    EXPECT_TRUE(link.sendAutopilotRelease(t)) << t;         // and the lock is sent off again
    double e = 0.0;
    EXPECT_TRUE(link.elevatorToSend(t, 0.1, &e)) << t;      // the pilot's elevator goes out
  }
  EXPECT_EQ(link.counters().reassertions, 1u);
  const double off_again = t;
  while (t < off_again + 1.98) {
    EXPECT_FALSE(datagram(false).ap_pitch);
    EXPECT_TRUE(link.sendAutopilotRelease(t)) << t;  // held until the lock has been off for 2 s again
  }
  while (t < off_again + 2.5) datagram(false);
  EXPECT_FALSE(link.sendAutopilotRelease(t));
  // A deliberate engagement after the hold: the autopilot owns the axis, nothing is released.
  EXPECT_TRUE(datagram(true).ap_pitch);
  EXPECT_FALSE(link.sendAutopilotRelease(t));
  double e = 0.0;
  EXPECT_FALSE(link.elevatorToSend(t, 0.1, &e));
  EXPECT_EQ(link.counters().reassertions, 1u);
  EXPECT_EQ(link.counters().overrides, 1u);
}

TEST(FlightLink, ConfigurationOutOfRangeIsRefusedNamingTheKey) {
  fg::FlightLinkConfig c = config();
  c.stale_time = 0.0;
  EXPECT_EQ(fg::validateFlightLinkConfig(c), "stale_time = 0: must be a finite number in [0.05, 30] [s]");
  c = config();
  c.axis.travel = std::nan("");
  EXPECT_NE(fg::validateFlightLinkConfig(c).find("travel = nan"), std::string::npos);
  c = config();
  c.override_hold_time = 45.0;
  EXPECT_EQ(fg::validateFlightLinkConfig(c), "override_hold_time = 45: must be a finite number in [0, 30] [s]");
  c = config();
  c.axis.pull_sign = 0.5;
  EXPECT_EQ(fg::validateFlightLinkConfig(c), "pull_sign = 0.5: must be 1 or -1");
  EXPECT_THROW(fg::FlightLink{c}, std::invalid_argument);
}
