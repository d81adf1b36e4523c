// The DRQN's input at a decision: the environment's learning features, then (with the previous-action
// option) the previous action's encoding. The trainer and the policy build it the same way.
#pragma once

#include <vector>

namespace cambench::drqn {

inline constexpr int kPreviousActionInputs = 5;

// Appends dv R, T, N over 0.1 m/s, the wait over 0.1 day (the grid's values: -0.5..1), and 1, for the
// action index `previous`; five zeros for none (-1: the first decision).
void append_previous_action(int previous, std::vector<double>* input);

}  // namespace cambench::drqn
