// Scenario generation (3 debris, J2, 1-day window). The aim is 10,000 scenarios in 10 s on
// one core: 1,000 scenarios per second.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "cambench/astro/propagator.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

constexpr std::int64_t kScenarios = 512;  // two of the generator's batches

// What `cambench generate` does on one thread, bank of kScenarios.
void BM_GenerateBank(benchmark::State& state) {
  const GeneratorOptions options;
  for (auto _ : state) {
    std::vector<Scenario> bank = generate_bank(options, 1, kScenarios, 1);
    benchmark::DoNotOptimize(bank);
  }
  state.SetItemsProcessed(state.iterations() * kScenarios);
}
BENCHMARK(BM_GenerateBank)->Unit(benchmark::kMillisecond);

// Baseline, the same scenarios' propagation one object at a time (generator version 1): each protected
// object to its last collision time, each debris over its own collision time.
void BM_GenerateOneObjectAtATime(benchmark::State& state) {
  const std::vector<Scenario> bank = generate_bank(GeneratorOptions{}, 1, kScenarios, 1);
  const ForceModel model = ForceModel::parse(bank.front().force_model);
  for (auto _ : state) {
    for (const Scenario& s : bank) {
      double last_s = 0.0;
      for (std::size_t k = 1; k < s.objects.size(); ++k) {
        const double tc_s = *s.objects[k].nominal_tca_s;
        last_s = std::max(last_s, tc_s);
        Propagator debris(model, 0.0, {s.objects[k].state});
        debris.propagate_to(tc_s);
        benchmark::DoNotOptimize(debris.state(0));
      }
      Propagator protected_object(model, 0.0, {s.objects.front().state});
      protected_object.propagate_to(last_s);
      benchmark::DoNotOptimize(protected_object.state(0));
    }
  }
  state.SetItemsProcessed(state.iterations() * kScenarios);
}
BENCHMARK(BM_GenerateOneObjectAtATime)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cambench
