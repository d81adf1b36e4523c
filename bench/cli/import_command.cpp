#include "import_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cambench/core/spec_string.h"
#include "cambench/scenarios/importers.h"
#include "cambench/scenarios/scenario.h"
#include "cambench/scenarios/space_navigator.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct ImportArgs {
  std::string format;
  std::vector<std::string> files;
  std::string out;
};

int run_import(const ImportArgs& args) {
  // The CDM importer (a scenario whose TCA falls a lead after t0) is the scenario-bank issue's to add.
  const std::vector<std::string> formats = {"space-navigator"};
  if (args.format != "space-navigator") {
    throw UsageError("--format: '" + args.format +
                     "' is not an import format (valid: " + join_names(formats) + ")");
  }
  if (args.files.empty()) throw UsageError("no input files");
  std::vector<Scenario> bank;
  for (const std::string& file : args.files) {
    bank.push_back(scenario_from_space_navigator(read_space_navigator_file(file)));
  }
  write_bank(args.out, bank);
  std::cerr << "cambench import: wrote " << bank.size() << " scenario(s) to " << args.out << "\n";
  return kExitOk;
}

}  // namespace

std::function<int()> add_import_command(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd =
      app.add_subcommand("import", "Import scenarios from other sources' files into a bank (JSON Lines)");
  cmd->add_option("--format", args->format, "Input format: space-navigator")->required();
  cmd->add_option("files", args->files, "Input files")->required();
  cmd->add_option("--out", args->out, "Bank to write (JSON Lines); written whole or not at all")->required();
  return [args] { return run_import(*args); };
}

}  // namespace cambench::cli
