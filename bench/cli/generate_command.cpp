#include "generate_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cambench/base/spec_string.h"
#include "cambench/scenarios/generator.h"
#include "cambench/scenarios/scenario.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct GenerateArgs {
  std::string count;
  std::string seed;
  std::vector<std::string> params;
  std::string out;
  std::string threads = "1";
};

int run_generate(const GenerateArgs& args) {
  const long long count = parse_whole_number(args.count, "--count");
  // The bank is made in memory before it is written: a million scenarios is about 1.5 GB.
  if (count < 1 || count > kMaxGeneratedScenarios)
    throw UsageError("--count: must be in 1.." + std::to_string(kMaxGeneratedScenarios));
  const std::uint64_t seed = parse_seed(args.seed);
  const int threads = parse_thread_count(args.threads);
  GeneratorOptions options;
  apply_overrides(key_values(args.params, "--param"), "--param", &options);
  const std::vector<Scenario> bank = generate_bank(options, seed, count, threads);
  write_bank(args.out, bank);
  std::cerr << "cambench generate: wrote " << bank.size() << " scenario(s) to " << args.out << "\n";
  return kExitOk;
}

}  // namespace

std::function<int()> add_generate_command(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "Generate a seeded scenario bank (JSON Lines), design §10");
  cmd->add_option("--count", args->count, "Number of scenarios")->required();
  cmd->add_option("--seed", args->seed, "Master seed")->required();
  cmd->add_option(
      "--param", args->params,
      "Generator parameter key=value (repeatable): " + join_names(GeneratorOptions::parameter_names()));
  cmd->add_option("--threads", args->threads, "Worker threads (the bank is the same for any count)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Bank to write; written whole or not at all")->required();
  return [args] { return run_generate(*args); };
}

}  // namespace cambench::cli
