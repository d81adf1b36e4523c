// What every subcommand shares: exit codes, strict parsing of CLI values, this build's record, and the
// options that run, train and reproduce have in common. Bad input is a cambench::UsageError (exit 2).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cambench/cli/main.h"
#include "cambench/runner/common.h"

namespace cambench::cli {

// Exit codes of design §12.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// A finite number, or a UsageError naming the option.
double parse_number(std::string_view text, std::string_view option);
// A whole number, or a UsageError naming the option.
long long parse_whole_number(std::string_view text, std::string_view option);
// A seed (a whole number >= 0) or a worker-thread count (1..256), or a UsageError naming the option.
std::uint64_t parse_seed(std::string_view text, std::string_view option = "--seed");
int parse_thread_count(std::string_view text);
// Seeds "A:B" (both included) or "A": the first and the last, or a UsageError naming the option.
std::pair<std::uint64_t, std::uint64_t> parse_seed_range(const std::string& text, std::string_view option);
// `key=value` split at the first '=', or a UsageError naming the option.
std::pair<std::string, std::string> split_key_value(std::string_view text, std::string_view option);
// Exactly `names.size()` comma-separated finite numbers; errors name the option and the field.
std::vector<double> parse_number_list(std::string_view text, std::string_view option,
                                      const std::vector<std::string>& names);
// Each text split by split_key_value.
std::vector<std::pair<std::string, std::string>> key_values(const std::vector<std::string>& texts,
                                                            std::string_view option);

// The options of the commands that run episodes (run, train): --preset, --env, --threads, --no-timings,
// --quiet, and the environment they give.
struct EpisodeArgs {
  std::string preset = "paper";
  std::vector<std::string> env;
  std::string threads = "1";
  bool no_timings = false;
  bool quiet = false;
};
// `threads_doc` says what the threads share out (episodes, sweep points); `timings_doc` what is left
// empty without timings.
void add_episode_options(CLI::App* command, EpisodeArgs* args, const std::string& threads_doc,
                         const std::string& timings_doc);
// The options they give, with this build and the command line; throws UsageError.
JobOptions job_options(const EpisodeArgs& args, const std::string& command_line);

}  // namespace cambench::cli
