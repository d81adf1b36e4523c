#include "cli_common.h"

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench_version.h"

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

std::pair<std::uint64_t, std::uint64_t> parse_seed_range(const std::string& text, std::string_view option) {
  const auto colon = text.find(':');
  const std::string first = text.substr(0, colon);
  const std::string last = colon == std::string::npos ? first : text.substr(colon + 1);
  const long long a = parse_whole_number(first, option);
  const long long b = parse_whole_number(last, option);
  if (a < 0 || b < a) {
    throw UsageError(std::string(option) + ": expected A:B with 0 <= A <= B, got " + quoted_value(text));
  }
  return {static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b)};
}

std::pair<std::string, std::string> split_key_value(std::string_view text, std::string_view option) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) {
    throw UsageError(std::string(option) + ": " + quoted_value(text) + " is not key=value");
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
                     " field(s) in " + quoted_value(text));
  }
  std::vector<double> values;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    values.push_back(parse_number(
        fields[k], std::string(option) + " field " + std::to_string(k + 1) + " (" + names[k] + ")"));
  }
  return values;
}

std::vector<std::pair<std::string, std::string>> key_values(const std::vector<std::string>& texts,
                                                            std::string_view option) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& text : texts) out.push_back(split_key_value(text, option));
  return out;
}

BuildInfo this_build() {
  return {CAMBENCH_VERSION, CAMBENCH_GIT_COMMIT, CAMBENCH_COMPILER, CAMBENCH_BUILD_TYPE, CAMBENCH_FLAGS};
}

void add_episode_options(CLI::App* cmd, EpisodeArgs* args, const std::string& threads_doc,
                         const std::string& timings_doc) {
  cmd->add_option(
      "--preset", args->preset,
      "Environment preset: " + join_names(EnvironmentOptions::preset_names()) + " (default paper)");
  cmd->add_option("--env", args->env,
                  "Environment override key=value (repeatable): " + join_names(EnvironmentOptions::keys()));
  cmd->add_option("--threads", args->threads, threads_doc);
  cmd->add_flag("--no-timings", args->no_timings, timings_doc);
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
}

JobOptions job_options(const EpisodeArgs& args, const std::string& command_line) {
  JobOptions o;
  o.preset = args.preset;
  o.environment = key_values(args.env, "--env");
  o.threads = parse_thread_count(args.threads);
  o.timings = !args.no_timings;
  o.progress = !args.quiet;
  o.command_line = command_line;
  o.build = this_build();
  return o;
}

}  // namespace cambench::cli
