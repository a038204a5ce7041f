// The safety monitor in the simulated loop: the Fig. 7 clench (PD, Ja = 0.1) trips it and the drive cut is
// exact; the shipped scenarios that should stay healthy do not trip; without a trip (or without the monitor)
// the run is bit-for-bit the bare Simulator's. The saturation and oscillation verdicts against brute-force
// counts and synthetic signals.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/sim/monitored_simulation.h"
#include "active_yoke/core/sim/simulator.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
const double kPi = 3.14159265358979323846;

struct LoadedRun {
  ay::ScenarioConfig scenario;
  ay::YokeConfig yoke;
  ay::SimulatorConfig sim;
};

// compensate: yoke compensation forced on/off (as yoke_sim --compensate-yoke); unset = the scenario's setting.
LoadedRun load(const std::string& scenario_file, const std::string& controller_file = "",
               std::optional<bool> compensate = std::nullopt) {
  LoadedRun s;
  const std::string path = kRoot + "/config/scenarios/" + scenario_file;
  s.scenario = ay::loadScenarioConfig(path);
  if (!controller_file.empty()) {
    s.scenario.controller = ay::loadControllerConfig(kRoot + "/config/controllers/" + controller_file);
  }
  if (compensate) s.scenario.yoke_overrides.compensate_yoke = *compensate;
  s.yoke = ay::applyOverrides(ay::loadYokeConfig(kRoot + "/config/yoke.yaml"), s.scenario.yoke_overrides, path);
  s.sim.plant = ay::makePlantSimConfig(s.yoke, s.scenario.sensors);
  s.sim.control = ay::makeControlLawConfig(s.yoke);
  return s;
}

std::unique_ptr<ay::Simulator> makeSim(const LoadedRun& s) {
  auto sim = std::make_unique<ay::Simulator>(s.sim, s.scenario.pilot,
                                             ay::makeController(s.scenario.controller, s.yoke.samplePeriod()),
                                             s.scenario.admittance);
  sim->control().setAdmittanceMode(s.scenario.admittance_mode);
  sim->setExternalTorque(s.scenario.external_torque);
  return sim;
}

ay::MonitoredRun runMonitored(const LoadedRun& s, bool enabled, bool stop_on_trip = false) {
  auto sim = makeSim(s);
  ay::MonitoredSimConfig mc;
  mc.monitor_enabled = enabled;
  mc.stop_on_trip = stop_on_trip;
  mc.monitor = ay::makeSafetyMonitorConfig(s.yoke.safety, s.yoke.samplePeriod());
  ay::MonitoredSimulation m(*sim, mc);
  return m.run(s.scenario.duration);
}

// Bitwise comparison of every logged field.
void expectSameSamples(const std::vector<ay::SimSample>& a, const std::vector<ay::SimSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const ay::SimSample &x = a[i], &y = b[i];
    const bool same = x.t == y.t && x.cycle == y.cycle && x.theta_y == y.theta_y && x.theta_m == y.theta_m &&
                      x.theta_ref == y.theta_ref && x.torque_measured == y.torque_measured &&
                      x.torque_command == y.torque_command && x.torque_applied == y.torque_applied &&
                      x.motor_current == y.motor_current && x.pilot_torque == y.pilot_torque &&
                      x.saturated == y.saturated && x.omega_y == y.omega_y;
    ASSERT_TRUE(same) << "first difference at sample " << i << " (t = " << x.t << " s)";
  }
}

// Longest stretch of consecutive samples in [0, end) with |i| > limit, counted directly.
std::size_t longestOverLimit(const std::vector<ay::SimSample>& s, std::size_t end, double limit) {
  std::size_t run = 0, longest = 0;
  for (std::size_t i = 0; i < end && i < s.size(); ++i) {
    run = std::abs(s[i].motor_current) > limit ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

// ---------------------------------------------------------------- Fig. 7: PD, Ja = 0.1, clench

TEST(MonitoredFig7, TheClenchTripsTheMonitorAndTheCutIsExact) {
  const LoadedRun s = load("fig7_clench_pd.yaml");
  ASSERT_DOUBLE_EQ(s.scenario.admittance.Ja, 0.1);
  const double clench_t = s.scenario.pilot.impedance.events().at(0).t_start;
  const ay::MonitoredRun r = runMonitored(s, true);

  ASSERT_TRUE(r.trip.tripped);
  EXPECT_TRUE(r.trip.reason == ay::TripReason::kPeakCurrent || r.trip.reason == ay::TripReason::kInstability)
      << ay::tripReasonName(r.trip.reason) << ": " << r.trip.detail;
  EXPECT_GE(r.trip.time, clench_t) << "tripped before the pilot clenched: " << r.trip.detail;
  ASSERT_LT(r.trip.index, r.samples.size());
  EXPECT_EQ(r.samples[r.trip.index].cycle, r.trip.cycle);
  EXPECT_FALSE(r.trip.detail.empty());
  // The run goes on to the scenario's end after the cut.
  EXPECT_EQ(r.samples.size(), static_cast<std::size_t>(std::llround(s.scenario.duration * s.yoke.rate_hz)));

  // Before (and including) the trip the current never stays above the peak limit for longer than the
  // tolerance + 1 sample; a peak trip happens exactly when that run reaches tolerance + 1 samples.
  const double T = s.yoke.samplePeriod();
  const auto tolerance = static_cast<std::size_t>(std::floor(s.yoke.safety.peak_tolerance_time / T + 1e-9));
  EXPECT_LE(longestOverLimit(r.samples, r.trip.index + 1, s.yoke.safety.peak_current), tolerance + 1);
  if (r.trip.reason == ay::TripReason::kPeakCurrent) {
    for (std::size_t i = r.trip.index - tolerance; i <= r.trip.index; ++i) {
      EXPECT_GT(std::abs(r.samples[i].motor_current), s.yoke.safety.peak_current) << "sample " << i;
    }
  }
  // After the trip the applied torque is exactly 0 and the law is stopped (no command either).
  for (std::size_t i = r.trip.index + 1; i < r.samples.size(); ++i) {
    ASSERT_EQ(r.samples[i].torque_applied, 0.0) << "t = " << r.samples[i].t;
    ASSERT_EQ(r.samples[i].motor_current, 0.0) << "t = " << r.samples[i].t;
    ASSERT_EQ(r.samples[i].torque_command, 0.0) << "t = " << r.samples[i].t;
  }
  // The torque acting over the trip period itself was the loop's (non-zero: it was saturating).
  EXPECT_NE(r.samples[r.trip.index].torque_applied, 0.0);

  // Verdict on the controlled part: the run up to the trip saturated for longer than the peak tolerance
  // (the clamp's 2 A is above the 1.8 A limit, so any trip on peak current comes from >= 21 saturated or
  // nearly saturated samples).
  ay::OscillationVerdictConfig vc;
  vc.detector = ay::makeSafetyMonitorConfig(s.yoke.safety, T).oscillation;
  const ay::OscillationVerdict before_cut = ay::judgeOscillation(r.samples, r.trip.index + 1, vc);
  EXPECT_EQ(before_cut.samples_judged, r.trip.index + 1);
  // The 4.6 Hz clench mode lies inside the shipped detector band (test_detector_band): the verdict's own
  // detector, fed the same samples, fires at the trip sample; with a band that missed it, the growing C_m
  // swings would be what shows the loop was oscillating before the cut.
  EXPECT_TRUE(before_cut.oscillating);
  if (r.trip.reason == ay::TripReason::kInstability) {
    EXPECT_TRUE(before_cut.detector_tripped);
    EXPECT_DOUBLE_EQ(before_cut.detector_time, r.trip.time);
  } else {
    EXPECT_TRUE(before_cut.growing_swings);
    EXPECT_GE(before_cut.swings_time, clench_t);
  }
}

TEST(MonitoredFig7, WithoutTheMonitorTheLoopSitsAtTheClampAndIsJudgedOscillating) {
  const LoadedRun s = load("fig7_clench_pd.yaml");
  const ay::MonitoredRun r = runMonitored(s, false);
  EXPECT_FALSE(r.trip.tripped);
  const ay::SaturationStats sat = ay::saturationStats(r.samples, s.yoke.samplePeriod());
  const double clench_t = s.scenario.pilot.impedance.events().at(0).t_start;
  EXPECT_GT(sat.longest_run, 0.1) << "the Fig. 7 loop should sit at the torque clamp";
  EXPECT_GE(sat.longest_run_start, clench_t);
  ay::OscillationVerdictConfig vc;
  vc.detector = ay::makeSafetyMonitorConfig(s.yoke.safety, s.yoke.samplePeriod()).oscillation;
  const ay::OscillationVerdict v = ay::judgeOscillation(r.samples, r.samples.size(), vc);
  EXPECT_TRUE(v.oscillating);
  // and the old criterion alone does not see it
  EXPECT_FALSE(ay::summarize(r.samples, NAN, s.sim.divergence_bound_rad).diverged);
}

TEST(MonitoredFig7, StopOnTripEndsTheRunWithTheTripSample) {
  const LoadedRun s = load("fig7_clench_pd.yaml");
  const ay::MonitoredRun full = runMonitored(s, true);
  const ay::MonitoredRun cut = runMonitored(s, true, true);
  ASSERT_TRUE(cut.trip.tripped);
  EXPECT_EQ(cut.samples.size(), cut.trip.index + 1);
  EXPECT_EQ(cut.trip.cycle, full.trip.cycle);
  // Identical up to the trip.
  std::vector<ay::SimSample> head(full.samples.begin(), full.samples.begin() + static_cast<long>(cut.samples.size()));
  expectSameSamples(cut.samples, head);
}

// ---------------------------------------------------------------- runs that must not trip

TEST(MonitoredScenarios, FreeStepDoesNotTripAndIsBitIdenticalToTheBareSimulator) {
  const LoadedRun s = load("free_step.yaml");
  const ay::MonitoredRun r = runMonitored(s, true);
  EXPECT_FALSE(r.trip.tripped) << ay::tripReasonName(r.trip.reason) << ": " << r.trip.detail;
  auto bare = makeSim(s);
  expectSameSamples(r.samples, bare->run(s.scenario.duration));
}

void expectFig15DoesNotTrip(const std::string& controller_file, std::optional<bool> compensate = std::nullopt) {
  const LoadedRun s = load("fig15_pilot_session.yaml", controller_file, compensate);
  const ay::MonitoredRun r = runMonitored(s, true);
  EXPECT_FALSE(r.trip.tripped) << controller_file << ": t = " << r.trip.time << " s, "
                               << ay::tripReasonName(r.trip.reason) << ": " << r.trip.detail;
  ay::OscillationVerdictConfig vc;
  vc.detector = ay::makeSafetyMonitorConfig(s.yoke.safety, s.yoke.samplePeriod()).oscillation;
  EXPECT_FALSE(ay::judgeOscillation(r.samples, r.samples.size(), vc).oscillating) << controller_file;
}

// Eq. (5) as printed is the paper's controller: run in the paper's setting (no yoke compensation). With the
// compensation it peaks at the current limit near the end of the session (14.1 s), one more reason not to use it.
TEST(MonitoredScenarios, Fig15WithThePrintedHinfControllerDoesNotTripUncompensated) {
  expectFig15DoesNotTrip("hinf_paper.yaml", false);
}

// The shipped H-inf (felt objective) with the shipped compensation, as the scenario runs it; and the
// mixed-sensitivity design both ways.
TEST(MonitoredScenarios, Fig15WithTheSynthesizedHinfControllerDoesNotTrip) { expectFig15DoesNotTrip("hinf.yaml"); }
TEST(MonitoredScenarios, Fig15WithTheMixedSensitivityHinfDoesNotTripEitherWay) {
  expectFig15DoesNotTrip("hinf_mixsens.yaml", true);
  expectFig15DoesNotTrip("hinf_mixsens.yaml", false);
}

// The same session with the PD inner loop, uncompensated (the paper's setting), is the Fig. 7 story again
// (clench at 5 s instead of 7.5 s); with the yoke compensated (the scenario's shipped setting) the PD rides through.
TEST(MonitoredScenarios, Fig15SessionWithThePdLoopTripsAfterTheClenchOnlyUncompensated) {
  const LoadedRun s = load("fig15_pilot_session.yaml", "pd.yaml", false);
  const ay::MonitoredRun r = runMonitored(s, true);
  ASSERT_TRUE(r.trip.tripped);
  EXPECT_GE(r.trip.time, s.scenario.pilot.impedance.events().at(0).t_start) << r.trip.detail;
  const LoadedRun c = load("fig15_pilot_session.yaml", "pd.yaml");
  ASSERT_TRUE(c.yoke.compensate_yoke);
  const ay::MonitoredRun rc = runMonitored(c, true);
  EXPECT_FALSE(rc.trip.tripped) << "t = " << rc.trip.time << " s: " << rc.trip.detail;
}

// The shipped H-inf was designed for the compensated loop: in the Fig. 7 scenario (uncompensated) it oscillates
// with the relaxed hand before the clench (the analysis: growth 1.46 1/s at 4.1 Hz) and the monitor cuts it.
TEST(MonitoredScenarios, Fig7ScenarioWithTheShippedHinfTripsBeforeTheClench) {
  const LoadedRun s = load("fig7_clench_pd.yaml", "hinf.yaml");
  ASSERT_FALSE(s.yoke.compensate_yoke);
  const ay::MonitoredRun r = runMonitored(s, true);
  ASSERT_TRUE(r.trip.tripped);
  EXPECT_LT(r.trip.time, s.scenario.pilot.impedance.events().at(0).t_start) << r.trip.detail;
}

TEST(MonitoredScenarios, NoMonitorIsBitIdenticalToTheBareSimulatorEvenWhereTheMonitorWouldTrip) {
  const LoadedRun s = load("fig7_clench_pd.yaml");
  const ay::MonitoredRun r = runMonitored(s, false);
  auto bare = makeSim(s);
  expectSameSamples(r.samples, bare->run(s.scenario.duration));
}

// ---------------------------------------------------------------- the drive cut with other command delays

// Free yoke, PD, a 1 N.m step at the admittance input from t = 0: the commands are non-zero from the start.
std::vector<ay::SimSample> cutAt(int command_delay, std::size_t cut_cycle, std::size_t total) {
  LoadedRun s = load("free_step.yaml");
  s.sim.plant.command_delay = command_delay;
  s.sim.control.fade_in_time = 0.0;
  auto sim = makeSim(s);
  ay::TorqueComponent c;
  c.shape = ay::TorqueShape::kStep;
  c.amplitude = 1.0;  // [N.m] from t = 0
  sim->setExternalTorque(ay::PilotTorqueProfile({c}));
  std::vector<ay::SimSample> out;
  for (std::size_t k = 0; k < total; ++k) {
    out.push_back(sim->beginCycle());
    if (k == cut_cycle) sim->cutDrive();
    sim->endCycle();
  }
  return out;
}

TEST(DriveCut, ZeroFromTheNextPeriodForDelaysUpToOneAndAfterThePipelineForLonger) {
  const std::size_t k = 50, total = 60;
  for (int d : {0, 1, 2, 3}) {
    const std::vector<ay::SimSample> s = cutAt(d, k, total);
    EXPECT_NE(s[k].torque_applied, 0.0) << "d = " << d;
    const std::size_t zero_from = k + static_cast<std::size_t>(std::max(1, d));
    for (std::size_t i = k + 1; i < zero_from; ++i) {
      // commands computed before the cut, still in the pipeline
      EXPECT_EQ(s[i].torque_applied, s[i - static_cast<std::size_t>(d)].torque_command) << "d = " << d << " i = " << i;
    }
    for (std::size_t i = zero_from; i < total; ++i) {
      ASSERT_EQ(s[i].torque_applied, 0.0) << "d = " << d << ", cycle " << i;
    }
  }
}

// ---------------------------------------------------------------- verdict helpers

std::vector<ay::SimSample> pattern(const std::string& sat) {
  std::vector<ay::SimSample> v(sat.size());
  for (std::size_t i = 0; i < sat.size(); ++i) {
    v[i].t = 0.001 * static_cast<double>(i);
    v[i].saturated = sat[i] == '1';
  }
  return v;
}

TEST(SaturationStats, CountsTheFractionAndTheLongestRun) {
  const auto v = pattern("0110111101100000");  // 8 of 16 saturated, longest 4 from index 4
  const ay::SaturationStats st = ay::saturationStats(v, 0.001);
  EXPECT_EQ(st.cycles, 8u);
  EXPECT_DOUBLE_EQ(st.fraction, 0.5);
  EXPECT_DOUBLE_EQ(st.longest_run, 0.004);
  EXPECT_DOUBLE_EQ(st.longest_run_start, 0.004);
  const ay::SaturationStats none = ay::saturationStats(pattern("0000"), 0.001);
  EXPECT_EQ(none.cycles, 0u);
  EXPECT_EQ(none.longest_run, 0.0);
  EXPECT_THROW(ay::saturationStats(v, 0.0), std::invalid_argument);
}

TEST(OscillationVerdict, SustainedSaturationNeedsTheFullTime) {
  ay::OscillationVerdictConfig c;
  c.sustained_saturation_time = 0.005;  // 5 samples at 1 ms
  EXPECT_FALSE(ay::judgeOscillation(pattern("0111101111"), 100, c).oscillating);
  const ay::OscillationVerdict v = ay::judgeOscillation(pattern("0011111000"), 100, c);
  EXPECT_TRUE(v.oscillating);
  EXPECT_TRUE(v.sustained_saturation);
  EXPECT_FALSE(v.detector_tripped);
  // Only the first `count` samples are judged.
  EXPECT_FALSE(ay::judgeOscillation(pattern("0011111000"), 6, c).oscillating);
  c.sustained_saturation_time = 0.0;
  EXPECT_THROW(ay::judgeOscillation(pattern("0"), 1, c), std::invalid_argument);
}

std::vector<ay::SimSample> sine(double freq_hz, double amplitude, double seconds) {
  std::vector<ay::SimSample> v(static_cast<std::size_t>(seconds * 1000.0));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].t = 0.001 * static_cast<double>(i);
    v[i].omega_y = amplitude * std::sin(2.0 * kPi * freq_hz * v[i].t);
  }
  return v;
}

TEST(OscillationVerdict, BandDetectorSeesAFastRateOscillationButNotPilotMotion) {
  ay::OscillationVerdictConfig c;  // band 5..40 Hz, RMS threshold 2 rad/s
  // 19 Hz (the paper's 120 rad/s) at RMS 4 / sqrt(2) = 2.8 rad/s, inside the band: level about 2.
  const ay::OscillationVerdict fast = ay::judgeOscillation(sine(19.0, 4.0, 1.0), 1000, c);
  EXPECT_TRUE(fast.detector_tripped);
  EXPECT_TRUE(fast.oscillating);
  EXPECT_GT(fast.peak_level, 1.5);
  EXPECT_GT(fast.detector_time, 0.0);
  // 1 Hz pilot motion of the same size: the 4th-order high-pass at 5 Hz leaves (1/5)^4 of it.
  const ay::OscillationVerdict slow = ay::judgeOscillation(sine(1.0, 4.0, 3.0), 3000, c);
  EXPECT_FALSE(slow.oscillating);
  EXPECT_LT(slow.peak_level, 0.05);
}

TEST(OscillationVerdict, GrowingTorqueSwingsCountButSteadyOnesDoNot) {
  ay::OscillationVerdictConfig c;  // swings beyond 5 N.m, each >= 1.1 x the previous, 4 in a row
  auto swings = [](double a0, double growth_per_s) {
    std::vector<ay::SimSample> v(3000);  // 3 s of a 3 Hz C_m
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i].t = 0.001 * static_cast<double>(i);
      v[i].torque_command = a0 * std::exp(growth_per_s * v[i].t) * std::sin(2.0 * kPi * 3.0 * v[i].t);
    }
    return v;
  };
  // Growth by exp(0.6 / 6) = 1.105 per half period (1/6 s): every swing beyond 5 N.m grows by > 1.1.
  const ay::OscillationVerdict grow = ay::judgeOscillation(swings(6.0, 0.6), 3000, c);
  EXPECT_TRUE(grow.growing_swings);
  EXPECT_TRUE(grow.oscillating);
  // Half that growth (1.051 per swing) and a steady 15 N.m swing do not count.
  EXPECT_FALSE(ay::judgeOscillation(swings(6.0, 0.3), 3000, c).growing_swings);
  EXPECT_FALSE(ay::judgeOscillation(swings(15.0, 0.0), 3000, c).oscillating);
  // Below the swing level nothing counts, however fast it grows (1 N.m * e^1.5 = 4.5 N.m at the end).
  EXPECT_FALSE(ay::judgeOscillation(swings(1.0, 0.5), 3000, c).growing_swings);
}

}  // namespace
