// Absolute epochs (design §4): MJD2000 days (days since 2000-01-01T00:00:00 UTC, Space Navigator's and
// pykep's convention) and ISO-8601 UTC strings as CDMs write them. Days are 86,400 s (no leap seconds
// inside a scenario).
#pragma once

#include <string>
#include <string_view>

namespace cambench {

// Parses "YYYY-MM-DDThh:mm:ss[.fff...][Z]" or the day-of-year form "YYYY-DDDThh:mm:ss[.fff...][Z]".
// Throws std::invalid_argument naming what is wrong (for example "day 31 does not exist in 2010-04").
double parse_utc_to_mjd2000(std::string_view text);

// Gregorian leap years.
bool is_leap_year(long long year);

// The MJD2000 days of a day of the year (1.0 is January 1, 00:00 UTC), as TLE epochs write them.
double day_of_year_to_mjd2000(int year, double day_of_year);

// "YYYY-MM-DDThh:mm:ss.ffffff" (microseconds).
std::string format_mjd2000_as_utc(double mjd2000_days);

}  // namespace cambench
