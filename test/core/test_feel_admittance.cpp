// The admittance rendering a force law: the paper's linear profile reproduces the linear AdmittanceModel to
// round-off, free responses against closed forms, a pure-gradient static deflection, implicit integration of
// stiff stops and steep friction, and the allocation-free step.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/control/admittance_model.h"
#include "active_yoke/core/feel/feel_system.h"
#include "allocation_counter.h"

namespace active_yoke {
namespace {

// A fixed force law with a given modulation: the admittance side of the feel without the rest of the system.
class FixedLaw : public AdmittanceForce {
 public:
  explicit FixedLaw(const ForceLawParams& p, const FeelModulation& m = {}) : p_(p), m_(m) {}
  AdmittanceForceValue evaluate(double theta, double omega) const override {
    return evaluateForceLaw(p_, m_, theta, omega);
  }
  ForceLawParams p_;
  FeelModulation m_;
};

double torqueAt(int k) { return 0.8 * std::sin(2.0 * M_PI * 0.7 * k * 1e-3) + (k > 3000 ? -0.5 : 0.3); }

TEST(FeelAdmittance, PaperLinearProfileEqualsTheLinearModelToRoundOff) {
  for (const AdmittanceParams& p : {AdmittanceParams{1.0, 0.44, 1.0}, AdmittanceParams{0.1, 0.44, 1.0},
                                    AdmittanceParams{0.5, 2.0, 0.0}}) {
    const double T = 1e-3;
    AdmittanceModel linear(T, p), feel(T, p);
    // Through the whole FeelSystem (a fresh-inputs-free bench: no fallback), not just the force law.
    FeelSystemConfig fc;
    fc.fallback_on_stale_link = false;
    const FeelProfile prof = linearProfile(p.Ja, p.Da, p.Ka);
    FeelSystem system(prof, prof, fc);
    feel.setForceLaw(&system);
    linear.reset(0.1, 0.0, 0.2);
    feel.reset(0.1, 0.0, 0.2);
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < 8000; ++k) {
      system.update(k * T, FeelInputs{}, feel.theta(), torqueAt(k));
      const double a = linear.step(torqueAt(k)), b = feel.step(torqueAt(k));
      worst = std::max({worst, std::abs(a - b), std::abs(linear.omega() - feel.omega())});
      scale = std::max(scale, std::abs(a));
    }
    EXPECT_LT(worst, 1e-12 * std::max(1.0, scale)) << "Ja " << p.Ja << " Da " << p.Da << " Ka " << p.Ka;
  }
  // Without a law the model is untouched (nullptr restores the linear path bit for bit).
  AdmittanceModel a(1e-3, {1.0, 0.44, 1.0}), b(1e-3, {1.0, 0.44, 1.0});
  FixedLaw law(linearForceLaw(0.44, 1.0));
  b.setForceLaw(&law);
  b.setForceLaw(nullptr);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(a.step(torqueAt(k)), b.step(torqueAt(k)));
}

// Zero crossings of a free response, linearly interpolated [s].
std::vector<double> crossings(const std::vector<double>& y, double T) {
  std::vector<double> c;
  for (std::size_t k = 1; k < y.size(); ++k)
    if ((y[k - 1] > 0.0) != (y[k] > 0.0)) c.push_back((k - 1 + y[k - 1] / (y[k - 1] - y[k])) * T);
  return c;
}

TEST(FeelAdmittance, FreeResponsePeriodOfALinearProfileIsTheClosedForm) {
  const double Ja = 0.2, Da = 0.3, Ka = 8.0, T = 1e-3;
  AdmittanceModel m(T, {Ja, 1.0, 1.0});  // the linear parameters are not used with a law
  FixedLaw law(linearForceLaw(Da, Ka));
  m.setForceLaw(&law);
  m.reset(0.3, 0.0, 0.0);
  std::vector<double> y;
  for (int k = 0; k < 6000; ++k) y.push_back(m.step(0.0));
  const std::vector<double> c = crossings(y, T);
  ASSERT_GE(c.size(), 6u);
  const double period = 2.0 * M_PI / std::sqrt(Ka / Ja - std::pow(Da / (2.0 * Ja), 2));
  for (std::size_t i = 2; i < c.size(); i += 2) EXPECT_NEAR(c[i] - c[i - 2], period, 1e-4 * period) << i;
  // Decay per period: exp(-Da/(2 Ja) P).
  int k1 = static_cast<int>(std::round(period / T));
  EXPECT_NEAR(y[2 * k1 - 1] / y[k1 - 1], std::exp(-Da / (2.0 * Ja) * period), 2e-3);
}

TEST(FeelAdmittance, PureGradientSettlesAtTheStaticDeflectionOfEachSegment) {
  ForceLawParams p;
  p.gradient.positive.count = 2;
  p.gradient.positive.segments[0] = {0.1, 10.0};
  p.gradient.positive.segments[1] = {0.5, 30.0};
  p.gradient.negative.count = 1;
  p.gradient.negative.segments[0] = {-0.5, 4.0};
  p.damping = 2.0;
  FixedLaw law(p);
  for (double u : {0.5, 2.5, -0.8}) {
    AdmittanceModel m(1e-3, {0.1, 1.0, 1.0});
    m.setForceLaw(&law);
    for (int k = 0; k < 10000; ++k) m.step(u);
    const double expect = u >= 0.0 ? (u <= 1.0 ? u / 10.0 : 0.1 + (u - 1.0) / 30.0) : u / 4.0;
    EXPECT_NEAR(m.theta(), expect, 1e-9) << u;
  }
}

TEST(FeelAdmittance, StiffStopAndSteepFrictionIntegrateWithoutChatter) {
  // A 2000 N.m/rad stop and friction with Fc / omega_s = 400 N.m.s/rad at Ja = 0.05: an explicit residual
  // would diverge (2000 T^2 / Ja = 0.04 is fine, but 400 T / Ja = 8 is far beyond 2); the local linearization
  // puts both in the implicit part.
  ForceLawParams p = linearForceLaw(0.1, 1.0);
  p.soft_stops = {0.3, -0.3, 2000.0, 0.01};
  p.friction = {2.0, 0.005};
  FixedLaw law(p);
  AdmittanceModel m(1e-3, {0.05, 1.0, 1.0});
  m.setForceLaw(&law);
  double peak = 0.0, held = 0.0;
  int sign_changes = 0;
  double last_omega = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double u = k < 2000 ? 40.0 : 0.0;  // pushed hard into the stop, then released
    m.step(u);
    ASSERT_TRUE(std::isfinite(m.theta()));
    peak = std::max(peak, m.theta());
    if (k == 1999) held = m.theta();
    if (k > 2500 && (m.omega() > 0.0) != (last_omega > 0.0) && std::abs(m.omega()) > 1e-6) ++sign_changes;
    last_omega = m.omega();
  }
  // Held in the stop at rest (friction 0 at omega 0): theta + 2000 (d - 0.005) = 40, d = theta - 0.3.
  const double d = (40.0 - 0.3 + 2000.0 * 0.005) / 2001.0;
  EXPECT_NEAR(held, 0.3 + d, 1e-6);
  // The impact: the work 40 N.m x 0.3 rad done before the stop is absorbed within it, so
  // 2000 (p - 0.3 - 0.005)^2 / 2 <= 12 + 40 (p - 0.3): bounded, no tunnelling through the stop.
  const double pen = peak - 0.3 - 0.005;
  EXPECT_GT(peak, 0.3 + d);
  EXPECT_LE(1000.0 * pen * pen, 12.0 + 40.0 * (peak - 0.3));
  // Released: friction (2 N.m) holds the yoke against the 1 N.m/rad spring (theta < 2 rad): it comes out of
  // the stop and stops; no chatter around omega = 0.
  EXPECT_LE(sign_changes, 2);
  EXPECT_LT(std::abs(m.omega()), 1e-3);
}

TEST(FeelAdmittance, StepWithAFeelSystemIsAllocationFree) {
  FeelProfile prof = linearProfile(0.2, 0.5, 5.0, "alloc");
  prof.shaker.enabled = true;
  prof.buffet.enabled = true;
  prof.force.friction = {0.3, 0.05};
  prof.schedule.count = 2;
  prof.schedule.points[0] = {0.0, 1.0, 1.0};
  prof.schedule.points[1] = {5000.0, 3.0, 2.0};
  FeelSystem system(prof, linearProfile(1.0, 0.44, 1.0, "safe"));
  AdmittanceModel m(1e-3, {0.2, 0.5, 5.0});
  m.setForceLaw(&system);
  FeelInputs in;
  in.stall_warning = true;
  in.on_ground = false;
  in.buffet = 0.5;
  in.dynamic_pressure = 3000.0;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 2000; ++k) {
    in.flight_stamp = k * 1e-3;
    system.update(k * 1e-3, in, m.theta(), 0.1);
    m.step(0.1);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
}

}  // namespace
}  // namespace active_yoke
