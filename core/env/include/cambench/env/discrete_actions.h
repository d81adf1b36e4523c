// Choosing among the paper's 625 discrete actions (design §9), greedily on values or at random, only
// among the burns that fit in the fuel left, so that the environment never refuses one (action 0, no
// burn, always fits). Used by the DRQN (acting and exploring) and the `random` control.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cambench/base/random.h"
#include "cambench/env/environment.h"

namespace cambench {

// First index of the largest value: ties (an untrained network's) resolve the same everywhere.
int argmax(const float* q, int n);
// The best of the kDiscreteActionCount values `q` whose burn fits in `fuel_left_mps`.
int feasible_argmax(const float* q, double fuel_left_mps);
// A uniformly random action whose burn fits.
int feasible_random(Random& random, double fuel_left_mps);
// Factored: with probability 1/2 no burn (one of the 5 waits, uniformly), else a uniformly random burn
// that fits (no burn when none does), so that coasting is tried as often as burning: uniform draws burn
// in 620 of 625 actions.
int feasible_random_factored(Random& random, double fuel_left_mps);

// The same three among `allowed` only (sorted action indices holding at least one no-burn action,
// DrqnOptions::actions); an empty `allowed` is all 625 and gives exactly the choices above.
int feasible_argmax(const float* q, double fuel_left_mps, std::span<const int> allowed);
int feasible_random(Random& random, double fuel_left_mps, std::span<const int> allowed);
int feasible_random_factored(Random& random, double fuel_left_mps, std::span<const int> allowed);

// Parses an action set: "all" (empty) or action indices joined by '+', such as "0+75" (coast, or
// 0.01 m/s along T... see the index formula in environment.h). Throws std::invalid_argument naming
// `what` for an index outside [0, 625), a repeated one, or a set without a no-burn action.
std::vector<int> parse_action_set(const std::string& text, const std::string& what);
std::string action_set_text(std::span<const int> allowed);

}  // namespace cambench
