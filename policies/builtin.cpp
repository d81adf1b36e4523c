#include "builtin.h"

namespace cambench {

void register_builtin_policies(PolicyRegistry& registry) {
  registry.add(noop_policy_info());
  registry.add(threshold_policy_info());
  registry.add(operational_policy_info());
  registry.add(nlopt_policy_info());
  registry.add(cem_policy_info());
  registry.add(drqn_policy_info());
  registry.add(random_policy_info());
  registry.add(blind_policy_info());
}

}  // namespace cambench
