// `cambench pc`: collision probability of CDMs or of an encounter plane, CSV on stdout.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace cambench::cli {

std::function<int()> add_pc_command(CLI::App& app);

}  // namespace cambench::cli
