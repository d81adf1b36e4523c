// `cambench import`: scenarios from other sources' files into a bank.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace cambench::cli {

std::function<int()> add_import_command(CLI::App& app);

}  // namespace cambench::cli
