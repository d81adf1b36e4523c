// The DRQN model file (design §11) for a set of weights: what DrqnTrainer writes, and what tests and
// benchmarks write for weights of their own.
#pragma once

#include <string>
#include <string_view>

#include "cambench/drqn/drqn.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/env/environment.h"

namespace cambench::drqn {

// `training_json`: a JSON object's text for the "training" field ("" for none).
std::string model_file_text(const LstmQParameters<float>& parameters, const EnvironmentOptions& environment,
                            const DrqnOptions& options, std::string_view training_json);

// The weights of a model file (the checks of DrqnModel::load); throws std::runtime_error naming the file
// and field.
LstmQParameters<float> read_model_parameters(const std::string& path);

// `cambench q-values`: the model's Q-values, as CSV `row,greedy_action,q0,...`, for feature rows given
// as text (comma-separated numbers, one row per decision, the LSTM state carried from row to row; a
// first line of names only is a header, blank lines are skipped). Throws std::invalid_argument
// "SOURCE:LINE: what" for a row that is not numbers or has the wrong width, and for no rows at all.
std::string q_values_csv(DrqnModel& model, std::string_view rows, const std::string& source);

}  // namespace cambench::drqn
