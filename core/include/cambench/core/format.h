// Number formatting for CSV and provenance: the shortest text that reads back to the same double,
// identical on every platform (std::to_chars), so result files are byte-reproducible.
#pragma once

#include <string>

namespace cambench {

// Fixed notation for magnitudes in [1e-4, 1e15) (and zero), scientific otherwise; NaN and infinities
// print as nan, inf, -inf.
std::string format_double(double value);

}  // namespace cambench
