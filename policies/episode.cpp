#include "cambench/policies/episode.h"

#include <chrono>

#include "cambench/core/random.h"
#include "cambench/core/seed_purposes.h"

namespace cambench {

EpisodeSeeds EpisodeSeeds::for_scenario(const std::string& scenario_id, std::uint64_t seed) {
  const std::uint64_t id = fnv1a64(scenario_id);
  return {derive_seed(seed, id, seed_purpose::kEpisodeNoise),
          derive_seed(seed, id, seed_purpose::kEpisodePolicy)};
}

EpisodeInfo episode_info(const Environment& environment, std::uint64_t policy_seed) {
  const Scenario& scenario = environment.scenario();
  EpisodeInfo info;
  info.scenario_id = scenario.id;
  info.duration_s = scenario.duration_s;
  info.n_debris = static_cast<int>(scenario.objects.size()) - 1;
  info.fuel_budget_mps = scenario.objects[0].fuel_mps;
  info.seed = policy_seed;
  info.environment = &environment.options();
  info.predictor = &environment.predictor();
  info.feature_count = environment.feature_count();
  return info;
}

const Observation& observation_for(const ObservationNeeds& needs, const Environment& environment,
                                   Observation* scratch) {
  if (!needs.predictions && !needs.features && !needs.truth) return environment.observation();
  *scratch = environment.observation();
  if (needs.truth) {
    scratch->truth = environment.truth();
    scratch->protected_object.state = (*scratch->truth)[0];
    for (std::size_t k = 0; k < scratch->debris.size(); ++k)
      scratch->debris[k].state = (*scratch->truth)[k + 1];
  }
  if (needs.predictions || needs.features) scratch->predictions = environment.predict(*scratch);
  if (needs.features) scratch->features = environment.features(*scratch);
  return *scratch;
}

EpisodeSummary play_episode(Environment& environment, Policy& policy, const Scenario& scenario,
                            const EpisodeSeeds& seeds, const EpisodeHooks& hooks) {
  environment.reset(scenario, seeds.noise);
  policy.reset(episode_info(environment, seeds.policy));
  const ObservationNeeds needs = policy.needs();
  EpisodeSummary summary;
  summary.oracle = needs.truth;
  Observation scratch;
  while (!environment.done()) {
    const Observation& observation = observation_for(needs, environment, &scratch);
    const auto start = std::chrono::steady_clock::now();
    const Action action = policy.act(observation);
    summary.decision_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (hooks.on_decision) hooks.on_decision(observation, action, environment);
    const StepResult result = environment.step(action);
    if (hooks.on_step) hooks.on_step(result, environment);
  }
  summary.outcome = &environment.outcome();
  return summary;
}

}  // namespace cambench
