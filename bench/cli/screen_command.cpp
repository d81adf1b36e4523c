#include "screen_command.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>

#include "cambench/astro/time.h"
#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cli_common.h"

namespace cambench::cli {

namespace {

// --catalog as a TLE writes it (five characters, Alpha-5 allowed) or as the CSVs write an Alpha-5
// number (A0001 as 100001, up to Z9999, 339999), so that a number read off a table selects its set.
std::int64_t catalog_option(const std::string& text) {
  if (text.size() == 6 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const std::int64_t number = std::stoll(text);
    if (number >= 100000 && number <= 339999) return number;
    throw std::invalid_argument(quoted_value(text) +
                                " is beyond the Alpha-5 numbers (100000 to 339999, A0000 to Z9999)");
  }
  return parse_catalog_number(text);
}

}  // namespace

TwoLineElementSet select_element_set(const std::string& file, const std::string& catalog,
                                     const std::string& line1, const std::string& line2,
                                     const std::string& file_option) {
  if (!line1.empty() || !line2.empty()) {
    if (line1.empty() || line2.empty()) throw UsageError("--line1 and --line2 go together");
    if (!file.empty()) throw UsageError(file_option + " and --line1/--line2 exclude each other");
    if (!catalog.empty())
      throw UsageError("--catalog selects from a " + file_option + " file, not from --line1/--line2");
    return parse_tle(line1, line2, {"--line1/--line2", 1});
  }
  if (file.empty()) throw UsageError(file_option + " FILE (or --line1 and --line2) is required");
  const std::vector<TwoLineElementSet> sets = read_tle_file(file);
  if (sets.empty()) throw UsageError(file_option + ": " + file + " holds no element set");
  if (catalog.empty()) {
    if (sets.size() == 1) return sets.front();
    throw UsageError(file_option + ": " + file + " holds " + std::to_string(sets.size()) +
                     " element sets: choose one with --catalog NUMBER");
  }
  std::int64_t number = 0;
  try {
    number = catalog_option(catalog);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--catalog: ") + e.what());
  }
  const TwoLineElementSet* found = nullptr;
  for (const TwoLineElementSet& tle : sets) {
    if (tle.catalog_number != number) continue;
    // A snapshot holds one set per object; of several, the latest epoch is the one to use.
    if (found == nullptr || tle.epoch_mjd2000 > found->epoch_mjd2000) found = &tle;
  }
  if (found == nullptr) {
    throw UsageError("--catalog: object " + catalog + " is not in " + file + " (" +
                     std::to_string(sets.size()) + " element sets)");
  }
  return *found;
}

namespace {
const std::vector<std::string> kScreeningOptionNames = {"--protected",   "--catalog", "--line1",
                                                        "--line2",       "--start",   "--duration",
                                                        "--threshold-m", "--threads", "--sgp4-mode"};
}  // namespace

std::vector<std::string> screening_options_given(const CLI::App& command) {
  std::vector<std::string> given;
  for (const std::string& name : kScreeningOptionNames) {
    if (command.count(name) > 0) given.push_back(name);
  }
  return given;
}

void add_screening_options(CLI::App* cmd, ScreeningArgs* args, bool against_option) {
  cmd->add_option("--protected", args->protected_file, "The protected object's element sets (a TLE file)");
  cmd->add_option("--catalog", args->catalog,
                  "The protected object in that file (NORAD number; Alpha-5 as A0001 or 100001)");
  cmd->add_option("--line1", args->line1, "The protected object as two lines instead of a file");
  cmd->add_option("--line2", args->line2, "Its line 2");
  if (against_option)
    cmd->add_option("--against", args->against, "TLE files of the objects to screen against")->required();
  cmd->add_option("--start", args->start,
                  "Window start, UTC YYYY-MM-DDThh:mm:ss (default: the protected set's epoch)");
  cmd->add_option("--duration", args->duration_s, "Window length in seconds, up to 30 days")
      ->capture_default_str();
  cmd->add_option("--threshold-m", args->threshold_m, "Report closest approaches within this distance (m)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads the candidates are shared out on (same output)")
      ->capture_default_str();
  cmd->add_option("--sgp4-mode", args->sgp4_mode, "SGP4 operation mode: i (improved) or a (AFSPC)")
      ->capture_default_str();
}

Sgp4Mode parse_sgp4_mode(const std::string& text) {
  if (text == "i") return Sgp4Mode::kImproved;
  if (text == "a") return Sgp4Mode::kAfspc;
  throw UsageError("--sgp4-mode: " + quoted_value(text) + " is not a mode (valid: i, a)");
}

ScreeningJob run_screening(const ScreeningArgs& args) {
  ScreeningJob job;
  job.protected_object =
      select_element_set(args.protected_file, args.catalog, args.line1, args.line2, "--protected");
  job.options.mode = parse_sgp4_mode(args.sgp4_mode);
  job.options.start_mjd2000 = job.protected_object.epoch_mjd2000;
  if (!args.start.empty()) {
    try {
      job.options.start_mjd2000 = parse_utc_to_mjd2000(args.start);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--start: ") + e.what());
    }
  }
  job.options.duration_s = parse_number(args.duration_s, "--duration");
  job.options.threshold_m = parse_number(args.threshold_m, "--threshold-m");
  job.options.threads = parse_thread_count(args.threads);
  std::string why;
  if (!job.options.IsValid(&why)) {
    if (why.rfind("duration_s", 0) == 0) throw UsageError("--duration: must be in (0, 2592000] s (30 days)");
    if (why.rfind("threshold_m", 0) == 0) throw UsageError("--threshold-m: must be in (0, 1e7] m");
    if (why.rfind("start", 0) == 0) throw UsageError("--start: must be within a century of 2000");
    throw UsageError(why);
  }
  // One set per catalog number: a later file's or a later epoch's set replaces an earlier one.
  std::map<std::int64_t, std::size_t> slot_of;
  for (const std::string& file : args.against) {
    for (TwoLineElementSet& tle : read_tle_file(file)) {
      const auto [it, fresh] = slot_of.emplace(tle.catalog_number, job.candidates.size());
      if (fresh) {
        job.candidates.push_back(std::move(tle));
        job.candidate_files.push_back(file);
        continue;
      }
      ++job.duplicates_dropped;
      if (tle.epoch_mjd2000 >= job.candidates[it->second].epoch_mjd2000) {
        job.candidates[it->second] = std::move(tle);
        job.candidate_files[it->second] = file;
      }
    }
  }
  job.result = screen_conjunctions(job.protected_object, job.candidates, job.options);
  return job;
}

void report_screening(const ScreeningJob& job, std::ostream& out) {
  out << "screen: " << job.protected_object.catalog_number;
  if (!job.protected_object.name.empty()) out << " (" << job.protected_object.name << ")";
  out << " from " << format_mjd2000_as_utc(job.options.start_mjd2000) << " UTC for " << job.options.duration_s
      << " s: " << job.result.summary.BriefReport();
  if (job.duplicates_dropped > 0) out << "; " << job.duplicates_dropped << " older duplicate sets dropped";
  out << "\n";
  const auto co_moving = std::count_if(job.result.conjunctions.begin(), job.result.conjunctions.end(),
                                       [](const ScreenedConjunction& c) { return c.co_moving; });
  if (co_moving > 0) {
    out << "  " << co_moving
        << " of them move together with the protected object (below 1 mm/s: the same orbit under "
           "another number?), reported where first seen\n";
  }
  const std::vector<std::string>& failures = job.result.summary.failures;
  for (std::size_t i = 0; i < std::min<std::size_t>(failures.size(), 5); ++i)
    out << "  not screened: " << failures[i] << "\n";
  if (failures.size() > 5) out << "  ... and " << failures.size() - 5 << " more not screened\n";
}

namespace {

struct ScreenArgs {
  ScreeningArgs screening;
  std::string out;
};

int run_screen(const ScreenArgs& args) {
  const ScreeningJob job = run_screening(args.screening);
  std::string csv =
      "protected,secondary,secondary_name,secondary_file,tca_utc,tca_mjd2000,miss_m,relative_speed_mps,"
      "radial_m,"
      "in_track_m,cross_track_m\n";
  for (const ScreenedConjunction& c : job.result.conjunctions) {
    const TwoLineElementSet& tle = job.candidates[c.candidate];
    csv += std::to_string(job.protected_object.catalog_number) + "," + std::to_string(c.catalog_number) +
           "," + csv_field(tle.name) + "," + csv_field(job.candidate_files[c.candidate]) + "," +
           format_mjd2000_as_utc(c.tca_mjd2000) + "," + format_double(c.tca_mjd2000) + "," +
           format_double(c.miss_m) + "," + format_double(c.relative_speed_mps) + "," +
           format_double(c.miss_rtn_m.x()) + "," + format_double(c.miss_rtn_m.y()) + "," +
           format_double(c.miss_rtn_m.z()) + "\n";
  }
  report_screening(job, std::cerr);
  if (args.out.empty()) {
    std::cout << csv;
  } else {
    write_file_atomically(args.out, csv);
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_screen_command(CLI::App& app) {
  auto args = std::make_shared<ScreenArgs>();
  CLI::App* cmd = app.add_subcommand(
      "screen",
      "Screen one element set against TLE files with SGP4 over a window; CSV of the conjunctions (TCA, miss, "
      "relative speed, radial/in-track/cross-track miss)");
  add_screening_options(cmd, &args->screening);
  cmd->add_option("--out", args->out, "CSV to write (default: stdout); written whole or not at all");
  return [args] { return run_screen(*args); };
}

}  // namespace cambench::cli
