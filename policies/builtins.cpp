#include "cambench/policies/builtins.h"

#include "builtin_entries.h"
#include "cambench/drqn/drqn.h"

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

PolicyRegistry& global_policy_registry() {
  static PolicyRegistry* registry = [] {
    auto* r = new PolicyRegistry;  // never destroyed: plug-ins may still refer to it at exit
    register_builtin_policies(*r);
    return r;
  }();
  return *registry;
}

}  // namespace cambench
