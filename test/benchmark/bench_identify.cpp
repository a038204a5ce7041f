// The identification's cost (issue 19: a 30 s experiment identified in under 2 s): identifyPlant on a recorded
// free-yoke (30 s) and blocked-yoke (30 s + the 12 s ramp) experiment, against the baseline of simulating the free
// 30 s experiment itself in the same run (docs/performance.md).
#include <benchmark/benchmark.h>

#include "active_yoke/core/identify/sim_experiment.h"

namespace ay = active_yoke;

namespace {

ay::PlantSimConfig truth() {
  ay::PlantSimConfig c;
  c.plant.k = 650;
  c.plant.f = 3.1;
  c.plant.Jm = 0.19;
  c.plant.Jy = 0.036;
  c.coulomb_friction = 0.15;
  c.true_motor_kt = 0.104;
  c.sensors.theta_y = {0.0, 2.0e-4, 1.0e-4};
  c.sensors.theta_m = {0.0, 0.0, 9.6e-7};
  c.sensors.torque = {0.05, 0.01, 0.005};
  return c;
}

void BM_SimulateFreeExperiment30s(benchmark::State& state) {
  const ay::IdentExperimentSpec spec;
  for (auto _ : state) benchmark::DoNotOptimize(ay::runSimExperiment(truth(), ay::IdentSetup::kFree, spec));
}

void BM_IdentifyFreeAndBlocked(benchmark::State& state) {
  const ay::IdentExperimentSpec spec;
  std::vector<ay::SetupRecording> recs;
  recs.push_back(ay::runSimExperiment(truth(), ay::IdentSetup::kFree, spec));
  recs.push_back(ay::runSimExperiment(ay::withBlockedFixture(truth()), ay::IdentSetup::kBlocked, spec));
  for (auto _ : state) benchmark::DoNotOptimize(ay::identifyPlant(recs, ay::TwoMassParams{}, {}));
}

}  // namespace

BENCHMARK(BM_SimulateFreeExperiment30s)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_IdentifyFreeAndBlocked)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
