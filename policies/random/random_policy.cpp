// random: a control for learned policies. At each decision a uniformly random action of the paper's
// 625-action grid among those whose burn fits in the fuel left, from the policy's own seeded stream:
// what a DRQN that learned nothing would do, on the same paired scenarios and noise.
#include "builtin_entries.h"
#include "cambench/base/random.h"
#include "cambench/env/discrete_actions.h"
#include "cambench/env/seed_purposes.h"

namespace cambench {

namespace {

class RandomPolicy final : public Policy {
 public:
  void reset(const EpisodeInfo& info) override {
    random_ = Random(derive_seed(info.seed, 0, seed_purpose::kRandomPolicy));
  }
  Action act(const Observation& observation) override {
    return discrete_action(feasible_random(random_, observation.fuel_left_mps));
  }

 private:
  Random random_{0};
};

}  // namespace

PolicyInfo random_policy_info() {
  return {"random",
          "a uniformly random action of the 625-action grid at each decision (a control for learned "
          "policies)",
          {},
          [](const PolicyConfig&) -> std::unique_ptr<Policy> { return std::make_unique<RandomPolicy>(); }};
}

}  // namespace cambench
