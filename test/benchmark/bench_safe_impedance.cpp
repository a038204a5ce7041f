// Cost of the safe-impedance check (SafeImpedanceCheck::check) as the controller node runs it on a reconfigure:
// a (Da, Ka) not seen before (a full jaLimit search over the pilot envelope) and a cached one. Budget: 200 ms for
// the uncached answer on one core (issue "safe live impedance").
#include <string>

#include <benchmark/benchmark.h>

#include "active_yoke/core/config/config.h"
#include "bench_configs.h"
#include "active_yoke/core/robust/safe_impedance.h"

namespace ay = active_yoke;

namespace {

using ay::bench::controller;
using ay::bench::yoke;

// A fresh check per iteration: every answer is a cache miss (Ja = 0.1, Da 0.44, Ka 1).
void BM_SafeImpedanceUncached(benchmark::State& state, const std::string& name) {
  const ay::ControllerConfig c = controller(name);
  for (auto _ : state) {
    state.PauseTiming();
    ay::SafeImpedanceCheck check(yoke(), c);
    state.ResumeTiming();
    benchmark::DoNotOptimize(check.check({0.1, 0.44, 1.0}));
  }
  const ay::SafeImpedanceCheck check(yoke(), c);
  state.counters["safe_Ja"] = check.smallestSafeJa(0.44, 1.0);
  state.counters["evals"] = check.limit(0.44, 1.0).evaluations;
}
BENCHMARK_CAPTURE(BM_SafeImpedanceUncached, pd, std::string("pd"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SafeImpedanceUncached, hinf, std::string("hinf"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SafeImpedanceUncached, hinf_paper, std::string("hinf_paper"))->Unit(benchmark::kMillisecond);

// Same (Da, Ka) again, another Ja: a map look-up.
void BM_SafeImpedanceCached(benchmark::State& state) {
  const ay::SafeImpedanceCheck check(yoke(), controller("pd"));
  check.check({1.0, 0.44, 1.0});
  double Ja = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(check.check({Ja, 0.44, 1.0}));
    Ja = Ja < 1.0 ? Ja * 1.1 : 0.1;
  }
}
BENCHMARK(BM_SafeImpedanceCached)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
