// Number formatting for CSV and provenance: the shortest text that reads back to the same double,
// identical on every platform (std::to_chars), so result files are byte-reproducible.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cambench {

// Fixed notation for magnitudes in [1e-4, 1e15) (and zero), scientific otherwise; NaN and infinities
// print as nan, inf, -inf.
std::string format_double(double value);

// One CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view text);

// A value a user gave, for an error message: in single quotes, control bytes escaped (\x00, \n) so
// that a NUL cannot cut the message nor a line break forge another, and at most kQuotedMaxBytes of it
// with the whole length said ('xxx...' (10000000 bytes)).
inline constexpr std::size_t kQuotedMaxBytes = 120;
std::string quoted_value(std::string_view text);

// A whole message for stderr: control bytes but line breaks and tabs escaped, and past 4000 bytes the
// middle elided (the file:line prefix and the end kept). The last guard for messages built elsewhere.
std::string printable_message(std::string_view message);

}  // namespace cambench
