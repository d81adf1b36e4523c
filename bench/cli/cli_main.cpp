// The command line as a function (design §12), so that the Python module runs the very same
// commands (`python3 -m cambench ...`, which can also run Python policies). Exit 0 ok, 1 failure,
// 2 usage.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <map>

#include "cambench/base/format.h"
#include "cambench/cli/main.h"
#include "cambench/runner/cluster.h"
#include "cambench_version.h"
#include "cli_common.h"
#include "generate_command.h"
#include "import_command.h"
#include "pc_command.h"
#include "propagate_command.h"
#include "reproduce_command.h"
#include "run_command.h"
#include "screen_command.h"
#include "train_command.h"

namespace {

// Output that could not be written (a full disk, /dev/full) is a failure, said once here for every
// command: a table cut short must not pass for a whole one.
int output_checked(const std::string& command, int code) {
  std::cout.flush();
  if (std::fflush(stdout) == 0 && std::cout && !std::ferror(stdout)) return code;
  std::cerr << "cambench " << command << ": error: standard output could not be written\n";
  return code == cambench::cli::kExitOk ? cambench::cli::kExitFailure : code;
}

int run(int argc, char** argv) {
  using namespace cambench::cli;
  set_process_arguments(argc, argv);
  CLI::App app{"cambench: a benchmark harness for spacecraft collision-avoidance-maneuver policies",
               "cambench"};
  app.set_version_flag("--version", std::string("cambench ") + CAMBENCH_VERSION + " (commit " +
                                        CAMBENCH_GIT_COMMIT + ", " + CAMBENCH_COMPILER + ", " +
                                        CAMBENCH_BUILD_TYPE +
                                        (cambench::built_with_mpi() ? ", MPI" : ", no MPI") + ")");
  app.require_subcommand(1);

  std::map<std::string, std::function<int()>> commands;
  commands["generate"] = add_generate_command(app);
  commands["propagate"] = add_propagate_command(app);
  commands["pc"] = add_pc_command(app);
  commands["screen"] = add_screen_command(app);
  commands["import"] = add_import_command(app);
  std::string command_line;
  for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);
  commands["run"] = add_run_command(app, command_line);
  commands["merge"] = add_merge_command(app, command_line);
  commands["policies"] = add_policies_command(app);
  commands["train"] = add_train_command(app, command_line);
  commands["q-values"] = add_q_values_command(app);
  commands["reproduce"] = add_reproduce_command(app, command_line);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  for (CLI::App* sub : app.get_subcommands()) {
    // In an MPI job `run`, `train` and `reproduce` spread over the processes; any other command runs
    // once, on rank 0.
    const std::string& name = sub->get_name();
    if (cambench::process_count() > 1 && name != "run" && name != "train" && name != "reproduce") {
      if (cambench::process_rank() != 0) return kExitOk;
      std::cerr << "cambench " << name << ": runs in one of the job's " << cambench::process_count()
                << " processes (only `run`, `train` and `reproduce` spread over mpirun's processes)\n";
    }
    try {
      return output_checked(sub->get_name(), commands.at(sub->get_name())());
    } catch (const cambench::UsageError& e) {
      // In an MPI job rank 0 says what went wrong, the other ranks' failures included.
      if (cambench::process_rank() == 0)
        std::cerr << "cambench " << sub->get_name() << ": " << cambench::printable_message(e.what()) << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      if (cambench::process_rank() == 0)
        std::cerr << "cambench " << sub->get_name() << ": error: " << cambench::printable_message(e.what())
                  << "\n";
      return kExitFailure;
    }
  }
  return kExitUsage;
}

}  // namespace

namespace cambench::cli {

namespace {
std::vector<std::string>& arguments() {
  static std::vector<std::string> args;
  return args;
}
PythonPolicyLoader& loader() {
  static PythonPolicyLoader l;
  return l;
}
}  // namespace

void set_process_arguments(int argc, char** argv) {
  arguments().assign(argv + std::min(argc, 1), argv + argc);
}
const std::vector<std::string>& process_arguments() { return arguments(); }
void set_python_policy_loader(PythonPolicyLoader l) { loader() = std::move(l); }
const PythonPolicyLoader& python_policy_loader() { return loader(); }

int main_with_args(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cambench: error: " << cambench::printable_message(e.what()) << "\n";
  } catch (...) {
    std::cerr << "cambench: unknown error\n";
  }
  return kExitFailure;
}

}  // namespace cambench::cli
