// Decision latency of the policies (SPEC §13 targets: threshold <= 50 us, nlopt <= 20 ms median on
// one core): one act() on the first observation of a generated scenario (1 day, 3 debris, J2; the
// paper's preset without noise, so that the planted hits are seen and every policy plans),
// predictions supplied as the runner supplies them.
// The prediction itself (the environment's work, not the policy's) is BM_RelativeFeatures' cost.
#include <benchmark/benchmark.h>

#include "cambench/core/environment.h"
#include "cambench/policies/registry.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

void BM_PolicyDecision(benchmark::State& state, const char* spec) {
  EnvironmentOptions options = EnvironmentOptions::preset_by_name("paper");
  options.noise = false;
  Environment env(options);
  const Scenario scenario = generate_scenario(GeneratorOptions{}, 1, 0);
  env.reset(scenario, 1);
  Observation obs = env.observation();
  obs.predictions = env.predict(obs);
  const PolicyRegistry& registry = PolicyRegistry::global();
  EpisodeInfo info;
  info.scenario_id = scenario.id;
  info.duration_s = scenario.duration_s;
  info.n_debris = 3;
  info.fuel_budget_mps = 10.0;
  info.environment = &env.options();
  info.predictor = &env.predictor();
  double pc_ahead = 0.0;
  for (const PredictedConjunction& c : obs.predictions) pc_ahead = std::max(pc_ahead, c.pc);
  if (!(pc_ahead > 1e-4)) {
    state.SkipWithError("no risky conjunction ahead: the planners would not plan");
    return;
  }
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Policy> policy = registry.make(spec);
    policy->reset(info);
    state.ResumeTiming();
    benchmark::DoNotOptimize(policy->act(obs));
  }
}
BENCHMARK_CAPTURE(BM_PolicyDecision, noop, "noop")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, threshold, "threshold(lead_hours=24)")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, nlopt, "nlopt")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, nlopt_cobyla, "nlopt(algorithm=LN_COBYLA,budget=300)")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, cem, "cem")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cambench
