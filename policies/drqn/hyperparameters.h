// The "hyperparameters" object of a model file (design §11): every DrqnOptions field by its drqn(...)
// parameter name, with the optimiser and loss they configure.
#pragma once

#include <nlohmann/json.hpp>

#include "cambench/drqn/drqn.h"

namespace cambench::drqn {

nlohmann::json hyperparameters_json(const DrqnOptions& options);

}  // namespace cambench::drqn
