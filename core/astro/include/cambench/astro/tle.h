// Two-line element sets (NORAD's TLE format, as CelesTrak and Space-Track publish them): strict parsing
// of both lines, their checksums and every field, and files of two- or three-line records.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/base/error.h"

namespace cambench {

// "FILE:LINE:COLUMN: FIELD: what is wrong" (columns count from 1, as the format's tables do).
class TleError : public Error {
 public:
  using Error::Error;
};

// One element set as written. Mean elements are SGP4's (Kozai mean motion, TEME of epoch); they are
// not osculating and only SGP4 turns them into states (cambench/astro/sgp4.h).
struct TwoLineElementSet {
  std::string name;                 // the title line of a three-line record, trimmed; may be empty
  std::int64_t catalog_number = 0;  // NORAD number; Alpha-5 "A0001" is 100001
  char classification = 'U';
  std::string international_designator;        // columns 10-17 of line 1, trimmed (may be empty)
  int epoch_year = 0;                          // four digits: 57-99 are 1957-1999, 00-56 are 2000-2056
  double epoch_day_of_year = 0.0;              // 1.0 is January 1, 00:00 UTC
  double epoch_mjd2000 = 0.0;                  // the same instant, days since 2000-01-01T00:00 UTC
  double mean_motion_dot_rev_per_day2 = 0.0;   // first derivative / 2, as written (SGP4 ignores it)
  double mean_motion_ddot_rev_per_day3 = 0.0;  // second derivative / 6, as written (SGP4 ignores it)
  double bstar_per_earth_radius = 0.0;         // SGP4's drag term B*
  int ephemeris_type = 0;
  int element_set_number = 0;
  double inclination_deg = 0.0;
  double raan_deg = 0.0;
  double eccentricity = 0.0;
  double argument_of_perigee_deg = 0.0;
  double mean_anomaly_deg = 0.0;
  double mean_motion_rev_per_day = 0.0;
  std::int64_t revolution_number = 0;
  std::string line1, line2;  // the 69 characters of each line, for provenance
};

struct TleParseOptions {
  // Off only for hand-edited sets such as the last cases of Vallado's verification file.
  bool verify_checksum = true;
  // Characters after column 69 of line 2 are refused unless allowed (the verification file puts
  // its start, stop and step times there).
  bool allow_trailing_text = false;
};

// Where the lines came from, for the error messages.
struct TleSource {
  std::string file = "<tle>";
  long line1_number = 1;  // line 2 is on the next line
};

// Parses one element set. Throws TleError naming file, line, column and field: a line too short or
// too long, a wrong line number or checksum, catalog numbers that differ between the lines, a
// malformed or out-of-range number (eccentricity not in [0, 1), mean motion not positive, angles
// outside their ranges, a day outside the year).
TwoLineElementSet parse_tle(std::string_view line1, std::string_view line2, const TleSource& source = {},
                            const TleParseOptions& options = {});

// The element sets of a text: records of two lines, each optionally preceded by a title line (a "0 "
// prefix is dropped); blank lines and lines starting with '#' are skipped. CRLF endings are accepted.
// Throws TleError for the first bad record; an empty text gives no sets.
std::vector<TwoLineElementSet> parse_tle_text(std::string_view text, const std::string& file_name = "<tle>",
                                              const TleParseOptions& options = {});
// The same for a file; throws TleError "FILE: cannot be read" when it cannot be opened.
std::vector<TwoLineElementSet> read_tle_file(const std::filesystem::path& path,
                                             const TleParseOptions& options = {});

// The TLE checksum of a line: the sum of its digits, with 1 for each '-', over columns 1-68, modulo 10.
int tle_checksum(std::string_view line);

// "A0001" -> 100001 (Alpha-5: a leading letter A-Z without I and O stands for 10-33); plain digits as
// themselves. Throws std::invalid_argument for anything else.
std::int64_t parse_catalog_number(std::string_view five_characters);

}  // namespace cambench
