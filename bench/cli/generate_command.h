// `cambench generate`: a seeded bank from the retrograde-reconstruction generator.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace cambench::cli {

std::function<int()> add_generate_command(CLI::App& app);

}  // namespace cambench::cli
