// `cambench train` (a DRQN from a bank) and `cambench q-values` (a model's Q-values for feature rows,
// to check the network against torch.nn.LSTM + nn.Linear).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace cambench::cli {

std::function<int()> add_train_command(CLI::App& app, const std::string& command_line);
std::function<int()> add_q_values_command(CLI::App& app);

}  // namespace cambench::cli
