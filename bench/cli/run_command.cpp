#include "run_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/cli/main.h"
#include "cambench/env/environment.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/plugin.h"
#include "cambench/policies/registry.h"
#include "cambench/runner/cluster.h"
#include "cambench/runner/runner.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct RunArgs {
  std::string bank;
  std::vector<std::string> policies;
  std::string seeds = "0:0";
  std::vector<std::string> plugins;
  std::vector<std::string> python_policies;
  std::string out;
  std::string shard;
  EpisodeArgs episode;
};

// "K/N" with 0 <= K < N <= kMaxRunShards, checked here before the numbers are narrowed to int.
std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw UsageError("--shard: expected K/N (shard K of N, from 0), got '" + text + "'");
  const long long k = parse_whole_number(text.substr(0, slash), "--shard");
  const long long n = parse_whole_number(text.substr(slash + 1), "--shard");
  if (n < 1 || n > kMaxRunShards || k < 0 || k >= n)
    throw UsageError("--shard: K/N with 0 <= K < N <= " + std::to_string(kMaxRunShards) + ", got '" + text +
                     "'");
  return {static_cast<int>(k), static_cast<int>(n)};
}

#ifdef CAMBENCH_PYTHON_PATH
// The folder holding the `cambench` package that goes with this binary: the one `cmake --install` put
// beside it (prefix/bin/cambench and prefix/<site folder>/cambench), else the build's own; empty when
// neither is there (a binary copied elsewhere, a build folder removed), and then the interpreter's
// own path decides, as for a package installed by pip.
std::string python_package_folder() {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = (exe.parent_path() / CAMBENCH_PYTHON_INSTALLED_PATH).lexically_normal();
    if (fs::exists(installed / "cambench" / "__init__.py", error)) return installed.string();
  }
  if (fs::exists(fs::path(CAMBENCH_PYTHON_PATH) / "cambench" / "__init__.py", error))
    return CAMBENCH_PYTHON_PATH;
  return "";
}
#endif

// The cambench binary does not embed Python: a run with Python policies becomes `python3 -m cambench`
// with the same arguments, the package that goes with this binary first on the path. Returns only on
// failure.
[[noreturn]] void hand_over_to_python() {
#ifdef CAMBENCH_PYTHON_PATH
  if (std::string path = python_package_folder(); !path.empty()) {
    if (const char* old = std::getenv("PYTHONPATH"); old && *old) path += std::string(":") + old;
    ::setenv("PYTHONPATH", path.c_str(), 1);
  }
  std::vector<std::string> args{CAMBENCH_PYTHON_EXECUTABLE, "-m", "cambench"};
  for (const std::string& a : process_arguments()) args.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  throw std::runtime_error(std::string("--python-policy: cannot start ") + CAMBENCH_PYTHON_EXECUTABLE + ": " +
                           std::strerror(errno));
#else
  throw UsageError(
      "--python-policy: this cambench was built without its Python module (install pybind11-dev and "
      "python3-dev, then configure again)");
#endif
}

int run_run(const RunArgs& args, const std::string& command_line) {
  if (args.policies.empty() && args.python_policies.empty())
    throw UsageError("--policy: at least one policy is needed (--policy or --python-policy)");
  if (!args.python_policies.empty() && process_count() > 1)
    throw UsageError("--python-policy: not in an MPI job (run Python policies in one process)");
  if (!args.python_policies.empty() && !python_policy_loader()) hand_over_to_python();
  RunOptions o;
  static_cast<JobOptions&>(o) = job_options(args.episode, command_line);
  o.bank_path = args.bank;
  o.policies = args.policies;
  o.plugins = args.plugins;
  std::tie(o.first_seed, o.last_seed) = parse_seed_range(args.seeds, "--seeds");
  o.out_dir = args.out;
  if (!args.shard.empty()) std::tie(o.shard_index, o.shard_count) = parse_shard(args.shard);
  if (!args.python_policies.empty()) python_policy_loader()(args.python_policies, &o);
  const RunReport report = run_benchmark(o);
  if (report.served) return kExitOk;  // a worker of an MPI job: rank 0 reports
  // The full report unless --quiet; its first line is the brief one.
  std::cerr << "cambench run: " << (args.episode.quiet ? report.BriefReport() + "\n" : report.FullReport());
  return kExitOk;
}

int run_policies(const std::vector<std::string>& plugins) {
  for (const std::string& plugin : plugins) {
    try {
      load_plugin(plugin, global_policy_registry());
    } catch (const PluginError& e) {
      throw UsageError(std::string("--plugin: ") + e.what());
    }
  }
  std::cout << "policy,parameter,type,default,doc\n";
  for (const PolicyInfo* p : global_policy_registry().policies()) {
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
  cmd->add_option("--policy", args->policies, "Policy spec, e.g. noop or noop(wait_days=0.05) (repeatable)");
  cmd->add_option("--python-policy", args->python_policies,
                  "A Python policy class, module:Class or module:Class(key=value,...), run beside the others "
                  "(repeatable; docs/python.md)");
  cmd->add_option("--seeds", args->seeds, "Seeds A:B, both included (default 0:0)");
  add_episode_options(cmd, &args->episode, "Worker threads (the files are the same for any count)",
                      "Leave the decision-latency columns empty, so that the files are byte-reproducible");
  cmd->add_option("--out", args->out, "Results folder (an interrupted run resumes with the same command)")
      ->required();
  cmd->add_option("--plugin", args->plugins, "Shared library registering more policies (repeatable)");
  cmd->add_option("--shard", args->shard,
                  "K/N: only shard K (from 0) of N of the run, for job arrays; `cambench merge` joins the N");
  return [args, command_line] { return run_run(*args, command_line); };
}

std::function<int()> add_merge_command(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the folders of a run's shards (run --shard K/N) into the folder of the whole run");
  cmd->add_option("shards", args->shard_dirs, "The shards' results folders, one of each K")->required();
  cmd->add_option("--out", args->out_dir, "The merged results folder (new or empty)")->required();
  return [args, command_line] {
    args->command_line = command_line;
    args->build = this_build();
    const RunReport report = merge_runs(*args);
    std::cerr << "cambench merge: " << report.episodes << " episode(s) from " << args->shard_dirs.size()
              << " shard(s) in " << args->out_dir << "/episodes.csv\n";
    return kExitOk;
  };
}

std::function<int()> add_policies_command(CLI::App& app) {
  auto plugins = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("policies", "List the registered policies and their parameters (CSV)");
  cmd->add_option("--plugin", *plugins, "Shared library registering more policies (repeatable)");
  return [plugins] { return run_policies(*plugins); };
}

}  // namespace cambench::cli
