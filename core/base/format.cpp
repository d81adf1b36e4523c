#include "cambench/base/format.h"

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

namespace {

void append_escaped(std::string* out, unsigned char byte) {
  static constexpr char kHex[] = "0123456789abcdef";
  switch (byte) {
    case '\n':
      *out += "\\n";
      return;
    case '\r':
      *out += "\\r";
      return;
    case '\t':
      *out += "\\t";
      return;
    default:
      *out += "\\x";
      *out += kHex[byte >> 4];
      *out += kHex[byte & 15];
  }
}

bool is_control(unsigned char byte) { return byte < 0x20 || byte == 0x7f; }

}  // namespace

std::string quoted_value(std::string_view text) {
  std::string out = "'";
  const std::string_view kept = text.substr(0, kQuotedMaxBytes);
  for (const char c : kept) {
    const auto byte = static_cast<unsigned char>(c);
    if (is_control(byte)) {
      append_escaped(&out, byte);
    } else {
      out += c;
    }
  }
  if (kept.size() < text.size()) return out + "...' (" + std::to_string(text.size()) + " bytes)";
  return out + "'";
}

std::string printable_message(std::string_view message) {
  constexpr std::size_t kMaxBytes = 4000, kKeptEnd = 1000;
  std::string out;
  const auto append = [&out](std::string_view part) {
    for (const char c : part) {
      const auto byte = static_cast<unsigned char>(c);
      if (is_control(byte) && c != '\n' && c != '\t') {
        append_escaped(&out, byte);
      } else {
        out += c;
      }
    }
  };
  if (message.size() <= kMaxBytes) {
    append(message);
  } else {
    append(message.substr(0, kMaxBytes - kKeptEnd));
    out += " [... " + std::to_string(message.size() - kMaxBytes) + " bytes left out ...] ";
    append(message.substr(message.size() - kKeptEnd));
  }
  return out;
}

}  // namespace cambench
