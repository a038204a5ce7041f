// The force law's elements against their closed forms: gradient segments, breakout, friction, soft stops,
// detents, and the range of local stiffness and damping the safety check is given.
#include <cmath>

#include <gtest/gtest.h>

#include "active_yoke/core/feel/force_law.h"

namespace active_yoke {
namespace {

ForceGradientSpec asymmetric() {
  ForceGradientSpec g;
  g.positive.count = 2;
  g.positive.segments[0] = {0.1, 10.0};
  g.positive.segments[1] = {0.4, 25.0};
  g.negative.count = 1;
  g.negative.segments[0] = {-0.3, 6.0};
  return g;
}

TEST(FeelForceLaw, PureGradientStaticForceIsThePiecewiseLine) {
  ForceLawParams p;
  p.gradient = asymmetric();
  p.damping = 0.0;
  ASSERT_FALSE(checkForceLaw(p));
  const FeelModulation m;
  // Closed form: 10 x up to 0.1, then 1 + 25 (x - 0.1), extrapolated past 0.4; -6 |x| on the negative side.
  for (double x : {0.0, 0.05, 0.1, 0.2, 0.4, 0.6, -0.1, -0.3, -0.5}) {
    const double expect = x >= 0.0 ? (x <= 0.1 ? 10.0 * x : 1.0 + 25.0 * (x - 0.1)) : 6.0 * x;
    const AdmittanceForceValue v = evaluateForceLaw(p, m, x, 0.0);
    EXPECT_NEAR(v.force, expect, 1e-12) << x;
    EXPECT_DOUBLE_EQ(v.stiffness, x > 0.1 ? 25.0 : (x >= 0.0 ? 10.0 : 6.0)) << x;
    EXPECT_EQ(v.damping, 0.0);
  }
  // The neutral (trim) shifts the curve, the schedule scales it.
  FeelModulation shifted;
  shifted.neutral = 0.2;
  shifted.gradient_scale = 2.0;
  EXPECT_NEAR(evaluateForceLaw(p, shifted, 0.25, 0.0).force, 2.0 * 10.0 * 0.05, 1e-12);
}

TEST(FeelForceLaw, BreakoutIsASmoothThresholdAroundTheNeutral) {
  ForceLawParams p;
  p.gradient = linearGradient(5.0);
  p.damping = 0.0;
  p.breakout = {1.5, 1.0, 0.004};
  const FeelModulation m;
  // Beyond a few widths the breakout has built up to its force: F = B + K x within tanh's 1 - tanh(5) = 9e-5.
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.05, 0.0).force, 1.5 + 5.0 * 0.05, 1.5 * 1e-4);
  EXPECT_NEAR(evaluateForceLaw(p, m, -0.05, 0.0).force, -(1.0 + 5.0 * 0.05), 1e-4);
  // Continuous through the neutral (no chatter source): zero there, slope B/w + K.
  EXPECT_EQ(evaluateForceLaw(p, m, 0.0, 0.0).force, 0.0);
  EXPECT_NEAR(evaluateForceLaw(p, m, 1e-9, 0.0).stiffness, 1.5 / 0.004 + 5.0, 1e-6);
  // A force below the breakout moves the yoke by less than the breakout width's tanh: x = w atanh(F/B).
  const double x = 0.004 * std::atanh(1.0 / 1.5);
  EXPECT_NEAR(evaluateForceLaw(p, m, x, 0.0).force, 1.0 + 5.0 * x, 1e-12);
}

TEST(FeelForceLaw, FrictionAndDampingAgainstClosedForms) {
  ForceLawParams p = linearForceLaw(0.5, 0.0);
  p.friction = {0.8, 0.02};
  const FeelModulation m;
  for (double w : {-1.0, -0.02, 0.0, 0.01, 0.5}) {
    const AdmittanceForceValue v = evaluateForceLaw(p, m, 0.0, w);
    const double t = std::tanh(w / 0.02);
    EXPECT_NEAR(v.force, 0.5 * w + 0.8 * t, 1e-12);
    EXPECT_NEAR(v.damping, 0.5 + 0.8 * (1.0 - t * t) / 0.02, 1e-9);
  }
  EXPECT_NEAR(p.friction.maxDamping(), 40.0, 1e-12);
}

TEST(FeelForceLaw, SoftStopsAreContinuousInForceAndStiffness) {
  ForceLawParams p = linearForceLaw(0.0, 0.0);
  p.soft_stops = {0.5, -0.4, 80.0, 0.05};
  const FeelModulation m;
  EXPECT_EQ(evaluateForceLaw(p, m, 0.45, 0.0).force, 0.0);
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.525, 0.0).force, 80.0 * 0.025 * 0.025 / 0.1, 1e-12);
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.6, 0.0).force, 80.0 * (0.1 - 0.025), 1e-12);
  EXPECT_NEAR(evaluateForceLaw(p, m, -0.6, 0.0).force, -80.0 * (0.2 - 0.025), 1e-12);
  // Continuity at the end of the progressive part, from both sides.
  const double e = 1e-9;
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.55 - e, 0.0).force, evaluateForceLaw(p, m, 0.55 + e, 0.0).force, 1e-6);
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.55 - e, 0.0).stiffness, 80.0, 1e-5);
  // Stops are absolute: the trim does not move them.
  FeelModulation trimmed;
  trimmed.neutral = 0.3;
  EXPECT_EQ(evaluateForceLaw(p, trimmed, 0.6, 0.0).force, evaluateForceLaw(p, m, 0.6, 0.0).force);
}

TEST(FeelForceLaw, DetentPullsTowardItsPositionWithANegativeStiffnessOutside) {
  ForceLawParams p = linearForceLaw(0.0, 0.0);
  p.detent_count = 1;
  p.detents[0] = {0.2, 0.3, 0.02};
  ASSERT_FALSE(checkForceLaw(p));
  const FeelModulation m;
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.21, 0.0).force, 0.3, 1e-12);  // sin(pi/2): the peak at half width
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.19, 0.0).force, -0.3, 1e-12);
  EXPECT_EQ(evaluateForceLaw(p, m, 0.23, 0.0).force, 0.0);
  EXPECT_NEAR(evaluateForceLaw(p, m, 0.2, 0.0).stiffness, 0.3 * M_PI / 0.02, 1e-9);
  EXPECT_LT(evaluateForceLaw(p, m, 0.218, 0.0).stiffness, 0.0);
}

TEST(FeelForceLaw, RangeBoundsEveryLocalSlopeOnAGrid) {
  ForceLawParams p;
  p.gradient = asymmetric();
  p.breakout = {1.0, 0.5, 0.01};
  p.damping = 0.3;
  p.friction = {0.4, 0.05};
  p.soft_stops = {0.45, -0.45, 60.0, 0.05};
  p.detent_count = 1;
  p.detents[0] = {0.0, 0.2, 0.02};
  const ForceLawRange r = forceLawRange(p, 0.5, 2.0, 0.8, 1.5, 0.0, 0.0);
  double kmin = 1e9, kmax = -1e9, dmin = 1e9, dmax = -1e9;
  for (double gs : {0.5, 1.0, 2.0})
    for (double ds : {0.8, 1.5})
      for (double th = -0.7; th <= 0.7; th += 0.0005)
        for (double w : {-1.0, -0.01, 0.0, 0.02, 2.0}) {
          FeelModulation m;
          m.gradient_scale = gs;
          m.damping_scale = ds;
          const AdmittanceForceValue v = evaluateForceLaw(p, m, th, w);
          kmin = std::min(kmin, v.stiffness);
          kmax = std::max(kmax, v.stiffness);
          dmin = std::min(dmin, v.damping);
          dmax = std::max(dmax, v.damping);
        }
  EXPECT_LE(r.stiffness_min, kmin);
  EXPECT_GE(r.stiffness_max, kmax);
  EXPECT_LE(r.damping_min, dmin + 1e-12);
  EXPECT_GE(r.damping_max, dmax - 1e-12);
  EXPECT_NEAR(r.damping_max, 1.5 * 0.3 + 0.4 / 0.05, 1e-12);  // attained at omega = 0
  EXPECT_NEAR(dmax, r.damping_max, 1e-12);
}

TEST(FeelForceLaw, BadValuesNameTheKeyValueAndRange) {
  ForceLawParams p;
  p.gradient = asymmetric();
  p.gradient.positive.segments[1].to = 0.05;  // goes back toward the neutral
  auto why = checkForceLaw(p);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("force.gradient.positive[1].to = 0.05"), std::string::npos) << *why;
  EXPECT_NE(why->find("> 0.1"), std::string::npos) << *why;
  p = ForceLawParams{};
  p.friction.velocity = 0.0;
  why = checkForceLaw(p);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("force.friction.velocity = 0: must be a finite number > 0 [rad/s]"), std::string::npos) << *why;
  p = ForceLawParams{};
  p.damping = std::nan("");
  ASSERT_TRUE(checkForceLaw(p));
}

}  // namespace
}  // namespace active_yoke
