// core/identify against independent references: the multisine's spectrum (Parseval, the DFT's lines), the
// periodic FRF of a known discrete filter in open and closed loop (its closed-form response), the sampled
// two-mass model against the continuous one at low frequency, the fit recovering known parameters and its
// intervals covering the truth at the stated rate, the static ramp regression, the validation measures.
#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/identify/excitation.h"
#include "active_yoke/core/identify/frf.h"
#include "active_yoke/core/identify/static_fit.h"
#include "active_yoke/core/identify/two_mass_fit.h"
#include "active_yoke/core/identify/validation.h"

namespace ay = active_yoke;
using cd = std::complex<double>;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Multisine, ExcitesExactlyItsLinesWithTheRequestedPeakAndParsevalRms) {
  ay::MultisineSpec s;
  s.seed = 3;
  const ay::Multisine m = ay::designMultisine(s);
  ASSERT_EQ(m.samples_per_period, 1000);
  EXPECT_EQ(m.bins.front(), 1);
  EXPECT_EQ(m.bins.back(), 200);
  for (std::size_t i = 1; i < m.bins.size(); ++i) EXPECT_GT(m.bins[i], m.bins[i - 1]);
  double peak = 0.0;
  for (double v : m.signal) peak = std::max(peak, std::abs(v));
  EXPECT_NEAR(peak, s.peak, 1e-12);
  // Parseval for a sum of L cosines of amplitude A: RMS = A sqrt(L / 2).
  EXPECT_NEAR(m.rms, m.amplitude[0] * std::sqrt(m.bins.size() / 2.0), 1e-9);
  // Its DFT: A N / 2 at each line, nothing elsewhere.
  std::vector<int> all;
  for (int b = 1; b < 500; ++b) all.push_back(b);
  const std::vector<cd> X = ay::dftAtBins(m.signal.data(), m.samples_per_period, all);
  std::size_t line = 0;
  for (int b = 1; b < 500; ++b) {
    const double mag = std::abs(X[static_cast<std::size_t>(b - 1)]);
    if (line < m.bins.size() && m.bins[line] == b) {
      EXPECT_NEAR(mag, m.amplitude[0] * 500.0, 1e-9) << b;
      EXPECT_NEAR(std::arg(X[static_cast<std::size_t>(b - 1)]), std::remainder(m.phase[line], 2 * M_PI), 1e-9);
      ++line;
    } else {
      EXPECT_LT(mag, 1e-9) << b;
    }
  }
  // Periodic by construction and deterministic for a seed; another seed, other phases.
  EXPECT_EQ(m.at(17), m.at(1017));
  EXPECT_EQ(ay::designMultisine(s).signal, m.signal);
  s.seed = 4;
  EXPECT_NE(ay::designMultisine(s).signal, m.signal);
}

TEST(Multisine, RefusesABadSpecNamingTheField) {
  ay::MultisineSpec s;
  s.f_max_hz = 600.0;
  EXPECT_NE(errorOf([&] { ay::designMultisine(s); }).find("excitation.f_max_hz = 600"), std::string::npos);
  s = {};
  s.peak = 40.0;  // RMS ~ 40 / 3 > 10 N.m
  const std::string e = errorOf([&] { ay::designMultisine(s); });
  EXPECT_NE(e.find("excitation.peak = 40"), std::string::npos) << e;
  EXPECT_NE(e.find("rms_max"), std::string::npos) << e;
}

TEST(TriangleRamp, RunsBothWaysBetweenThePeaks) {
  const std::vector<double> u = ay::triangleRamp(1000.0, 2.0, 0.5, 2);
  ASSERT_EQ(u.size(), 4001u);
  EXPECT_DOUBLE_EQ(u[0], 0.0);
  EXPECT_DOUBLE_EQ(u[500], 2.0);
  EXPECT_DOUBLE_EQ(u[1500], -2.0);
  EXPECT_DOUBLE_EQ(u[2500], 2.0);
  EXPECT_DOUBLE_EQ(u.back(), 0.0);
  EXPECT_NE(errorOf([] { ay::triangleRamp(1000.0, -1.0, 0.5, 1); }).find("ramp_amplitude"), std::string::npos);
}

namespace {

// A known discrete filter H(z) = b0 z^-1 / (1 - a1 z^-1 - a2 z^-2) (a lightly damped resonance at 0.05 fs).
struct Filter {
  double a1, a2, b0;
  double y1 = 0, y2 = 0, u1 = 0;
  Filter() {
    const double r = 0.97, th = 2 * M_PI * 0.05;
    a1 = 2 * r * std::cos(th);
    a2 = -r * r;
    b0 = 0.1;
  }
  double step(double u) {
    const double y = a1 * y1 + a2 * y2 + b0 * u1;
    y2 = y1;
    y1 = y;
    u1 = u;
    return y;
  }
  cd response(double omega, double T) const {
    const cd zi = std::exp(cd(0, -omega * T));
    return b0 * zi / (1.0 - a1 * zi - a2 * zi * zi);
  }
};

// R realizations of P periods through the filter, with output noise; `feedback` closes u = r - K y_measured.
std::vector<ay::PeriodicRecord> filterRecords(int R, int P, double noise, double feedback, std::uint64_t seed,
                                              std::vector<int>* bins) {
  ay::MultisineSpec s;
  s.f_max_hz = 300.0;
  s.peak = 1.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  Filter h;
  std::vector<ay::PeriodicRecord> recs;
  for (int r = 0; r < R; ++r) {
    s.seed = seed * 100 + static_cast<std::uint64_t>(r);
    const ay::Multisine m = ay::designMultisine(s);
    *bins = m.bins;
    ay::PeriodicRecord rec;
    rec.y.resize(1);
    double y_meas = 0.0;
    for (int k = 0; k < P * m.samples_per_period; ++k) {
      const double u = m.at(static_cast<std::uint64_t>(k)) - feedback * y_meas;
      const double y = h.step(u);
      y_meas = y + noise * n01(rng);
      rec.r.push_back(m.at(static_cast<std::uint64_t>(k)));
      rec.u.push_back(u);
      rec.y[0].push_back(y_meas);
    }
    recs.push_back(std::move(rec));
  }
  return recs;
}

double coverage(const ay::FrfEstimate& e, const Filter& h, double T, double* worst_rel) {
  int inside = 0;
  *worst_rel = 0.0;
  for (std::size_t l = 0; l < e.omega.size(); ++l) {
    const cd truth = h.response(e.omega[l], T);
    const double err = std::abs(e.channels[0].G[l] - truth);
    inside += err <= e.channels[0].bound95(l) ? 1 : 0;
    *worst_rel = std::max(*worst_rel, err / std::abs(truth));
  }
  return static_cast<double>(inside) / e.omega.size();
}

}  // namespace

TEST(PeriodicFrf, RecoversAKnownFilterWithinItsBoundsOpenLoop) {
  std::vector<int> bins;
  const auto recs = filterRecords(6, 5, 0.01, 0.0, 1, &bins);
  const ay::FrfEstimate e = ay::estimatePeriodicFrf(recs, bins, 1000, 1000.0, 1);
  EXPECT_EQ(e.realizations, 6);
  EXPECT_EQ(e.periods_used, 4);
  double worst = 0.0;
  const double cov = coverage(e, Filter{}, 1e-3, &worst);
  EXPECT_GE(cov, 0.85);   // 95 % bounds: about 95 % of the lines (a few may fall out by chance)
  EXPECT_LT(worst, 0.05);
  for (double c : e.channels[0].coherence) EXPECT_GT(c, 0.9);
  // Noise-free and linear: exact.
  const auto clean = filterRecords(3, 3, 0.0, 0.0, 2, &bins);
  const ay::FrfEstimate ec = ay::estimatePeriodicFrf(clean, bins, 1000, 1000.0, 1);
  for (std::size_t l = 0; l < ec.omega.size(); ++l) {
    EXPECT_NEAR(std::abs(ec.channels[0].G[l] - Filter{}.response(ec.omega[l], 1e-3)), 0.0,
                1e-6 * std::abs(Filter{}.response(ec.omega[l], 1e-3)));
  }
}

TEST(PeriodicFrf, ClosedLoopWithTheExcitationAsReferenceIsUnbiasedWhereYuOverUuIsNot) {
  // Output noise fed back through u = r - K y: S_yu / S_uu is biased toward -1/K, S_yr / S_ur is not.
  std::vector<int> bins;
  const auto recs = filterRecords(8, 5, 0.3, 0.5, 3, &bins);
  const ay::FrfEstimate e = ay::estimatePeriodicFrf(recs, bins, 1000, 1000.0, 1);
  double worst = 0.0;
  EXPECT_GE(coverage(e, Filter{}, 1e-3, &worst), 0.85);
  // The naive open-loop H1 = sum Y U* / sum |U|^2 over periods is pulled toward -1/K on lines with low |H|.
  Filter h;
  int naive_outside = 0;
  for (std::size_t l = 0; l < bins.size(); ++l) {
    cd syu = 0.0;
    double suu = 0.0;
    for (const auto& rec : recs) {
      for (int p = 1; p < 5; ++p) {
        const auto U = ay::dftAtBins(rec.u.data() + p * 1000, 1000, {bins[l]});
        const auto Y = ay::dftAtBins(rec.y[0].data() + p * 1000, 1000, {bins[l]});
        syu += Y[0] * std::conj(U[0]);
        suu += std::norm(U[0]);
      }
    }
    const cd naive = syu / suu;
    naive_outside += std::abs(naive - h.response(e.omega[l], 1e-3)) > e.channels[0].bound95(l) ? 1 : 0;
  }
  EXPECT_GT(naive_outside, static_cast<int>(bins.size() / 4));  // the reference matters
}

TEST(PeriodicFrf, RefusesInconsistentRecords) {
  std::vector<int> bins;
  auto recs = filterRecords(2, 2, 0.0, 0.0, 4, &bins);
  recs[1].u.pop_back();
  EXPECT_NE(errorOf([&] { ay::estimatePeriodicFrf(recs, bins, 1000, 1000.0, 1); }).find("record 1"), std::string::npos);
  recs = filterRecords(1, 1, 0.0, 0.0, 4, &bins);
  EXPECT_NE(errorOf([&] { ay::estimatePeriodicFrf(recs, bins, 1000, 1000.0, 1); }).find("no period left"), std::string::npos);
  EXPECT_NE(errorOf([&] { ay::estimatePeriodicFrf(recs, {600}, 1000, 1000.0, 0); }).find("bin 600"), std::string::npos);
}

TEST(TwoMassModel, SampledResponseMatchesTheContinuousOneAtLowFrequencyAndTheDcGains) {
  ay::TwoMassParams p;  // the shipped plant
  const double T = 1e-3;
  // Blocked: G(s) = gain / (Jm s^2 + f s + k), the ZOH + one-sample delay adds a lag of 1.5 T at low frequency.
  for (double w : {0.5, 2.0, 10.0}) {
    const cd s(0.0, w);
    const cd cont = p.gain / (p.Jm * s * s + p.f * s + p.k) * std::exp(-s * 1.5 * T);
    const cd disc = ay::twoMassResponse(p, ay::IdentSetup::kBlocked, ay::IdentOutput::kThetaM, w, T, 1);
    EXPECT_LT(std::abs(disc - cont) / std::abs(cont), 1e-4 * (1 + w * w)) << w;
    // C_mes = -k theta_m.
    EXPECT_NEAR(std::abs(ay::twoMassResponse(p, ay::IdentSetup::kBlocked, ay::IdentOutput::kTorque, w, T, 1) + p.k * disc), 0.0,
                1e-9 * p.k * std::abs(disc));
  }
  // Free: a rigid body at low frequency, theta / u = gain / ((Jm + Jy) s^2), C_mes / u = -Jy / (Jm + Jy).
  const double w = 0.3;
  const cd s(0.0, w);
  const cd rigid = 1.0 / ((p.Jm + p.Jy) * s * s);
  EXPECT_LT(std::abs(ay::twoMassResponse(p, ay::IdentSetup::kFree, ay::IdentOutput::kThetaY, w, T, 1) - rigid) / std::abs(rigid), 1e-2);
  EXPECT_NEAR(std::real(ay::twoMassResponse(p, ay::IdentSetup::kFree, ay::IdentOutput::kTorque, w, T, 1)),
              -p.Jy / (p.Jm + p.Jy), 1e-3);
  EXPECT_THROW(ay::twoMassResponse(p, ay::IdentSetup::kBlocked, ay::IdentOutput::kThetaY, w, T, 1), std::invalid_argument);
}

namespace {

std::vector<ay::FrfData> syntheticData(const ay::TwoMassParams& truth, double rel_noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  std::vector<double> omega;
  for (int b = 1; b <= 200; b += (b < 30 ? 1 : 7)) omega.push_back(2 * M_PI * b);
  std::vector<ay::FrfData> data;
  const std::pair<ay::IdentSetup, ay::IdentOutput> sets[] = {
      {ay::IdentSetup::kFree, ay::IdentOutput::kThetaY}, {ay::IdentSetup::kFree, ay::IdentOutput::kThetaM},
      {ay::IdentSetup::kFree, ay::IdentOutput::kTorque}, {ay::IdentSetup::kBlocked, ay::IdentOutput::kThetaM},
      {ay::IdentSetup::kBlocked, ay::IdentOutput::kTorque}};
  for (const auto& so : sets) {
    ay::FrfData d;
    d.setup = so.first;
    d.output = so.second;
    d.omega = omega;
    for (double w : omega) {
      const cd g = ay::twoMassResponse(truth, so.first, so.second, w, 1e-3, 1);
      const double sigma = rel_noise * std::abs(g);
      d.sigma.push_back(rel_noise > 0 ? sigma : 1e-6 * std::abs(g));
      d.G.push_back(g + sigma / std::sqrt(2.0) * cd(n01(rng), n01(rng)));
    }
    data.push_back(std::move(d));
  }
  return data;
}

ay::TwoMassParams issueTruth() {
  ay::TwoMassParams t;
  t.k = 650;
  t.f = 3.1;
  t.Jm = 0.19;
  t.Jy = 0.036;
  t.gain = 1.04;
  t.b_free = 0.3;
  t.b_blocked = 0.5;
  return t;
}

}  // namespace

TEST(TwoMassFit, RecoversTheParametersOfNoiseFreeResponsesFromTheConfiguredStart) {
  const ay::TwoMassParams truth = issueTruth();
  ay::TwoMassFitOptions o;
  const ay::TwoMassFit fit = ay::fitTwoMass(syntheticData(truth, 0.0, 1), ay::TwoMassParams{}, o);
  EXPECT_TRUE(fit.converged) << fit.report;
  const auto t = truth.array(), p = fit.params.array();
  for (int i = 0; i < ay::TwoMassParams::kCount; ++i) {
    EXPECT_NEAR(p[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(i)], 1e-5 * std::max(1.0, t[static_cast<std::size_t>(i)]))
        << ay::TwoMassParams::name(i);
  }
}

TEST(TwoMassFit, NinetyFivePercentIntervalsCoverTheTruthAtAboutTheirRate) {
  // Complex Gaussian errors of known sigma: each interval must hold the truth in ~95 % of the seeds.
  const ay::TwoMassParams truth = issueTruth();
  const int seeds = 40;
  std::array<int, ay::TwoMassParams::kCount> inside{};
  for (int s = 0; s < seeds; ++s) {
    const ay::TwoMassFit fit = ay::fitTwoMass(syntheticData(truth, 0.02, 100 + s), ay::TwoMassParams{}, {});
    ASSERT_TRUE(fit.covariance_ok);
    EXPECT_NEAR(fit.reduced_chi2, 1.0, 0.25);
    const auto t = truth.array();
    for (int i = 0; i < ay::TwoMassParams::kCount; ++i) {
      const auto& iv = fit.interval95[static_cast<std::size_t>(i)];
      inside[static_cast<std::size_t>(i)] += (iv[0] <= t[static_cast<std::size_t>(i)] && t[static_cast<std::size_t>(i)] <= iv[1]) ? 1 : 0;
    }
  }
  for (int i = 0; i < ay::TwoMassParams::kCount; ++i) {
    // Binomial(40, 0.95): 34 or more in 99.4 % of runs; a grossly wrong covariance (x2 too small) gives ~27.
    EXPECT_GE(inside[static_cast<std::size_t>(i)], 34) << ay::TwoMassParams::name(i);
  }
}

TEST(TwoMassFit, BlockedDataAloneFixesTheFreeYokeTerms) {
  const ay::TwoMassParams truth = issueTruth();
  auto data = syntheticData(truth, 0.0, 1);
  data.erase(data.begin(), data.begin() + 3);  // blocked only
  ay::TwoMassParams start;
  const ay::TwoMassFit fit = ay::fitTwoMass(data, start, {});
  EXPECT_FALSE(fit.fitted[3]);  // Jy
  EXPECT_FALSE(fit.fitted[6]);  // b_blocked: only f + b_blocked is seen
  EXPECT_NEAR(fit.params.k, truth.k, 1e-3 * truth.k);
  EXPECT_NEAR(fit.params.Jm, truth.Jm, 1e-3 * truth.Jm);
  EXPECT_NEAR(fit.params.f, truth.f + truth.b_blocked, 1e-3);
  EXPECT_DOUBLE_EQ(fit.params.Jy, start.Jy);
}

TEST(StaticFit, RecoversGainCoulombAndOffsetFromARampAndItsIntervalsCover) {
  const double g = 1.04, Fc = 0.15, off = 0.05, f = 3.1, k = 650.0;
  auto make = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01;
    ay::StaticFitInput in;
    const std::vector<double> ramp = ay::triangleRamp(1000.0, 8.0, 1.0, 2);
    double theta = 0.0;
    for (std::size_t i = 0; i < ramp.size(); ++i) {
      const double ua = i >= 2 ? 0.5 * (ramp[i - 1] + ramp[i - 2]) : 0.0;  // the held staircase, centred
      const double du = i >= 2 ? ramp[i - 1] - ramp[i - 2] : 0.0;
      const double w = g * du * 1000.0 / k;  // quasi-static motor speed
      const double s = du > 0 ? 1.0 : (du < 0 ? -1.0 : 0.0);
      theta += w * 1e-3;
      in.u.push_back(ramp[i]);
      in.theta_m.push_back(theta);
      in.c_mes.push_back(-g * ua + Fc * s + f * w + off + 0.01 * n01(rng));
    }
    in.f = f;
    in.batches = 2;
    return in;
  };
  const std::array<double, 3> truth = {g, Fc, off};
  std::array<int, 3> inside{};
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed) {
    const ay::StaticFit fit = ay::fitStaticTerms(make(5 + seed));
    EXPECT_NEAR(fit.gain, g, 1e-3);
    EXPECT_NEAR(fit.coulomb, Fc, 2e-3);
    EXPECT_NEAR(fit.offset, off, 2e-3);
    EXPECT_NEAR(fit.residual_rms, 0.01, 0.002);
    for (int i = 0; i < 3; ++i) {
      const auto& iv = fit.interval95[static_cast<std::size_t>(i)];
      inside[static_cast<std::size_t>(i)] += (iv[0] <= truth[static_cast<std::size_t>(i)] && truth[static_cast<std::size_t>(i)] <= iv[1]);
    }
  }
  for (int i = 0; i < 3; ++i) EXPECT_GE(inside[static_cast<std::size_t>(i)], 16) << i;  // Binomial(20, 0.95) >= 16: 99.7 %
  // One direction only: refused.
  ay::StaticFitInput in = make(1);
  for (std::size_t i = 0; i < in.u.size(); ++i) in.u[i] = 1e-3 * i;
  EXPECT_NE(errorOf([&] { ay::fitStaticTerms(in); }).find("both ways"), std::string::npos);
}

TEST(Validation, FitPercentVafAndThePeriodicResponseOfADelay) {
  const std::vector<double> y = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(ay::fitPercent(y, y), 100.0);
  EXPECT_DOUBLE_EQ(ay::fitPercent(y, {2.5, 2.5, 2.5, 2.5}), 0.0);  // the mean explains nothing
  EXPECT_NEAR(ay::varianceAccountedFor(y, {2, 3, 4, 5}), 100.0, 1e-12);  // an offset is not variance
  // G = z^-1: the periodic response is the input shifted by one sample (circularly), plus the DC set.
  std::vector<double> u(16);
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::sin(2 * M_PI * 3 * i / 16.0) + 0.5 * std::cos(2 * M_PI * 5 * i / 16.0);
  const auto yhat = ay::periodicResponse([](double w) { return std::exp(cd(0, -w * 1e-3)); }, u, 1000.0, 0.25);
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(yhat[i], u[(i + 15) % 16] + 0.25, 1e-12);
  const auto avg = ay::periodAverage({1, 2, 3, 5, 6, 7}, 3, 0);
  EXPECT_EQ(avg, (std::vector<double>{3, 4, 5}));
}
