#include "cli_common.h"

#include "cambench/core/spec_string.h"

namespace cambench::cli {

double parse_number(std::string_view text, std::string_view option) {
  try {
    return parse_finite_double(text, option);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

long long parse_whole_number(std::string_view text, std::string_view option) {
  try {
    return parse_integer(text, option);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

std::uint64_t parse_seed(std::string_view text, std::string_view option) {
  const long long seed = parse_whole_number(text, option);
  if (seed < 0) throw UsageError(std::string(option) + ": must not be negative");
  return static_cast<std::uint64_t>(seed);
}

int parse_thread_count(std::string_view text) {
  const long long threads = parse_whole_number(text, "--threads");
  if (threads < 1 || threads > 256) throw UsageError("--threads: must be in 1..256");
  return static_cast<int>(threads);
}

std::pair<std::string, std::string> split_key_value(std::string_view text, std::string_view option) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) {
    throw UsageError(std::string(option) + ": '" + std::string(text) + "' is not key=value");
  }
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

std::vector<double> parse_number_list(std::string_view text, std::string_view option,
                                      const std::vector<std::string>& names) {
  const std::vector<std::string_view> fields = split(text, ',');
  std::string expected;
  for (const std::string& n : names) expected += (expected.empty() ? "" : ",") + n;
  if (fields.size() != names.size()) {
    throw UsageError(std::string(option) + ": expected " + std::to_string(names.size()) +
                     " comma-separated numbers " + expected + ", got " + std::to_string(fields.size()) +
                     " field(s) in '" + std::string(text) + "'");
  }
  std::vector<double> values;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    values.push_back(parse_number(
        fields[k], std::string(option) + " field " + std::to_string(k + 1) + " (" + names[k] + ")"));
  }
  return values;
}

}  // namespace cambench::cli
