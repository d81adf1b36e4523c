#include "discrete_actions.h"

#include <algorithm>
#include <array>

namespace cambench {

namespace {

// |dv| of each discrete action, for keeping to the fuel left.
const std::array<double, kDiscreteActionCount>& action_dv_mps() {
  static const std::array<double, kDiscreteActionCount> table = [] {
    std::array<double, kDiscreteActionCount> t{};
    for (int a = 0; a < kDiscreteActionCount; ++a)
      t[static_cast<std::size_t>(a)] = discrete_action(a).dv_mps.norm();
    return t;
  }();
  return table;
}

}  // namespace

int argmax(const float* q, int n) {
  int best = 0;
  for (int a = 1; a < n; ++a) {
    if (q[a] > q[best]) best = a;
  }
  return best;
}

int feasible_argmax(const float* q, double fuel_left_mps) {
  const auto& dv = action_dv_mps();
  int best = 0;
  for (int a = 1; a < kDiscreteActionCount; ++a) {
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps && q[a] > q[best]) best = a;
  }
  return best;
}

int feasible_random(Random& random, double fuel_left_mps) {
  const auto& dv = action_dv_mps();
  for (;;) {
    const int a = static_cast<int>(random.next_u64() % kDiscreteActionCount);
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps) return a;
  }
}

int feasible_random_factored(Random& random, double fuel_left_mps) {
  // The no-burn actions are iR = iT = iN = 0: indices 0..4 (the wait).
  static const double smallest_burn_mps =
      *std::min_element(action_dv_mps().begin() + 5, action_dv_mps().end());
  if (random.uniform() < 0.5 || !(smallest_burn_mps <= fuel_left_mps))
    return static_cast<int>(random.next_u64() % 5);
  for (;;) {
    const int a = static_cast<int>(random.next_u64() % kDiscreteActionCount);
    if (a >= 5 && action_dv_mps()[static_cast<std::size_t>(a)] <= fuel_left_mps) return a;
  }
}

}  // namespace cambench
