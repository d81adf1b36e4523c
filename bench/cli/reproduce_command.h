// `cambench reproduce [--quick] --out DIR` (design §14).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace cambench::cli {

std::function<int()> add_reproduce_command(CLI::App& app, const std::string& command_line);

}  // namespace cambench::cli
