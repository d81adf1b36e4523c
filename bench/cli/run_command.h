// `cambench run` (the benchmark), `cambench merge` (a run's shards joined) and `cambench policies`
// (what can be run).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace cambench::cli {

std::function<int()> add_run_command(CLI::App& app, const std::string& command_line);
std::function<int()> add_policies_command(CLI::App& app);
std::function<int()> add_merge_command(CLI::App& app, const std::string& command_line);

}  // namespace cambench::cli
