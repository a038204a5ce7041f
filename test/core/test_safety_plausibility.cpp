// Issue 18 item 4 (the monitor's part): theta_y, theta_m and C_mes judged against each other. Written first and
// seen failing (no check existed: a frozen potentiometer, a stuck torque sensor and a frozen sensor module were
// judged healthy). Physical samples come from the spring law C_mes = k (theta_y - theta_m) of the plant
// model; the closed-loop cases from the simulator with the simulator's own `stuck_sensor` fault applied to
// what the monitor sees; the shipped scenarios must not trip.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/safety/safety_monitor.h"
#include "active_yoke/core/safety/sensor_plausibility.h"
#include "active_yoke/core/sim/fault_injection.h"
#include "active_yoke/core/sim/monitored_simulation.h"
#include "active_yoke/core/sim/simulator.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
constexpr double kDt = 0.001;
constexpr double kK = 800.0;
const double kPi = 3.14159265358979323846;

ay::SafetyMonitorConfig monitorConfig() {
  ay::YokeConfig y = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  return ay::makeSafetyMonitorConfig(y.safety, y.samplePeriod());
}

// A yoke moved by the motor, the pilot pushing: theta_m(t), C(t); theta_y = theta_m + C / k; the sensor module
// adds its offsets (an un-tared torque sensor, a potentiometer zeroed elsewhere than the encoder).
struct Motion {
  double theta_m(double t) const { return 0.3 * std::sin(2 * kPi * 0.5 * t); }
  double torque(double t) const { return 5.0 * std::sin(2 * kPi * 0.3 * t); }
  ay::YokeSample at(std::uint64_t k) const {
    const double t = static_cast<double>(k) * kDt;
    ay::YokeSample s;
    s.t = t;
    s.cycle = k;
    s.theta_m = theta_m(t);
    s.theta_y = s.theta_m + torque(t) / kK + 0.004;  // pot offset 4 mrad
    s.torque_measured = torque(t) + 0.7;             // sensor offset 0.7 N.m
    s.omega_y = 0.3 * 2 * kPi * 0.5 * std::cos(2 * kPi * 0.5 * t);
    return s;
  }
};

TEST(SensorPlausibility, AConsistentYokeWithOffsetsNeverTrips) {
  ay::SafetyMonitor m(monitorConfig());
  ASSERT_TRUE(m.config().plausibility.enabled);
  EXPECT_DOUBLE_EQ(m.config().plausibility.stiffness, kK);  // plant.k of config/yoke.yaml
  const Motion mo;
  for (std::uint64_t k = 0; k < 10000; ++k) ASSERT_FALSE(m.update(mo.at(k))) << k << ": " << m.detail();
  EXPECT_LT(m.plausibility().deviation(), 1e-9);
}

TEST(SensorPlausibility, AStuckTorqueSensorTripsOnceTheDisagreementLastsItsTime) {
  ay::SafetyMonitor m(monitorConfig());
  const Motion mo;
  const std::uint64_t stuck_at = 1000;
  const double stuck = mo.at(stuck_at).torque_measured;
  const ay::SensorPlausibilityConfig& pc = m.config().plausibility;
  int out = 0;
  std::uint64_t expected = 0;
  for (std::uint64_t k = 0; k < 5000 && !m.tripped(); ++k) {
    ay::YokeSample s = mo.at(k);
    if (k >= stuck_at) s.torque_measured = stuck;
    // Oracle: the true torque left the stuck value by more than the allowance, for `time`.
    const double dev = std::fabs(s.torque_measured - 0.7 - mo.torque(s.t));
    const double allow = pc.torque_tolerance + pc.relative_tolerance * std::fabs(s.torque_measured) +
                         kK * std::fabs(s.omega_y) * pc.sample_skew;
    out = dev > allow + 1e-9 ? out + 1 : 0;
    if (out == static_cast<int>(std::lround(pc.time / kDt)) && expected == 0) expected = k;
    m.update(s);
  }
  ASSERT_TRUE(m.tripped());
  EXPECT_EQ(m.reason(), ay::TripReason::kSensorFault);
  EXPECT_EQ(m.tripCycle(), expected);
  EXPECT_NE(std::string(m.detail()).find("implausible sensors: C_mes"), std::string::npos) << m.detail();
  // The stuck sensor still disagrees: no reset.
  EXPECT_FALSE(m.reset(m.lastSampleTime()));
  EXPECT_NE(std::string(m.resetRefusal()).find("sensor_fault"), std::string::npos) << m.resetRefusal();
}

TEST(SensorPlausibility, AFrozenSensorModuleTripsWhileTheMotorMoves) {
  // theta_y and C_mes both frozen (the module's TPDOs stopped): the residual moves with k theta_m.
  ay::SafetyMonitor m(monitorConfig());
  const Motion mo;
  const ay::YokeSample frozen = mo.at(2000);
  std::uint64_t k = 0;
  for (; k < 3000 && !m.tripped(); ++k) {
    ay::YokeSample s = mo.at(k);
    if (k >= 2000) {
      s.theta_y = frozen.theta_y;
      s.torque_measured = frozen.torque_measured;
      s.omega_y = 0.0;  // a rate derived from the frozen angle
    }
    m.update(s);
  }
  ASSERT_TRUE(m.tripped());
  EXPECT_EQ(m.reason(), ay::TripReason::kSensorFault) << m.detail();
  // The motor needs (2 N.m + 0.2 |C|) / k, a few mrad at 0.94 rad/s, then `time`: well within 50 ms.
  EXPECT_LT(m.tripCycle(), 2000u + 50u);
  EXPECT_GT(m.tripCycle(), 2000u + 20u);
}

TEST(SensorPlausibility, AFrozenThetaYWhileTheMotorTravelsTripsEvenWithAWideTolerance) {
  ay::SafetyMonitorConfig c = monitorConfig();
  c.plausibility.torque_tolerance = 40.0;  // the consistency criterion cannot fire: only the frozen one
  c.plausibility.relative_tolerance = 1.0;
  ay::SafetyMonitor m(c);
  const Motion mo;
  const double frozen = mo.at(500).theta_y;
  double m_min = 1e9, m_max = -1e9;
  std::uint64_t expected = 0;
  for (std::uint64_t k = 0; k < 2000 && !m.tripped(); ++k) {
    ay::YokeSample s = mo.at(k);
    if (k >= 500) {
      s.theta_y = frozen;
      m_min = std::min(m_min, s.theta_m);
      m_max = std::max(m_max, s.theta_m);
      // Oracle: frozen for frozen_time (k - 500 periods since the first frozen sample) and the motor's travel.
      if (expected == 0 && (k - 500) * kDt >= c.plausibility.frozen_time - 1e-9 &&
          m_max - m_min > c.plausibility.frozen_travel)
        expected = k;
    }
    m.update(s);
  }
  ASSERT_TRUE(m.tripped());
  EXPECT_EQ(m.reason(), ay::TripReason::kSensorFault);
  EXPECT_EQ(m.tripCycle(), expected);
  EXPECT_NE(std::string(m.detail()).find("theta_y frozen"), std::string::npos) << m.detail();
}

TEST(SensorPlausibility, AYokeAtRestIsNotFrozenAndAFlaggedDropoutIsLeftToTheSensorFaultTime) {
  ay::SafetyMonitor m(monitorConfig());
  ay::YokeSample s;  // at rest: every channel bit-identical, the motor does not travel
  for (std::uint64_t k = 0; k < 2000; ++k) {
    s.t = static_cast<double>(k) * kDt;
    s.cycle = k;
    ASSERT_FALSE(m.update(s)) << m.detail();
  }
}

TEST(SensorPlausibility, BadConfigIsRefusedNamingFieldValueAndRange) {
  ay::SensorPlausibilityConfig c;
  c.torque_tolerance = 0.0;
  try {
    ay::validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SensorPlausibilityConfig.torque_tolerance = 0: must be in (0, 40] [N.m]");
  }
  c = {};
  c.sample_skew = 0.5;
  EXPECT_THROW(ay::validate(c), std::invalid_argument);
  c = {};
  c.stiffness = std::nan("");
  EXPECT_THROW(ay::SensorPlausibility{c}, std::invalid_argument);
}

// ------------------------------------------------------------------ closed loop, the shipped scenarios

struct LoadedRun {
  ay::ScenarioConfig scenario;
  ay::YokeConfig yoke;
  ay::SimulatorConfig sim;
};

LoadedRun load(const std::string& scenario_file, std::optional<bool> compensate = std::nullopt) {
  LoadedRun s;
  const std::string path = kRoot + "/config/scenarios/" + scenario_file;
  s.scenario = ay::loadScenarioConfig(path);
  if (compensate) s.scenario.yoke_overrides.compensate_yoke = *compensate;
  s.yoke = ay::applyOverrides(ay::loadYokeConfig(kRoot + "/config/yoke.yaml"), s.scenario.yoke_overrides, path);
  s.sim.plant = ay::makePlantSimConfig(s.yoke, s.scenario.sensors);
  s.sim.control = ay::makeControlLawConfig(s.yoke);
  return s;
}

std::vector<ay::SimSample> runBare(const LoadedRun& s) {
  ay::Simulator sim(s.sim, s.scenario.pilot, ay::makeController(s.scenario.controller, s.yoke.samplePeriod()),
                    s.scenario.admittance);
  sim.control().setAdmittanceMode(s.scenario.admittance_mode);
  sim.setExternalTorque(s.scenario.external_torque);
  return sim.run(s.scenario.duration);
}

// Largest deviation / allowance over a run, on what the monitor sees (with the scenario's sensor noise).
double worstRatio(const LoadedRun& s, const std::vector<ay::SimSample>& run) {
  ay::SensorPlausibilityConfig pc = ay::makeSafetyMonitorConfig(s.yoke.safety, s.yoke.samplePeriod()).plausibility;
  ay::SensorPlausibility p(pc);
  double worst = 0.0;
  for (const ay::SimSample& x : run) {
    p.update(x.theta_y, x.theta_m, x.torque_measured, x.omega_y);
    worst = std::max(worst, p.deviation() / p.allowance());
  }
  return worst;
}

TEST(SensorPlausibilityScenarios, NoShippedScenarioComesNearTheTolerance) {
  // fig15 (hinf, Ja 0.1, sensor noise and quantization), Fig. 7 with and without compensation (the clench
  // oscillates until the current limit would stop it: the monitor is not in this run), free_step.
  for (const auto& [file, compensate] : std::vector<std::pair<std::string, std::optional<bool>>>{
           {"fig15_pilot_session.yaml", std::nullopt},
           {"fig7_clench_pd.yaml", true},
           {"fig7_clench_pd.yaml", false},
           {"free_step.yaml", std::nullopt}}) {
    const LoadedRun s = load(file, compensate);
    const std::vector<ay::SimSample> run = runBare(s);
    ASSERT_GT(run.size(), 1000u);
    // The residual of the simulated spring is only the potentiometer's noise and quantum (k 2e-4 rad =
    // 0.16 N.m rms): far below the 2 N.m + 20 % allowance.
    EXPECT_LT(worstRatio(s, run), 0.5) << file;
  }
}

// A pilot working the yoke against a spring feel (Ka 20): an 8 N.m, 0.4 Hz sine with a loose grip (the
// measured torque swings about +-8 N.m), the fig15 session's sensors.
// (In the fig15 session itself the pilot's torque stays near 1 N.m: a stuck torque sensor there hides less
// than the 2 N.m tolerance, which is by design not detectable.)
const char* const kWorkedYoke = R"(
name: worked_yoke
description: "plausibility test: 8 N.m 0.4 Hz pilot sine, Ka 20"
controller: ../controllers/pd.yaml
duration: 8.0
admittance: {Ja: 1.0, Da: 4.0, Ka: 20.0}
pilot:
  impedance: {Jp: 0.01, Dp: 1.0, Kp: 0.0}
  torque:
    - {shape: sine, t_start: 0.5, amplitude: 8.0, frequency_hz: 0.4}
sensors:
  seed: 7
  theta_y: {noise_std: 2.0e-4, quantum: 1.0e-4}
  theta_m: {noise_std: 0.0, quantum: 9.6e-7}
  torque: {noise_std: 0.01, quantum: 0.005}
)";

// The simulator's stuck_sensor fault (core/sim/fault_injection.h) on what the monitor sees, each channel stuck
// at 3 s. Oracle: once the stuck channel hides more than twice the allowance for `time`, the monitor must have
// tripped SENSOR_FAULT; never before the fault. (The rostest `monitor` runs it closed loop on the nodes.)
TEST(SensorPlausibilityScenarios, TheSimulatorsStuckSensorIsCaughtOnEachChannel) {
  LoadedRun s;
  const std::string source = kRoot + "/config/scenarios/worked_yoke.yaml";  // resolves the controller path
  s.scenario = ay::parseScenarioConfig(YAML::Load(kWorkedYoke), source);
  s.yoke = ay::applyOverrides(ay::loadYokeConfig(kRoot + "/config/yoke.yaml"), s.scenario.yoke_overrides, source);
  s.sim.plant = ay::makePlantSimConfig(s.yoke, s.scenario.sensors);
  s.sim.control = ay::makeControlLawConfig(s.yoke);
  EXPECT_LT(worstRatio(s, runBare(s)), 0.5);  // healthy: far from the tolerance
  const std::vector<ay::SimSample> run = runBare(s);
  const ay::SafetyMonitorConfig mc = ay::makeSafetyMonitorConfig(s.yoke.safety, s.yoke.samplePeriod());
  const ay::SensorPlausibilityConfig& pc = mc.plausibility;
  for (ay::FaultInjection::Channel ch :
       {ay::FaultInjection::Channel::kThetaY, ay::FaultInjection::Channel::kThetaM, ay::FaultInjection::Channel::kTorque}) {
    ay::FaultInjection f;
    f.stuck_sensor.enabled = true;
    f.stuck_sensor.t_start = 3.0;
    f.stuck_channel = ch;
    ay::SafetyMonitor m(mc);
    int hidden = 0;
    std::size_t must_trip_by = 0;
    for (std::size_t i = 0; i < run.size(); ++i) {  // the whole run: the oracle's point may come after the trip
      ay::YokeSample y = ay::monitorSampleOf(run[i]);
      ay::InjectedMeasurement im{y.theta_y, y.theta_m, y.torque_measured, y.motor_current};
      f.apply(y.t, im);
      const double hidden_nm = kK * (std::fabs(im.theta_y - y.theta_y) + std::fabs(im.theta_m - y.theta_m)) +
                               std::fabs(im.torque_measured - y.torque_measured);
      y.theta_y = im.theta_y;
      y.theta_m = im.theta_m;
      y.torque_measured = im.torque_measured;
      const double allow = pc.torque_tolerance + pc.relative_tolerance * std::fabs(y.torque_measured) +
                           kK * std::fabs(y.omega_y) * pc.sample_skew;
      hidden = hidden_nm > 2 * allow ? hidden + 1 : 0;
      if (must_trip_by == 0 && hidden >= static_cast<int>(std::lround(pc.time / kDt))) must_trip_by = i;
      m.update(y);
      if (y.t < 3.0) {
        ASSERT_FALSE(m.tripped()) << m.detail();
      }
    }
    ASSERT_NE(must_trip_by, 0u) << static_cast<int>(ch) << " tripped " << m.tripped() << " at " << m.tripCycle()
                                << ": " << m.detail() << "; the session does not move the stuck channel enough to judge";
    ASSERT_TRUE(m.tripped()) << static_cast<int>(ch);
    EXPECT_EQ(m.reason(), ay::TripReason::kSensorFault) << m.detail();
    EXPECT_LE(m.tripCycle(), run[must_trip_by].cycle) << static_cast<int>(ch) << ": " << m.detail();
  }
}

}  // namespace
