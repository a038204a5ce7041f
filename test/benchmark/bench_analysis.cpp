// Cost of the robustness analysis (what `yoke_analysis margin` and `ja-limit` run) and of the 1 kHz real-time
// path (YokeControlLaw::step, YokePlantSim::advance). Budgets (docs/performance.md): margin < 50 ms in either
// domain, ja-limit < 200 ms, on one core. Run with scripts/run_benchmarks.sh.
#include <cmath>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "active_yoke/core/config/config.h"
#include "bench_configs.h"
#include "active_yoke/core/control/control_law.h"
#include "active_yoke/core/robust/ja_limit.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace ay = active_yoke;

namespace {

using ay::bench::controller;
using ay::bench::yoke;

// The same spec `yoke_analysis` builds from the config (delay 1 sample, config rate and plant).
ay::YokeLoopSpec loopSpec(const std::string& name, double Ja0) {
  const ay::ControllerConfig c = controller(name);
  ay::YokeLoopSpec s;
  s.plant = yoke().plant;
  s.admittance = yoke().admittance;
  s.admittance.Ja = Ja0;
  s.controller.type = c.type == ay::ControllerConfig::Type::kPd ? ay::InnerControllerModel::Type::kPd
                                                                : ay::InnerControllerModel::Type::kStateSpace;
  s.controller.pd = c.pd;
  s.controller.state_space = c.state_space;
  s.sample_time = yoke().samplePeriod();
  s.command_delay = 1;
  return s;
}

// margin, as `yoke_analysis margin --controller <name> --Ja0 1 --domain <domain>` (default options).
void BM_Margin(benchmark::State& state, const std::string& name, ay::LoopDomain domain) {
  const ay::YokeLoopSpec spec = loopSpec(name, 1.0);
  for (auto _ : state) {
    ay::MarginResult m = ay::yokeMargin(spec, domain);
    benchmark::DoNotOptimize(m);
  }
  const ay::MarginResult m = ay::yokeMargin(spec, domain);
  state.counters["margin"] = m.margin;
  state.counters["evals"] = m.evaluations;
}
BENCHMARK_CAPTURE(BM_Margin, pd_continuous, std::string("pd"), ay::LoopDomain::kContinuous)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Margin, pd_discrete, std::string("pd"), ay::LoopDomain::kDiscrete)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Margin, hinf_continuous, std::string("hinf"), ay::LoopDomain::kContinuous)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Margin, hinf_discrete, std::string("hinf"), ay::LoopDomain::kDiscrete)->Unit(benchmark::kMillisecond);

// ja-limit, as `yoke_analysis ja-limit --controller <name> --Jp-max 0.06 [--Kp-max 20 --Dp-min 2 --Dp-max 10]`
// (discrete domain, default search options). The 3-parameter envelope uses Kp up to 20 N.m/rad: with the
// full 400 N.m/rad the loop is already unstable at the top of the Ja range and the search ends at once.
void BM_JaLimit(benchmark::State& state, const std::string& name, bool full_envelope) {
  const ay::YokeLoopSpec spec = loopSpec(name, 1.0);
  ay::PilotEnvelopeBox env;
  env.Jp_max = 0.06;
  if (full_envelope) {
    env.Kp_max = 20.0;
    env.Dp_min = 2.0;
    env.Dp_max = 10.0;
  }
  for (auto _ : state) {
    ay::JaLimitResult r = ay::jaLimit(spec, env);
    benchmark::DoNotOptimize(r);
  }
  const ay::JaLimitResult r = ay::jaLimit(spec, env);
  state.counters["Ja_min"] = r.Ja_min;
  state.counters["evals"] = r.evaluations;
}
BENCHMARK_CAPTURE(BM_JaLimit, pd_Jp, std::string("pd"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_JaLimit, hinf_Jp, std::string("hinf"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_JaLimit, pd_Jp_Kp_Dp, std::string("pd"), true)->Unit(benchmark::kMillisecond);

// One 1 kHz control cycle (admittance + inner controller + limit) on a slowly varying measurement.
void BM_ControlStep(benchmark::State& state, const std::string& name) {
  const ay::YokeConfig& y = yoke();
  ay::YokeControlLaw law(ay::makeController(controller(name), y.samplePeriod()), y.admittance,
                         ay::makeControlLawConfig(y));
  law.start(0.0, 0.0, 0.0);
  ay::ControlLawInput in;
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    in.theta_y = 1e-3 * std::sin(t);
    in.theta_m = 1.1e-3 * std::sin(t);
    in.torque_measured = 0.5 * std::cos(t);
    ay::ControlLawOutput out = law.step(in);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK_CAPTURE(BM_ControlStep, pd, std::string("pd"))->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_ControlStep, state_space_hinf, std::string("hinf"))->Unit(benchmark::kNanosecond);

// One plant period (exact ZOH, constant pilot impedance) plus the sensor read of the next sample.
void BM_PlantAdvance(benchmark::State& state) {
  ay::PilotModel pilot;
  ay::PilotImpedance imp;
  imp.Jp = 0.02;
  imp.Dp = 5.5;
  imp.Kp = 50.0;
  pilot.impedance = ay::PilotImpedanceProfile(imp, {});
  ay::YokePlantSim sim(ay::makePlantSimConfig(yoke()), pilot);
  for (auto _ : state) {
    ay::PlantMeasurement m = sim.measure();
    sim.command(-0.01 * m.theta_y);
    sim.advance();
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_PlantAdvance)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
