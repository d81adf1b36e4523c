#include "import_command.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cambench/core/force_model.h"
#include "cambench/core/format.h"
#include "cambench/core/spec_string.h"
#include "cambench/scenarios/cdm.h"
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
  std::string lead_days = "1";
  std::string force_model = "j2";
  std::string hbr;
};

int run_import(const ImportArgs& args) {
  const std::vector<std::string> formats = {"cdm", "space-navigator"};
  if (std::find(formats.begin(), formats.end(), args.format) == formats.end()) {
    throw UsageError("--format: " + quoted_value(args.format) +
                     " is not an import format (valid: " + join_names(formats) + ")");
  }
  if (args.files.empty()) throw UsageError("no input files");
  CdmImportOptions cdm_options;
  cdm_options.lead_days = parse_number(args.lead_days, "--lead-days");
  if (!(cdm_options.lead_days > 0.0)) throw UsageError("--lead-days: must be positive");
  try {
    (void)ForceModel::parse(args.force_model);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--force-model: ") + e.what());
  }
  cdm_options.force_model = args.force_model;
  if (!args.hbr.empty()) {
    cdm_options.hbr_m = parse_number(args.hbr, "--hbr");
    if (!(*cdm_options.hbr_m > 0.0)) throw UsageError("--hbr: must be positive");
  }
  std::vector<Scenario> bank;
  std::map<std::string, std::string> file_of_id;
  for (const std::string& file : args.files) {
    if (args.format == "cdm") {
      const Cdm cdm = read_cdm_file(file);
      // As `pc` says it: a radius to give is a usage error (exit 2), in both commands.
      if (!cdm.hbr_m(cdm_options.hbr_m))
        throw UsageError(file + ": no hard-body radius (no HBR key, no COMMENT HBR line): give --hbr");
      bank.push_back(scenario_from_cdm(cdm, cdm_options));
      // Written as given (the bank keeps the source's covariance), but not silently.
      for (const std::string& note : cdm_covariance_notes(cdm))
        std::cerr << "cambench import: " << file << ": " << note << "; written as given\n";
    } else {
      bank.push_back(scenario_from_space_navigator(read_space_navigator_file(file)));
    }
    // A bank `run` would refuse is not written (issue 19).
    const auto [at, fresh] = file_of_id.emplace(bank.back().id, file);
    if (!fresh)
      throw UsageError("scenario id '" + bank.back().id + "' comes from two files (" + at->second + " and " +
                       file + "): a bank's ids are unique");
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
  cmd->add_option("--format", args->format, "Input format: cdm or space-navigator")->required();
  cmd->add_option("--lead-days", args->lead_days, "cdm: the TCA falls this long after the epoch")
      ->capture_default_str();
  cmd->add_option("--force-model", args->force_model, "cdm: dynamics carrying the objects back from the TCA")
      ->capture_default_str();
  cmd->add_option("--hbr", args->hbr, "cdm: hard-body radius in m (overrides the CDM's)");
  cmd->add_option("files", args->files, "Input files")->required();
  cmd->add_option("--out", args->out, "Bank to write (JSON Lines); written whole or not at all")->required();
  return [args] { return run_import(*args); };
}

}  // namespace cambench::cli
