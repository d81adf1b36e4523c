// The one episode loop (design §13): a policy driven through the environment from reset to the end,
// shown at each decision the observation its needs() call for. The runner, the DRQN trainer, the
// conformance suite and the micro-benchmarks all play episodes through it, so that what is tested and
// timed is what a benchmark runs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "cambench/env/environment.h"
#include "cambench/env/scenario.h"
#include "cambench/policies/policy.h"

namespace cambench {

// The seeds of an episode's two random streams.
struct EpisodeSeeds {
  std::uint64_t noise = 0;   // Environment::reset's: the observation noise, common to every policy
  std::uint64_t policy = 0;  // EpisodeInfo::seed: the policy's own randomness
  // A benchmark's seeds for (scenario, seed): functions of the scenario's id, not of its place in a
  // bank, so that a scenario sees the same noise in any bank.
  static EpisodeSeeds for_scenario(const std::string& scenario_id, std::uint64_t seed);
};

// What a policy is told before its first decision, for the environment's current episode.
EpisodeInfo episode_info(const Environment& environment, std::uint64_t policy_seed);

// Predictions already made, by exactly what they were made from, so that the episodes of one
// (scenario, seed) share a propagation wherever their policies see the same observation: every
// policy sees the same one until its first burn, since the observation noise does not depend on the
// policy (EpisodeSeeds). A prediction is a function of the observation (the observed states,
// covariances, radii and time) and of the scenario and environment options, and all of them are the
// key, so a shared prediction is the same bytes as the policy's own would be: results do not change.
// Bounded (kMaxEntries; past it, predictions are made and not kept); not thread-safe.
class PredictionMemo {
 public:
  static constexpr std::size_t kMaxEntries = 20000;
  // environment.predict(observation), or the same prediction made before.
  const std::vector<PredictedConjunction>& predict(const Environment& environment,
                                                   const Observation& observation);
  long hits() const { return hits_; }
  long misses() const { return misses_; }

 private:
  std::unordered_map<std::string, std::vector<PredictedConjunction>> made_;
  std::vector<PredictedConjunction> unkept_;
  std::string context_;  // the scenario's id and the options' key=value text
  std::string key_;
  long hits_ = 0, misses_ = 0;
};

// The environment's current observation with what `needs` asks for: for an oracle the true states in
// place of the observed ones (and Observation::truth), then the predictions (through `memo` when
// given), then the features. Returns the environment's own observation when nothing is asked, else
// `scratch` filled.
const Observation& observation_for(const ObservationNeeds& needs, const Environment& environment,
                                   Observation* scratch, PredictionMemo* memo = nullptr);

struct EpisodeHooks {
  // At each decision, with what the policy saw and answered, before the step.
  std::function<void(const Observation&, const Action&, const Environment&)> on_decision;
  // After each step, with its result (the environment then shows the next observation, or after the
  // last step that of the window's end).
  std::function<void(const StepResult&, const Environment&)> on_step;
};

struct EpisodeSummary {
  const EpisodeOutcome* outcome = nullptr;  // the environment's, valid until its next reset
  double decision_s = 0.0;                  // wall time spent in Policy::act
  bool oracle = false;                      // the policy saw the truth (needs().truth)
};

// Resets the environment with seeds.noise, resets the policy with episode_info(seeds.policy), then
// asks for an action and steps until the episode ends. Whatever throws (the policy, a propagation)
// propagates; what a failed episode means is the caller's.
EpisodeSummary play_episode(Environment& environment, Policy& policy, const Scenario& scenario,
                            const EpisodeSeeds& seeds, const EpisodeHooks& hooks = {},
                            PredictionMemo* memo = nullptr);

}  // namespace cambench
