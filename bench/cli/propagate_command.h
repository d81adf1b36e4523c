// `cambench propagate`: one object from a Cartesian state, CSV of the sampled trajectory on stdout.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace cambench::cli {

// Registers the subcommand; the returned function runs it after parsing and returns the exit code.
std::function<int()> add_propagate_command(CLI::App& app);

}  // namespace cambench::cli
