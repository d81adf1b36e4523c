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

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace cambench
