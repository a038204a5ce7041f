// Cues and the safety chain (issue 20): with the stick shaker running, the monitor's oscillation detector must
// neither take the shaker for an instability (no trip before the clench) nor be masked by it (the Fig. 7
// clench still trips it, before the current limit, about when it does without the shaker).
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/feel/feel_system.h"
#include "active_yoke/core/sim/monitored_simulation.h"

namespace active_yoke {
namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

struct Outcome {
  MonitorTrip trip;
  double shaker_peak = 0.0;  // largest cue torque before the clench [N.m]
};

Outcome runFig7(bool shaker_on) {
  const std::string path = kRoot + "/config/scenarios/fig7_clench_pd.yaml";
  const ScenarioConfig sc = loadScenarioConfig(path);
  const YokeConfig yoke = applyOverrides(loadYokeConfig(kRoot + "/config/yoke.yaml"), sc.yoke_overrides, path);
  SimulatorConfig cfg;
  cfg.plant = makePlantSimConfig(yoke, sc.sensors);
  cfg.control = makeControlLawConfig(yoke);
  Simulator sim(cfg, sc.pilot, makeController(sc.controller, yoke.samplePeriod()), sc.admittance);
  // The scenario's own admittance as a profile, plus a shaker that runs the whole session.
  FeelProfile p = linearProfile(sc.admittance.Ja, sc.admittance.Da, sc.admittance.Ka, "fig7_shaker");
  p.shaker.enabled = shaker_on;
  p.shaker.frequency_hz = 14.0;
  p.shaker.amplitude = 0.5;
  p.shaker.phase = CuePhase::kAny;
  FeelSystemConfig fc;
  fc.sample_time = yoke.samplePeriod();
  FeelSystem feel(p, p, fc);
  sim.control().setForceLaw(&feel);
  MonitoredSimConfig mc;
  mc.monitor = makeSafetyMonitorConfig(yoke.safety, yoke.samplePeriod());
  MonitoredSimulation m(sim, mc);
  FeelInputs in;
  in.stall_warning = true;
  in.on_ground = false;
  Outcome o;
  const double clench = sc.pilot.impedance.events().at(0).t_start;
  double c_mes = 0.0;
  const long n = std::lround(sc.duration * yoke.rate_hz);
  for (long k = 0; k < n && !m.tripped(); ++k) {
    const double t = k * yoke.samplePeriod();
    in.flight_stamp = t;
    feel.update(t, in, sim.control().admittance().theta(), c_mes);
    if (t < clench) o.shaker_peak = std::max(o.shaker_peak, std::abs(feel.status().cue_torque));
    c_mes = m.step().torque_measured;
  }
  o.trip = m.trip();
  return o;
}

TEST(FeelCueSafety, TheShakerNeitherTripsTheDetectorNorMasksTheClench) {
  const Outcome plain = runFig7(false), shaken = runFig7(true);
  ASSERT_TRUE(plain.trip.tripped);
  ASSERT_TRUE(shaken.trip.tripped);
  EXPECT_EQ(plain.shaker_peak, 0.0);
  EXPECT_NEAR(shaken.shaker_peak, 0.5, 0.01);  // the shaker did run, at full amplitude, before the clench
  EXPECT_GE(shaken.trip.time, 7.5) << tripReasonName(shaken.trip.reason) << ": " << shaken.trip.detail;
  EXPECT_EQ(shaken.trip.reason, TripReason::kInstability) << shaken.trip.detail;
  EXPECT_EQ(plain.trip.reason, shaken.trip.reason);
  EXPECT_NEAR(shaken.trip.time, plain.trip.time, 0.3);
}

}  // namespace
}  // namespace active_yoke
