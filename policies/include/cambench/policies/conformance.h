// The conformance checks every policy passes (design §13), whatever it is written in: the built-in
// ones, plug-ins and Python policies go through the same three. Each plays short generated scenarios
// (0, 1 and 5 debris, planted hits so that planners act) as the runner plays them.
#pragma once

#include <string>
#include <vector>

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

}  // namespace cambench
