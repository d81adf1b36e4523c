// Decision latency of the policies (design §13 targets: threshold <= 50 us, nlopt <= 20 ms median on
// one core): one act() at the first decision of a generated scenario (1 day, 3 debris, J2; the paper's
// preset without noise) where a conjunction ahead is predicted above the Pc threshold, so that every
// policy plans. Early in an episode the reported covariance, carried a day ahead, dilutes the Pc of
// even a planted hit below the threshold; the episode coasts in base steps until it rises. The
// observation is made by the episode driver as a benchmark run makes it.
// The prediction itself (the environment's work, not the policy's) is BM_RelativeFeatures' cost.
// `noisy`: the paper's noisy observations, at the first decision where a conjunction lies within the
// planners' belief horizon (1 h) with a final Pc that could exceed the threshold, so that
// belief=covariance judges it (FinalPcRisk): what that adds is in the time.
#include <benchmark/benchmark.h>

#include <string>

#include "cambench/base/format.h"
#include "cambench/env/environment.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/final_pc_risk.h"
#include "cambench/policies/registry.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

void BM_PolicyDecision(benchmark::State& state, const char* spec, bool noisy) {
  EnvironmentOptions options = EnvironmentOptions::preset_by_name("paper");
  options.noise = noisy;
  Environment env(options);
  const Scenario scenario = generate_scenario(GeneratorOptions{}, 1, 0);
  const EpisodeSeeds seeds = EpisodeSeeds::for_scenario(scenario.id, 0);
  env.reset(scenario, seeds.noise);
  const PolicyRegistry& registry = global_policy_registry();
  ObservationNeeds needs = registry.make(spec)->needs();
  needs.predictions = true;  // for the check below; the planners ask for them anyway
  Observation scratch;
  double pc_ahead = 0.0;
  while (!env.done()) {
    bool could_exceed = false;
    const double threshold = env.options().thresholds[RewardComponent::kPc];
    for (const PredictedConjunction& c : observation_for(needs, env, &scratch).predictions) {
      pc_ahead = std::max(pc_ahead, c.pc);
      could_exceed = could_exceed ||
                     (noisy && c.found && c.tca_s > scratch.time_s && c.tca_s - scratch.time_s <= 3600.0 &&
                      FinalPcRisk(c, env.options(), threshold).expected_excess() > 0.0);
    }
    if (noisy ? could_exceed : pc_ahead > threshold) break;
    env.step(Action{});
  }
  if (env.done()) {
    state.SkipWithError(("no risky conjunction ahead in the whole episode (largest predicted Pc " +
                         format_double(pc_ahead) + "): the planners would not plan")
                            .c_str());
    return;
  }
  const Observation& obs = scratch;
  state.counters["decision"] = obs.decision;
  const EpisodeInfo info = episode_info(env, seeds.policy);
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Policy> policy = registry.make(spec);
    policy->reset(info);
    state.ResumeTiming();
    benchmark::DoNotOptimize(policy->act(obs));
  }
}
BENCHMARK_CAPTURE(BM_PolicyDecision, noop, "noop", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, threshold, "threshold(lead_hours=24)", false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, operational, "operational", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, nlopt, "nlopt", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, nlopt_cobyla, "nlopt(algorithm=LN_COBYLA,budget=300)", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, cem, "cem", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, nlopt_noisy, "nlopt", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, nlopt_point_noisy, "nlopt(belief=point,restore=off,starts=3)", true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, cem_noisy, "cem", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolicyDecision, operational_noisy, "operational", true)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cambench
