#include "run_command.h"

#include <iostream>
#include <memory>
#include <vector>

#include "cambench/core/environment.h"
#include "cambench/core/format.h"
#include "cambench/core/spec_string.h"
#include "cambench/policies/plugin.h"
#include "cambench/policies/registry.h"
#include "cambench/runner/runner.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct RunArgs {
  std::string bank;
  std::vector<std::string> policies;
  std::string seeds = "0:0";
  std::vector<std::string> plugins;
  std::string out;
  EpisodeArgs episode;
};

int run_run(const RunArgs& args, const std::string& command_line) {
  RunOptions o;
  static_cast<JobOptions&>(o) = job_options(args.episode, command_line);
  o.bank_path = args.bank;
  o.policies = args.policies;
  o.plugins = args.plugins;
  std::tie(o.first_seed, o.last_seed) = parse_seed_range(args.seeds, "--seeds");
  o.out_dir = args.out;
  const RunReport report = run_benchmark(o);
  std::cerr << "cambench run: " << report.episodes << " episode(s) in " << args.out << "/episodes.csv";
  if (report.resumed > 0) std::cerr << " (" << report.resumed << " found finished)";
  if (report.errors > 0) std::cerr << ", " << report.errors << " failed (status=error)";
  std::cerr << "\n";
  return kExitOk;
}

int run_policies(const std::vector<std::string>& plugins) {
  for (const std::string& plugin : plugins) {
    try {
      load_plugin(plugin, PolicyRegistry::global());
    } catch (const PluginError& e) {
      throw UsageError(std::string("--plugin: ") + e.what());
    }
  }
  std::cout << "policy,parameter,type,default,doc\n";
  for (const PolicyInfo* p : PolicyRegistry::global().policies()) {
    std::cout << p->name << ",,,," << csv_field(p->doc) << "\n";
    for (const PolicyParameter& q : p->parameters) {
      std::cout << p->name << "," << q.name << "," << to_string(q.type) << "," << csv_field(q.default_value)
                << "," << csv_field(q.doc) << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run policies on a bank over seeds: episodes.csv, summary.csv, pairwise.csv, provenance.json");
  cmd->add_option("--bank", args->bank, "Scenario bank (JSON Lines)")->required();
  cmd->add_option("--policy", args->policies, "Policy spec, e.g. noop or noop(wait_days=0.05) (repeatable)")
      ->required();
  cmd->add_option("--seeds", args->seeds, "Seeds A:B, both included (default 0:0)");
  add_episode_options(cmd, &args->episode, "Worker threads (the files are the same for any count)",
                      "Leave the decision-latency columns empty, so that the files are byte-reproducible");
  cmd->add_option("--out", args->out, "Results folder (an interrupted run resumes with the same command)")
      ->required();
  cmd->add_option("--plugin", args->plugins, "Shared library registering more policies (repeatable)");
  return [args, command_line] { return run_run(*args, command_line); };
}

std::function<int()> add_policies_command(CLI::App& app) {
  auto plugins = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("policies", "List the registered policies and their parameters (CSV)");
  cmd->add_option("--plugin", *plugins, "Shared library registering more policies (repeatable)");
  return [plugins] { return run_policies(*plugins); };
}

}  // namespace cambench::cli
