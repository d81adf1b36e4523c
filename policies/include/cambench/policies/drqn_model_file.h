// The DRQN model file (design §11) for a set of weights: what DrqnTrainer writes, and what tests and
// benchmarks write for weights of their own.
#pragma once

#include <string>
#include <string_view>

#include "cambench/core/environment.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/policies/drqn.h"

namespace cambench::drqn {

// `training_json`: a JSON object's text for the "training" field ("" for none).
std::string model_file_text(const LstmQParameters<float>& parameters, const EnvironmentOptions& environment,
                            const DrqnOptions& options, std::string_view training_json);

// The weights of a model file (the checks of DrqnModel::load); throws std::runtime_error naming the file
// and field.
LstmQParameters<float> read_model_parameters(const std::string& path);

}  // namespace cambench::drqn
