#include "cambench/core/format.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace cambench {

std::string format_double(double value) {
  char buffer[400];
  // Plain decimals read best in CSVs; scientific notation only for very small or large magnitudes.
  const double magnitude = std::abs(value);
  const bool plain = value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto [end, ec] = plain
                             ? std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed)
                             : std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (ec != std::errc()) return "nan";
  return std::string(buffer, end);
}

}  // namespace cambench
