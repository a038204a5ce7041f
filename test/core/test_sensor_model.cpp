// Sensor model: offset and quantization exactly, noise statistics with a fixed seed.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/sim/sensor_model.h"

using namespace active_yoke;

TEST(SensorModel, IdealChannelIsIdentity) {
  SensorModel s;
  for (double v : {0.0, 1.234567, -9.87}) {
    EXPECT_EQ(s.thetaY(v), v);
    EXPECT_EQ(s.thetaM(v), v);
    EXPECT_EQ(s.torque(v), v);
  }
}

TEST(SensorModel, OffsetAndQuantizationExact) {
  SensorModelSpec spec;
  spec.theta_y.offset = 0.003;
  spec.theta_y.quantum = 0.01;
  spec.torque.offset = -0.5;
  spec.theta_m.quantum = 2.0 * M_PI / 4096;  // 12-bit resolver
  SensorModel s(spec);
  EXPECT_NEAR(s.thetaY(0.1234), 0.13, 1e-15);     // 0.1264 -> 0.13
  EXPECT_NEAR(s.thetaY(0.1214), 0.12, 1e-15);     // 0.1244 -> 0.12
  EXPECT_NEAR(s.thetaY(-0.0581), -0.06, 1e-15);   // -0.0551 -> -0.06
  EXPECT_EQ(s.torque(1.25), 0.75);
  const double q = 2.0 * M_PI / 4096;
  for (double v : {0.0001, 0.5, -1.0, 3.0}) {
    const double m = s.thetaM(v);
    EXPECT_NEAR(m / q, std::round(m / q), 1e-9);  // on a level
    EXPECT_LE(std::abs(m - v), q / 2 + 1e-15);     // the nearest one
  }
}

TEST(SensorModel, NoiseStatisticsWithFixedSeed) {
  SensorModelSpec spec;
  spec.torque.noise_std = 0.05;
  spec.torque.offset = 0.2;
  spec.seed = 42;
  SensorModel s(spec);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) {
    v[i] = s.torque(1.0) - 1.2;
    sum += v[i];
    sum2 += v[i] * v[i];
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // 5-sigma bounds: mean error sd/sqrt(n), std error about sd/sqrt(2n).
  EXPECT_NEAR(mean, 0.0, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 5 * 0.05 / std::sqrt(2.0 * n));
  // White: lag-1 correlation near 0.
  double c1 = 0.0;
  for (int i = 1; i < n; ++i) c1 += (v[i] - mean) * (v[i - 1] - mean);
  EXPECT_NEAR(c1 / (n - 1) / (sd * sd), 0.0, 5.0 / std::sqrt(n));
  // Gaussian: about 68.27 % within one sigma (binomial std 0.1 %).
  int inside = 0;
  for (double x : v) inside += std::abs(x - mean) < 0.05;
  EXPECT_NEAR(static_cast<double>(inside) / n, 0.6827, 0.006);
}

TEST(SensorModel, SameSeedSameSequenceDifferentSeedDifferent) {
  SensorModelSpec spec;
  spec.theta_y.noise_std = 1e-3;
  spec.seed = 7;
  SensorModel a(spec), b(spec);
  spec.seed = 8;
  SensorModel c(spec);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double va = a.thetaY(0.1), vb = b.thetaY(0.1), vc = c.thetaY(0.1);
    EXPECT_EQ(va, vb);
    differ += va != vc;
  }
  EXPECT_EQ(differ, 100);
  // Reseeding restarts the sequence.
  a.reseed(7);
  SensorModel fresh(a.spec());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.thetaY(0.0), fresh.thetaY(0.0));
}

TEST(SensorModel, RejectsBadSpecNamingTheField) {
  SensorModelSpec spec;
  spec.theta_m.noise_std = -0.1;
  try {
    SensorModel s(spec);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("theta_m.noise_std"), std::string::npos) << m;
    EXPECT_NE(m.find("-0.1"), std::string::npos) << m;
  }
  spec = {};
  spec.torque.quantum = NAN;
  EXPECT_THROW(SensorModel{spec}, std::invalid_argument);
  spec = {};
  spec.theta_y.offset = INFINITY;
  EXPECT_THROW(SensorModel{spec}, std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
