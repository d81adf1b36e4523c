#include "import_command.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cambench/astro/force_model.h"
#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/scenarios/cdm.h"
#include "cambench/scenarios/importers.h"
#include "cambench/scenarios/scenario.h"
#include "cambench/scenarios/space_navigator.h"
#include "cli_common.h"
#include "screen_command.h"

namespace cambench::cli {
namespace {

struct ImportArgs {
  std::string format;
  std::vector<std::string> files;
  std::string out;
  std::string lead_days = "1";
  std::string force_model = "j2";
  std::string hbr;
  std::string fuel = "10";
  std::string debris_motion = "force-model";
  ScreeningArgs screening;  // tle
};

// --format tle: screen, then one scenario per conjunction (scenarios_from_screening).
int run_tle_import(const ImportArgs& args) {
  TleImportOptions options;
  options.lead_days = parse_number(args.lead_days, "--lead-days");
  options.force_model = args.force_model;
  if (!args.hbr.empty()) options.hbr_m = parse_number(args.hbr, "--hbr");
  options.fuel_mps = parse_number(args.fuel, "--fuel");
  options.debris_motion = args.debris_motion;
  if (std::string why; !options.IsValid(&why)) throw UsageError(why);
  ScreeningArgs screening = args.screening;
  screening.against = args.files;
  ScreeningJob job = run_screening(screening);
  report_screening(job, std::cerr);
  // Objects moving together have no encounter to avoid (no relative velocity, no encounter plane).
  std::vector<ScreenedConjunction>& found = job.result.conjunctions;
  const auto moving =
      std::remove_if(found.begin(), found.end(), [](const ScreenedConjunction& c) { return c.co_moving; });
  if (moving != found.end()) {
    std::cerr << "cambench import: " << (found.end() - moving)
              << " co-moving pair(s) left out: no encounter to avoid\n";
    found.erase(moving, found.end());
  }
  const std::string protected_source =
      args.screening.protected_file.empty() ? "--line1/--line2" : args.screening.protected_file;
  const std::vector<Scenario> bank =
      scenarios_from_screening(job.protected_object, protected_source, job.candidates, job.candidate_files,
                               job.result.conjunctions, job.options.mode, options);
  if (bank.empty())
    throw UsageError("no conjunction within --threshold-m: no scenario to write (nothing written)");
  write_bank(args.out, bank);
  std::cerr << "cambench import: wrote " << bank.size() << " scenario(s) to " << args.out << "\n";
  return kExitOk;
}

int run_import(const ImportArgs& args, const CLI::App& command) {
  const std::vector<std::string> formats = {"cdm", "space-navigator", "tle"};
  if (std::find(formats.begin(), formats.end(), args.format) == formats.end()) {
    throw UsageError("--format: " + quoted_value(args.format) +
                     " is not an import format (valid: " + join_names(formats) + ")");
  }
  if (args.files.empty()) throw UsageError("no input files");
  try {
    (void)ForceModel::parse(args.force_model);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--force-model: ") + e.what());
  }
  if (args.format == "tle") return run_tle_import(args);
  std::vector<std::string> tle_only = screening_options_given(command);
  for (const char* name : {"--fuel", "--debris-motion"}) {
    if (command.count(name) > 0) tle_only.emplace_back(name);
  }
  if (!tle_only.empty()) throw UsageError(tle_only.front() + " applies to --format tle");
  CdmImportOptions cdm_options;
  cdm_options.lead_days = parse_number(args.lead_days, "--lead-days");
  cdm_options.force_model = args.force_model;
  if (!args.hbr.empty()) cdm_options.hbr_m = parse_number(args.hbr, "--hbr");
  if (std::string why; !cdm_options.IsValid(&why)) throw UsageError(why);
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
    // A bank `run` would refuse is not written: a bank that can be written can be run.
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
  cmd->add_option("--format", args->format, "Input format: cdm, space-navigator or tle")->required();
  cmd->add_option("--lead-days", args->lead_days, "cdm, tle: the TCA falls this long after the epoch")
      ->capture_default_str();
  cmd->add_option("--force-model", args->force_model,
                  "cdm, tle: dynamics carrying the objects back from the TCA (tle: with the wgs72 constants)")
      ->capture_default_str();
  cmd->add_option("--hbr", args->hbr, "cdm: hard-body radius in m (overrides the CDM's); tle: default 10");
  cmd->add_option("--fuel", args->fuel, "tle: the protected object's delta-v budget (m/s)")
      ->capture_default_str();
  cmd->add_option("--debris-motion", args->debris_motion,
                  "tle: force-model (debris placed to keep SGP4's encounters) or sgp4 (debris moved by SGP4)")
      ->capture_default_str();
  add_screening_options(cmd, &args->screening, false);
  cmd->add_option("files", args->files, "Input files (tle: the element sets screened against)")->required();
  cmd->add_option("--out", args->out, "Bank to write (JSON Lines); written whole or not at all")->required();
  return [args, cmd] { return run_import(*args, *cmd); };
}

}  // namespace cambench::cli
