// What every subcommand shares: exit codes, the usage-error type and strict parsing of CLI values.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cambench::cli {

// Exit codes of SPEC §12.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Bad input from the user (exit 2); other exceptions are failures (exit 1).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A finite number, or a UsageError naming the option.
double parse_number(std::string_view text, std::string_view option);
// A whole number, or a UsageError naming the option.
long long parse_whole_number(std::string_view text, std::string_view option);
// A seed (a whole number >= 0) or a worker-thread count (1..256), or a UsageError naming the option.
std::uint64_t parse_seed(std::string_view text, std::string_view option = "--seed");
int parse_thread_count(std::string_view text);
// `key=value` split at the first '=', or a UsageError naming the option.
std::pair<std::string, std::string> split_key_value(std::string_view text, std::string_view option);
// Exactly `names.size()` comma-separated finite numbers; errors name the option and the field.
std::vector<double> parse_number_list(std::string_view text, std::string_view option,
                                      const std::vector<std::string>& names);

}  // namespace cambench::cli
