// Number formatting for CSV and provenance: the shortest text that reads back to the same double,
// identical on every platform (std::to_chars), so result files are byte-reproducible.
#pragma once

#include <string>
#include <string_view>

namespace cambench {

// Fixed notation for magnitudes in [1e-4, 1e15) (and zero), scientific otherwise; NaN and infinities
// print as nan, inf, -inf.
std::string format_double(double value);

// One CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view text);

}  // namespace cambench
