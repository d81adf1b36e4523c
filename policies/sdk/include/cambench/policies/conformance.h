// The conformance checks every policy passes (design §13), whatever it is written in: the built-in
// ones, plug-ins and Python policies go through the same three. Each plays short generated scenarios
// (0, 1 and 5 debris, planted hits so that planners act) as the runner plays them.
#pragma once

#include <string>
#include <vector>

#include "cambench/env/environment.h"
#include "cambench/policies/registry.h"

namespace cambench {

enum class ConformanceCheck {
  // Finite actions within the fuel left, no infeasible burn, at least one decision, on both presets.
  kValidActions,
  // The same actions and return twice for the same (scenario, seed).
  kDeterministic,
  // A policy that does not ask for the truth acts the same when Observation::truth holds nonsense.
  kTruthOnlyWhenAsked,
};
inline constexpr ConformanceCheck kConformanceChecks[] = {
    ConformanceCheck::kValidActions, ConformanceCheck::kDeterministic, ConformanceCheck::kTruthOnlyWhenAsked};
const char* to_string(ConformanceCheck check);  // "valid-actions", "deterministic", "truth-only-when-asked"

// What `spec` (configured in `registry`) does wrong under `check`, one sentence each; empty when it
// passes. A policy that throws is a problem, not an exception.
std::vector<std::string> conformance_problems(const PolicyRegistry& registry, const std::string& spec,
                                              ConformanceCheck check);

// The checks the environment itself passes under any options, on the same short scenarios, played
// by two scripted policies (one coasting, one burning in its first decisions, with the same waits).
enum class EnvironmentCheck {
  // The same (scenario, seed) twice, on one environment and on a fresh one: the same observations,
  // features, rewards and outcome, bit for bit.
  kResetReproducible,
  // What is observed of the debris at a decision (its error from the truth) does not depend on what
  // the policy did before: comparisons between policies are paired.
  kNoiseIndependentOfPolicy,
  // Every observation's features are finite, as many as feature_count().
  kFiniteFeatures,
  // The step rewards add up to the episode's shaped return exactly and to its reward to rounding.
  kRewardsSumToReturn,
};
inline constexpr EnvironmentCheck kEnvironmentChecks[] = {
    EnvironmentCheck::kResetReproducible, EnvironmentCheck::kNoiseIndependentOfPolicy,
    EnvironmentCheck::kFiniteFeatures, EnvironmentCheck::kRewardsSumToReturn};
// "reset-reproducible", "noise-independent-of-policy", "finite-features", "rewards-sum-to-return"
const char* to_string(EnvironmentCheck check);

// What the environment made with `options` does wrong under `check`, one sentence each; empty when
// it passes. An environment that throws is a problem, not an exception.
std::vector<std::string> environment_conformance_problems(const EnvironmentOptions& options,
                                                          EnvironmentCheck check);

}  // namespace cambench
