// The Tustin admittance model against the continuous Yref(s), closed-form responses and its own contract.
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/control/admittance_model.h"

namespace active_yoke {
namespace {

std::complex<double> yrefContinuous(const AdmittanceParams& p, std::complex<double> s) {
  return 1.0 / (p.Ja * s * s + p.Da * s + p.Ka);
}

// Frequency response of the model measured from its own impulse response, H(e^{jwT}) = sum h[k] e^{-jwkT}.
struct ImpulseResponse {
  std::vector<double> h;
  double T;
  // Rounding bound of the sum: a few ulps of sum |h[k]| (matters where |Yref| is tiny, near Nyquist).
  double roundingBound() const {
    double s = 0.0;
    for (double v : h) s += std::abs(v);
    return 1e-13 * s;
  }
  std::complex<double> at(double w) const {
    std::complex<double> sum = 0.0;
    for (size_t k = 0; k < h.size(); ++k) sum += h[k] * std::exp(std::complex<double>(0.0, -w * T * k));
    return sum;
  }
};

ImpulseResponse impulse(const AdmittanceParams& p, double T, double duration) {
  AdmittanceModel m(T, p);
  ImpulseResponse r{{}, T};
  const int n = static_cast<int>(duration / T);
  r.h.reserve(n);
  for (int k = 0; k < n; ++k) r.h.push_back(m.step(k == 0 ? 1.0 : 0.0));
  return r;
}

// Ja = 0.1 (the paper's target), decay rate zeta wn = Da/(2 Ja) = 2.2 1/s: 25 s truncates below e^-55.
const AdmittanceParams kPaper{0.1, 0.44, 1.0};

TEST(Admittance, LowFrequencyMatchesContinuous) {
  const double T = 1e-3;
  const ImpulseResponse r = impulse(kPaper, T, 25.0);
  for (double w : {0.1, 1.0, 3.16, 5.0, 9.9}) {
    const std::complex<double> c = yrefContinuous(kPaper, {0.0, w});
    EXPECT_LT(std::abs(r.at(w) - c) / std::abs(c), 1e-3) << "w = " << w;
  }
}

TEST(Admittance, EqualsYrefAtTheWarpedFrequency) {
  const double T = 1e-3;
  const ImpulseResponse r = impulse(kPaper, T, 25.0);
  for (double w : {0.5, 10.0, 200.0, 1000.0, 2500.0, 3100.0}) {
    const std::complex<double> c = yrefContinuous(kPaper, {0.0, (2.0 / T) * std::tan(w * T / 2.0)});
    EXPECT_LT(std::abs(r.at(w) - c), 1e-9 * std::abs(c) + r.roundingBound()) << "w = " << w;
  }
  // Near Nyquist the unwarped continuous value is far off, so the equality above is specific.
  const double w = 2500.0;
  const std::complex<double> unwarped = yrefContinuous(kPaper, {0.0, w});
  EXPECT_GT(std::abs(r.at(w) - unwarped) / std::abs(unwarped), 0.1);
}

// Unit-torque step response of 1/(J s^2 + D s + K), underdamped.
double stepResponse(const AdmittanceParams& p, double t) {
  const double wn = std::sqrt(p.Ka / p.Ja), zeta = p.Da / (2.0 * std::sqrt(p.Ka * p.Ja));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return (1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t))) /
         p.Ka;
}

TEST(Admittance, StepResponseMatchesSecondOrderClosedForm) {
  const AdmittanceParams p{1.0, 0.44, 2.0};  // wn = 1.414 rad/s, zeta = 0.156
  const double T = 1e-3, wn = std::sqrt(p.Ka / p.Ja), zeta = p.Da / (2.0 * std::sqrt(p.Ka * p.Ja));
  AdmittanceModel m(T, p);
  const int n = 60000;  // 60 s: e^{-zeta wn t} = 1.8e-6
  double peak = 0.0, max_err_at_k = 0.0, max_err_half = 0.0, max_slope = 0.0;
  std::vector<double> y(n);
  for (int k = 0; k < n; ++k) {
    y[k] = m.step(1.0);
    peak = std::max(peak, y[k]);
    max_err_at_k = std::max(max_err_at_k, std::abs(y[k] - stepResponse(p, k * T)));
    // The trapezoid sees the input as a ramp 0 -> 1 over the first sample, i.e. a step T/2 earlier; what is
    // left is the O((wn T)^2) Tustin error.
    max_err_half = std::max(max_err_half, std::abs(y[k] - stepResponse(p, (k + 0.5) * T)));
    if (k > 0) max_slope = std::max(max_slope, std::abs(y[k] - y[k - 1]) / T);
  }
  // Sample-instant comparison: bounded by the half-sample shift times the largest slope.
  EXPECT_LT(max_err_at_k, 0.5 * T * max_slope * 1.01);
  EXPECT_GT(max_err_at_k, 0.25 * T * max_slope);  // the shift is real, so the T/2 reference is the right one
  EXPECT_LT(max_err_half, 1e-5);
  const double final_value = 1.0 / p.Ka;
  EXPECT_NEAR(y.back(), final_value, 2e-6 * final_value / p.Ka * 2.0);
  const double overshoot = std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR((peak - final_value) / final_value, overshoot, 1e-5);
  // 10 %-90 % rise time, linearly interpolated, against the analytic one found by bisection.
  auto crossing_discrete = [&](double level) {
    for (int k = 1; k < n; ++k)
      if (y[k] >= level) return (k - 1 + (level - y[k - 1]) / (y[k] - y[k - 1])) * T;
    return -1.0;
  };
  auto crossing_analytic = [&](double level) {
    double lo = 0.0, hi = M_PI / (wn * std::sqrt(1.0 - zeta * zeta));  // the response rises monotonically to the peak
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (stepResponse(p, mid) < level ? lo : hi) = mid;
    }
    return lo;
  };
  const double tr_d = crossing_discrete(0.9 * final_value) - crossing_discrete(0.1 * final_value);
  const double tr_c = crossing_analytic(0.9 * final_value) - crossing_analytic(0.1 * final_value);
  EXPECT_NEAR(tr_d, tr_c, 1e-5);  // shift-invariant, so only interpolation and Tustin errors remain
}

TEST(Admittance, ZeroStiffnessGivesInertiaDampingRamp) {
  const AdmittanceParams p{0.5, 2.0, 0.0};
  const double T = 1e-3, U = 3.0, tau = p.Ja / p.Da;
  AdmittanceModel m(T, p);
  double worst = 0.0, y = 0.0;
  for (int k = 0; k < 10000; ++k) {
    y = m.step(U);
    const double t = (k + 0.5) * T;  // same half-sample shift as for the step response
    worst = std::max(worst, std::abs(y - (U / p.Da) * (t - tau * (1.0 - std::exp(-t / tau)))));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_NEAR(m.omega(), U / p.Da, 1e-9);  // terminal velocity, the ramp slope
  EXPECT_GT(y, 10.0 * U / p.Da * 0.9);     // keeps moving: no spring

  // Pure inertia: theta = U t^2 / (2 Ja) (trapezoid is exact on polynomials of degree <= 2 here).
  AdmittanceModel inertia(T, AdmittanceParams{0.5, 0.0, 0.0});
  for (int k = 0; k < 1000; ++k) y = inertia.step(U);
  const double t = 999.5 * T;
  EXPECT_NEAR(y, U * t * t / (2.0 * 0.5), 1e-6 * y);
}

TEST(Admittance, BumplessParameterChangeMidRun) {
  const double T = 1e-3;
  AdmittanceParams p{1.0, 0.44, 1.0};
  AdmittanceModel m(T, p);
  auto torque = [&](int k) { return 2.0 * std::sin(2.0 * M_PI * 1.3 * k * T) + 0.5; };
  const int k_change = 1500;
  double max_dtheta = 0.0, max_domega = 0.0, theta_prev = 0.0, omega_prev = 0.0;
  for (int k = 0; k < k_change; ++k) {
    theta_prev = m.theta();
    omega_prev = m.omega();
    m.step(torque(k));
    max_dtheta = std::max(max_dtheta, std::abs(m.theta() - theta_prev));
    max_domega = std::max(max_domega, std::abs(m.omega() - omega_prev));
  }
  // Snapshot, then switch to Ja = 0.2 and compare with a fresh model started from the same state.
  AdmittanceParams q = p;
  q.Ja = 0.2;
  AdmittanceModel fresh(T, q);
  fresh.reset(m.theta(), m.omega(), torque(k_change - 1));
  AdmittanceModel unchanged = m;
  ASSERT_TRUE(m.setParams(q));
  EXPECT_EQ(m.params().Ja, 0.2);
  EXPECT_EQ(m.theta(), fresh.theta());  // setParams itself moves nothing
  EXPECT_EQ(m.omega(), fresh.omega());

  theta_prev = m.theta();
  omega_prev = m.omega();
  m.step(torque(k_change));
  const double jump_theta = std::abs(m.theta() - theta_prev), jump_omega = std::abs(m.omega() - omega_prev);
  // The new inertia accelerates 5 times more, so compare with the normal increments under the new dynamics.
  double new_dtheta = 0.0, new_domega = 0.0;
  double diff_unchanged = 0.0;
  fresh.step(torque(k_change));
  unchanged.step(torque(k_change));
  for (int k = k_change + 1; k < k_change + 2000; ++k) {
    theta_prev = m.theta();
    omega_prev = m.omega();
    m.step(torque(k));
    fresh.step(torque(k));
    unchanged.step(torque(k));
    new_dtheta = std::max(new_dtheta, std::abs(m.theta() - theta_prev));
    new_domega = std::max(new_domega, std::abs(m.omega() - omega_prev));
    EXPECT_NEAR(m.theta(), fresh.theta(), 1e-12);
    EXPECT_NEAR(m.omega(), fresh.omega(), 1e-12);
    diff_unchanged = std::max(diff_unchanged, std::abs(m.theta() - unchanged.theta()));
  }
  EXPECT_LE(jump_theta, std::max(max_dtheta, new_dtheta));
  EXPECT_LE(jump_omega, std::max(max_domega, new_domega));
  EXPECT_GT(diff_unchanged, 0.01);  // the new dynamics did take effect
}

TEST(Admittance, MinimalModeHoldsAndResumes) {
  const double T = 1e-3;
  AdmittanceModel m(T, kPaper);
  for (int k = 0; k < 300; ++k) m.step(1.0);
  const double held = m.theta();
  ASSERT_GT(std::abs(m.omega()), 1e-3);  // it was moving
  m.setMode(AdmittanceMode::kMinimal);
  EXPECT_EQ(m.mode(), AdmittanceMode::kMinimal);
  EXPECT_EQ(m.omega(), 0.0);
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(m.step(50.0 * std::sin(0.01 * k)), held);
    EXPECT_EQ(m.omega(), 0.0);
  }
  m.setMode(AdmittanceMode::kNormal);
  AdmittanceModel fresh(T, kPaper);
  fresh.reset(held, 0.0, 50.0 * std::sin(0.01 * 499));
  for (int k = 0; k < 100; ++k) EXPECT_DOUBLE_EQ(m.step(1.0), fresh.step(1.0));
}

TEST(Admittance, NonFiniteInputCountsAsZero) {
  AdmittanceModel a(1e-3, kPaper), b(1e-3, kPaper);
  a.reset(0.1, 0.2, 0.3);
  b.reset(0.1, 0.2, 0.3);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double u : bad) EXPECT_EQ(a.step(u), b.step(0.0));
  EXPECT_TRUE(std::isfinite(a.theta()) && std::isfinite(a.omega()));
}

void expectNamed(const AdmittanceParams& p, const std::string& name) {
  const auto why = checkAdmittance(p);
  ASSERT_TRUE(why.has_value()) << name;
  EXPECT_NE(why->find(name), std::string::npos) << *why;
  EXPECT_NE(why->find('['), std::string::npos) << "no unit in: " << *why;
  EXPECT_THROW(AdmittanceModel(1e-3, p), std::invalid_argument);
  AdmittanceModel m(1e-3, kPaper);
  EXPECT_FALSE(m.setParams(p));
  EXPECT_EQ(m.params().Ja, kPaper.Ja);
  EXPECT_EQ(m.params().Da, kPaper.Da);
  EXPECT_EQ(m.params().Ka, kPaper.Ka);
}

TEST(Admittance, CheckRejectsNonPhysicalParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  expectNamed({0.0, 0.44, 1.0}, "Ja");
  expectNamed({-0.1, 0.44, 1.0}, "Ja");
  expectNamed({nan, 0.44, 1.0}, "Ja");
  expectNamed({0.1, -0.01, 1.0}, "Da");
  expectNamed({0.1, nan, 1.0}, "Da");
  expectNamed({0.1, 0.44, -1.0}, "Ka");
  expectNamed({0.1, 0.44, inf}, "Ka");
  EXPECT_FALSE(checkAdmittance({0.1, 0.0, 0.0}).has_value());
  EXPECT_FALSE(checkAdmittance(kPaper).has_value());
  const auto why = checkAdmittance({-0.1, 0.44, 1.0});
  EXPECT_NE(why->find("-0.1"), std::string::npos) << *why;  // the offending value
  EXPECT_THROW(AdmittanceModel{0.0}, std::invalid_argument);
  EXPECT_THROW(AdmittanceModel{-1e-3}, std::invalid_argument);
  EXPECT_THROW(AdmittanceModel{nan}, std::invalid_argument);
}

}  // namespace
}  // namespace active_yoke
