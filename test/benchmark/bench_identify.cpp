// The identification's cost (issue 19: a 30 s experiment identified in under 2 s): identifyPlant on a recorded
// free-yoke (30 s) and blocked-yoke (30 s + the 12 s ramp) experiment, against the baseline of simulating the free
// 30 s experiment itself in the same run (docs/performance.md). And the verdict after it: the robustness re-checks
// on the identified plant and the 16 corners of its 95 % box (checkIdentifiedPlant, the shipped controllers of
// config/controllers and the coupled pair), as the identify node and yoke_identify run it.
#include <benchmark/benchmark.h>

#include "../../src/tools/yoke_identify_verdict.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/yoke_config.h"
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

// The truth identified once (outside the timing), the verdict timed.
const ay::IdentifiedPlant& identified() {
  static const ay::IdentifiedPlant id = [] {
    const ay::IdentExperimentSpec spec;
    std::vector<ay::SetupRecording> recs;
    recs.push_back(ay::runSimExperiment(truth(), ay::IdentSetup::kFree, spec));
    recs.push_back(ay::runSimExperiment(ay::withBlockedFixture(truth()), ay::IdentSetup::kBlocked, spec));
    return ay::identifyPlant(recs, ay::TwoMassParams{}, {});
  }();
  return id;
}

std::vector<std::pair<std::string, ay::ControllerConfig>> shippedControllers() {
  std::vector<std::pair<std::string, ay::ControllerConfig>> c;
  for (const char* f : {"hinf.yaml", "hinf_mixsens.yaml", "hinf_paper.yaml", "pd.yaml"})
    c.emplace_back(f, ay::loadControllerConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/controllers/" + f));
  return c;
}

// range(0): 1 = with the coupled pair (the whole verdict), 0 = the per-controller checks alone; range(1): 1 = the
// coupled pair on a second thread meanwhile (VerdictOptions::parallel), 0 = one after the other.
void BM_VerdictOnTheBox(benchmark::State& state) {
  const ay::YokeConfig yoke = ay::loadYokeConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/yoke.yaml");
  const auto controllers = shippedControllers();
  const ay::IdentifiedPlant& id = identified();
  ay::VerdictOptions vo;
  vo.check_pair = state.range(0) != 0;
  vo.parallel = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(ay::checkIdentifiedPlant(yoke, id, controllers, vo));
}

}  // namespace

BENCHMARK(BM_VerdictOnTheBox)->Args({0, 0})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)->Iterations(2)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_SimulateFreeExperiment30s)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_IdentifyFreeAndBlocked)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
