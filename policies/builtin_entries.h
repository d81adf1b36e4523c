// The built-in policies' registry entries, one defined in each policy's folder.
#pragma once

#include "cambench/policies/registry.h"

namespace cambench {

PolicyInfo noop_policy_info();
PolicyInfo threshold_policy_info();
PolicyInfo operational_policy_info();
PolicyInfo nlopt_policy_info();
PolicyInfo cem_policy_info();
PolicyInfo random_policy_info();
PolicyInfo blind_policy_info();

}  // namespace cambench
