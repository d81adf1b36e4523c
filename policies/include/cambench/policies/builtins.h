// The built-in policies (noop, threshold, operational, nlopt, cem, drqn, random, blind) and the
// process-wide registry that holds them, for the programs that run policies (the command line, the
// runner, the Python module). A plug-in needs none of this: it registers into the registry it is given.
#pragma once

#include "cambench/policies/registry.h"

namespace cambench {

// Registers every built-in policy into `registry`; throws std::invalid_argument if one is there already.
void register_builtin_policies(PolicyRegistry& registry);

// The process-wide registry: the built-in policies, registered on first use, and whatever plug-ins
// are loaded into it.
PolicyRegistry& global_policy_registry();

}  // namespace cambench
