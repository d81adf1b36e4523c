// The cambench command line as a function: the binary's main and the Python module's
// `python3 -m cambench` both call it; and what the build it belongs to is.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cambench/runner/common.h"
#include "cambench/runner/runner.h"

namespace cambench::cli {

// This binary: version, commit, compiler, build type and flags.
BuildInfo this_build();

// Parses argv, runs the subcommand, returns its exit code; never throws.
int main_with_args(int argc, char** argv);

// The arguments main_with_args was called with (argv[1..]), for a command that hands itself over.
void set_process_arguments(int argc, char** argv);
const std::vector<std::string>& process_arguments();

// `run --python-policy module:Class(...)`: imports each class, registers it in a registry that
// `options` then uses, and adds it to options->policies. Set by the Python module, which can run
// Python in this process; unset in the cambench binary, which hands such a run to
// `python3 -m cambench` (run_command.cpp).
using PythonPolicyLoader = std::function<void(const std::vector<std::string>& specs, RunOptions* options)>;
void set_python_policy_loader(PythonPolicyLoader loader);
const PythonPolicyLoader& python_policy_loader();

}  // namespace cambench::cli
