// `cambench screen`: one protected element set against catalogs of element sets over a window, CSV of
// the conjunctions. Its options and the screening itself also serve `import --format tle`.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "cambench/astro/screening.h"
#include "cambench/astro/tle.h"

namespace cambench::cli {

// The element set named by a file and a catalog number (the file's only set when no number is
// given; the latest epoch when the file holds the object twice) or by its two lines. `file_option`
// names the file's option in messages (--tle, --protected). Throws UsageError, TleError.
TwoLineElementSet select_element_set(const std::string& file, const std::string& catalog,
                                     const std::string& line1, const std::string& line2,
                                     const std::string& file_option);

// "i" or "a" (--sgp4-mode); throws UsageError.
Sgp4Mode parse_sgp4_mode(const std::string& text);

struct ScreeningArgs {
  std::string protected_file, catalog, line1, line2;
  std::vector<std::string> against;
  std::string start;  // UTC; empty: the protected set's epoch
  std::string duration_s = "86400";
  std::string threshold_m = "10000";
  std::string threads = "1";
  std::string sgp4_mode = "i";
};
// With `against_option` false the command fills `against` itself (import: its input files).
void add_screening_options(CLI::App* command, ScreeningArgs* args, bool against_option = true);
// The screening options given on the command line, for commands that accept them only sometimes.
std::vector<std::string> screening_options_given(const CLI::App& command);

struct ScreeningJob {
  TwoLineElementSet protected_object;
  std::vector<TwoLineElementSet> candidates;  // the --against files' sets, one per catalog number
  std::vector<std::string> candidate_files;   // the file of each candidate
  std::size_t duplicates_dropped = 0;         // older sets of a catalog number given twice
  ScreeningOptions options;
  ScreeningResult result;
};
// Reads the files, checks every option (UsageError) and screens.
ScreeningJob run_screening(const ScreeningArgs& args);
// The summary and the objects SGP4 could not move, for stderr.
void report_screening(const ScreeningJob& job, std::ostream& out);

std::function<int()> add_screen_command(CLI::App& app);

}  // namespace cambench::cli
