#include "cambench/policies/episode.h"

#include <chrono>

#include "cambench/base/random.h"
#include "cambench/env/seed_purposes.h"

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

namespace {

void append_bytes(std::string* key, const double* values, std::size_t count) {
  key->append(reinterpret_cast<const char*>(values), count * sizeof(double));
}

void append_object(std::string* key, const ObservedObject& o) {
  append_bytes(key, o.state.position_m.data(), 3);
  append_bytes(key, o.state.velocity_mps.data(), 3);
  append_bytes(key, o.covariance.data(), 36);
  append_bytes(key, &o.radius_m, 1);
}

}  // namespace

const std::vector<PredictedConjunction>& PredictionMemo::predict(const Environment& environment,
                                                                 const Observation& observation) {
  // What ConjunctionPredictor::predict reads, byte for byte, after what makes the predictor.
  std::string context = environment.scenario().id;
  for (const auto& [key, value] : environment.options().key_values()) context += '\n' + key + '=' + value;
  if (context != context_) {
    made_.clear();
    context_ = std::move(context);
  }
  key_.clear();
  append_bytes(&key_, &observation.time_s, 1);
  append_object(&key_, observation.protected_object);
  for (const ObservedObject& d : observation.debris) append_object(&key_, d);
  append_bytes(&key_, observation.hbr_m.data(), observation.hbr_m.size());
  if (const auto found = made_.find(key_); found != made_.end()) {
    ++hits_;
    return found->second;
  }
  ++misses_;
  std::vector<PredictedConjunction> made = environment.predict(observation);
  if (made_.size() >= kMaxEntries) {
    unkept_ = std::move(made);
    return unkept_;
  }
  return made_.emplace(key_, std::move(made)).first->second;
}

const Observation& observation_for(const ObservationNeeds& needs, const Environment& environment,
                                   Observation* scratch, PredictionMemo* memo) {
  if (!needs.predictions && !needs.features && !needs.truth) return environment.observation();
  *scratch = environment.observation();
  if (needs.truth) {
    scratch->truth = environment.truth();
    scratch->protected_object.state = (*scratch->truth)[0];
    for (std::size_t k = 0; k < scratch->debris.size(); ++k)
      scratch->debris[k].state = (*scratch->truth)[k + 1];
  }
  // Planners decide with the exact predictions (shared by the policies of a scenario and seed); the
  // features may be made from the fast ones (`features=fast`).
  const bool fast_features =
      environment.options().feature_prediction == EnvironmentOptions::FeaturePrediction::kFast;
  if (needs.predictions || (needs.features && !fast_features))
    scratch->predictions = memo ? memo->predict(environment, *scratch) : environment.predict(*scratch);
  else if (needs.features)
    scratch->predictions = environment.feature_predictions(*scratch);
  if (needs.features) scratch->features = environment.features(*scratch);
  return *scratch;
}

EpisodeSummary play_episode(Environment& environment, Policy& policy, const Scenario& scenario,
                            const EpisodeSeeds& seeds, const EpisodeHooks& hooks, PredictionMemo* memo) {
  environment.reset(scenario, seeds.noise);
  policy.reset(episode_info(environment, seeds.policy));
  const ObservationNeeds needs = policy.needs();
  EpisodeSummary summary;
  summary.oracle = needs.truth;
  Observation scratch;
  while (!environment.done()) {
    const Observation& observation = observation_for(needs, environment, &scratch, memo);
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
