#include "reproduce_command.h"

#include <iostream>
#include <memory>
#include <thread>

#include "cambench/runner/cluster.h"
#include "cambench/runner/reproduce.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct ReproduceArgs {
  bool quick = false;
  std::string out;
  std::string seed = "2023";
  std::string threads;
  bool quiet = false;
  bool no_analysis = false;
  std::string python = "/usr/bin/python3";
  std::string analysis_dir = CAMBENCH_ANALYSIS_DIR;
};

int run_reproduce(const ReproduceArgs& args, const std::string& command_line) {
  ReproduceOptions o;
  o.quick = args.quick;
  o.out_dir = args.out;
  o.seed = parse_seed(args.seed);
  o.threads = args.threads.empty() ? static_cast<int>(std::max(1U, std::thread::hardware_concurrency()))
                                   : parse_thread_count(args.threads);
  o.progress = !args.quiet;
  o.analysis = !args.no_analysis;
  o.python = args.python;
  o.analysis_dir = args.analysis_dir;
  o.command_line = command_line;
  o.build = this_build();
  run_reproduction(o);
  if (process_rank() != 0) return kExitOk;  // a worker of an MPI job: rank 0 reports
  std::cerr << "cambench reproduce: done; " << args.out << "/tables/summary.md, " << args.out
            << "/figures/\n";
  return kExitOk;
}

}  // namespace

std::function<int()> add_reproduce_command(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "The paper's experiments end to end: banks, DRQN trainings, grid search, benchmark, figures");
  cmd->add_flag("--quick", args->quick, "Small sizes: a few minutes on 2 cores (what the quickstart runs)");
  cmd->add_option("--out", args->out, "Folder for everything (an interrupted reproduction resumes)")
      ->required();
  cmd->add_option("--seed", args->seed, "Master seed (default 2023)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: the machine's cores)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->add_flag("--no-analysis", args->no_analysis, "Skip the figures and tables (analysis/)");
  cmd->add_option("--python", args->python, "Python for analysis/ (default /usr/bin/python3)");
  cmd->add_option("--analysis-dir", args->analysis_dir,
                  "The analysis scripts' folder (default: the source tree's)");
  return [args, command_line] { return run_reproduce(*args, command_line); };
}

}  // namespace cambench::cli
