// Scenario generation (3 debris, J2, 1-day window): time per scenario; the target is
// 10,000 scenarios in 10 s on one core, i.e. 1 ms per scenario.
#include <benchmark/benchmark.h>

#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

void BM_GenerateScenario(benchmark::State& state) {
  const GeneratorOptions options;
  std::int64_t index = 0;
  for (auto _ : state) {
    Scenario s = generate_scenario(options, 1, index++);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GenerateScenario)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cambench
