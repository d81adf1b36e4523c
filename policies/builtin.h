// The built-in policies' registry entries (each policy lives in its own folder).
#pragma once

#include "cambench/policies/registry.h"

namespace cambench {

PolicyInfo noop_policy_info();

}  // namespace cambench
