#include "cambench/astro/tle.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

#include "cambench/astro/time.h"
#include "cambench/base/files.h"
#include "cambench/base/format.h"

namespace cambench {
namespace {

constexpr std::size_t kLineLength = 69;

struct LineReader {
  std::string_view line;
  const TleSource& source;
  long line_number;
  int line_kind;  // 1 or 2, for "line 1: FIELD"

  [[noreturn]] void fail(std::size_t column, std::string_view field, const std::string& what) const {
    std::ostringstream message;
    message << source.file << ':' << line_number << ':' << column << ": line " << line_kind << ' ' << field
            << ": " << what;
    throw TleError(message.str());
  }

  // Columns first..last, counted from 1 as the format's tables count them.
  std::string_view columns(std::size_t first, std::size_t last) const {
    return line.substr(first - 1, last - first + 1);
  }

  static std::string_view trimmed(std::string_view s) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    return s;
  }

  double decimal(std::size_t first, std::size_t last, std::string_view field) const {
    const std::string_view text = trimmed(columns(first, last));
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
      fail(first, field, quoted_value(columns(first, last)) + " is not a number");
    }
    return value;
  }

  // Digits only, blanks allowed before them; an all-blank field is 0 when `blank_is_zero`.
  std::int64_t integer(std::size_t first, std::size_t last, std::string_view field,
                       bool blank_is_zero) const {
    const std::string_view text = trimmed(columns(first, last));
    if (text.empty() && blank_is_zero) return 0;
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || text.front() == '-' || error != std::errc() || end != text.data() + text.size()) {
      fail(first, field, quoted_value(columns(first, last)) + " is not a whole number");
    }
    return value;
  }

  // The format's "assumed decimal point" exponential: sign, five digits, exponent sign, one digit
  // (" 28098-4" is 0.28098e-4).
  double assumed_decimal_exponential(std::size_t first, std::string_view field) const {
    const std::string_view text = columns(first, first + 7);
    const char sign = text[0];
    const std::string_view mantissa = text.substr(1, 5);
    const char exponent_sign = text[6];
    const char exponent = text[7];
    const bool digits_ok =
        mantissa.find_first_not_of("0123456789 ") == std::string_view::npos && mantissa.back() != ' ';
    if ((sign != ' ' && sign != '+' && sign != '-') || !digits_ok ||
        (exponent_sign != '+' && exponent_sign != '-' && exponent_sign != ' ') || exponent < '0' ||
        exponent > '9') {
      fail(first, field, quoted_value(text) + " is not of the form ' 12345-6' (sign, five digits, exponent)");
    }
    double value = 0.0;
    for (const char c : mantissa) value = 10.0 * value + (c == ' ' ? 0 : c - '0');
    const int power = (exponent_sign == '-' ? -1 : 1) * (exponent - '0');
    value *= std::pow(10.0, power - 5);
    return sign == '-' ? -value : value;
  }

  void expect_blank(std::size_t column) const {
    if (line[column - 1] != ' ') {
      fail(column, "separator", "expected a blank, found " + quoted_value(line.substr(column - 1, 1)));
    }
  }

  double angle_deg(std::size_t first, std::size_t last, std::string_view field, double max_deg) const {
    const double value = decimal(first, last, field);
    if (value < 0.0 || value > max_deg) {
      std::ostringstream what;
      what << value << " is outside [0, " << max_deg << "] degrees";
      fail(first, field, what.str());
    }
    return value;
  }
};

std::string_view without_line_end(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ')) {
    line.remove_suffix(1);
  }
  return line;
}

LineReader checked_line(std::string_view raw, int kind, const TleSource& source, long line_number,
                        const TleParseOptions& options) {
  const std::string_view line = without_line_end(raw);
  const LineReader reader{line, source, line_number, kind};
  if (line.size() < kLineLength) {
    reader.fail(
        line.size() + 1, "length",
        "the line has " + std::to_string(line.size()) + " characters, a TLE line has 69 (truncated?)");
  }
  if (line.size() > kLineLength && !(kind == 2 && options.allow_trailing_text)) {
    reader.fail(kLineLength + 1, "length",
                "the line has " + std::to_string(line.size()) + " characters, a TLE line has 69");
  }
  if (line[0] != static_cast<char>('0' + kind) || line[1] != ' ') {
    reader.fail(1, "line number",
                "expected " + quoted_value(std::string(1, static_cast<char>('0' + kind)) + " ") + ", found " +
                    quoted_value(line.substr(0, 2)));
  }
  for (std::size_t i = 0; i < kLineLength; ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 || c > 0x7e)
      reader.fail(i + 1, "character", "not printable ASCII (a tab or a binary byte?)");
  }
  const char written = line[kLineLength - 1];
  if (written < '0' || written > '9') {
    reader.fail(kLineLength, "checksum", quoted_value(line.substr(kLineLength - 1, 1)) + " is not a digit");
  }
  if (options.verify_checksum && tle_checksum(line) != written - '0') {
    reader.fail(kLineLength, "checksum",
                std::string("written ") + written + ", the line's digits give " +
                    std::to_string(tle_checksum(line)) + " (a corrupted or hand-edited line?)");
  }
  return reader;
}

}  // namespace

int tle_checksum(std::string_view line) {
  int sum = 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(line.size(), 68); ++i) {
    const char c = line[i];
    if (c >= '0' && c <= '9') sum += c - '0';
    if (c == '-') sum += 1;
  }
  return sum % 10;
}

std::int64_t parse_catalog_number(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  if (text.empty() || text.size() > 5) throw std::invalid_argument("a catalog number has 1 to 5 characters");
  std::int64_t leading = 0;
  std::string_view digits = text;
  const char first = text.front();
  if (first >= 'A' && first <= 'Z') {
    if (first == 'I' || first == 'O' || text.size() != 5) {
      throw std::invalid_argument(
          quoted_value(text) + " is not an Alpha-5 number (a letter A-Z without I and O, then four digits)");
    }
    leading = 10 + (first - 'A') - (first > 'I' ? 1 : 0) - (first > 'O' ? 1 : 0);
    digits = text.substr(1);
  }
  std::int64_t value = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') throw std::invalid_argument(quoted_value(text) + " is not a catalog number");
    value = 10 * value + (c - '0');
  }
  return leading * 10000 + value;
}

TwoLineElementSet parse_tle(std::string_view line1_text, std::string_view line2_text, const TleSource& source,
                            const TleParseOptions& options) {
  const LineReader one = checked_line(line1_text, 1, source, source.line1_number, options);
  const LineReader two = checked_line(line2_text, 2, source, source.line1_number + 1, options);
  TwoLineElementSet tle;
  tle.line1 = std::string(one.line.substr(0, kLineLength));
  tle.line2 = std::string(two.line.substr(0, kLineLength));

  for (const std::size_t column : {9, 18, 33, 44, 53, 62, 64}) one.expect_blank(column);
  for (const std::size_t column : {8, 17, 26, 34, 43, 52}) two.expect_blank(column);

  const auto catalog = [](const LineReader& reader) {
    try {
      return parse_catalog_number(reader.columns(3, 7));
    } catch (const std::invalid_argument& e) {
      reader.fail(3, "catalog number", e.what());
    }
  };
  tle.catalog_number = catalog(one);
  if (catalog(two) != tle.catalog_number) {
    two.fail(3, "catalog number",
             quoted_value(two.columns(3, 7)) + " differs from line 1's " + quoted_value(one.columns(3, 7)) +
                 " (lines of two different objects?)");
  }
  tle.classification = one.line[7];
  if (tle.classification != 'U' && tle.classification != 'C' && tle.classification != 'S' &&
      tle.classification != ' ') {
    one.fail(8, "classification", quoted_value(one.line.substr(7, 1)) + " is not U, C or S");
  }
  tle.international_designator = std::string(LineReader::trimmed(one.columns(10, 17)));

  const std::int64_t two_digit_year = one.integer(19, 20, "epoch year", false);
  tle.epoch_year = static_cast<int>(two_digit_year < 57 ? 2000 + two_digit_year : 1900 + two_digit_year);
  tle.epoch_day_of_year = one.decimal(21, 32, "epoch day");
  const double days_in_year = is_leap_year(tle.epoch_year) ? 366.0 : 365.0;
  if (tle.epoch_day_of_year < 1.0 || tle.epoch_day_of_year >= days_in_year + 1.0) {
    std::ostringstream what;
    what << tle.epoch_day_of_year << " is not a day of " << tle.epoch_year << " (1 to " << days_in_year
         << ".99...)";
    one.fail(21, "epoch day", what.str());
  }
  tle.epoch_mjd2000 = day_of_year_to_mjd2000(tle.epoch_year, tle.epoch_day_of_year);
  tle.mean_motion_dot_rev_per_day2 = one.decimal(34, 43, "mean motion derivative");
  tle.mean_motion_ddot_rev_per_day3 = one.assumed_decimal_exponential(45, "mean motion second derivative");
  tle.bstar_per_earth_radius = one.assumed_decimal_exponential(54, "B*");
  tle.ephemeris_type = static_cast<int>(one.integer(63, 63, "ephemeris type", true));
  tle.element_set_number = static_cast<int>(one.integer(65, 68, "element set number", true));

  tle.inclination_deg = two.angle_deg(9, 16, "inclination", 180.0);
  tle.raan_deg = two.angle_deg(18, 25, "right ascension of the ascending node", 360.0);
  const std::string_view eccentricity = two.columns(27, 33);
  if (eccentricity.find_first_not_of("0123456789") != std::string_view::npos) {
    two.fail(27, "eccentricity",
             quoted_value(eccentricity) + " is not seven digits (the format's 0.xxxxxxx without '0.')");
  }
  tle.eccentricity = static_cast<double>(two.integer(27, 33, "eccentricity", false)) * 1e-7;
  tle.argument_of_perigee_deg = two.angle_deg(35, 42, "argument of perigee", 360.0);
  tle.mean_anomaly_deg = two.angle_deg(44, 51, "mean anomaly", 360.0);
  tle.mean_motion_rev_per_day = two.decimal(53, 63, "mean motion");
  if (!(tle.mean_motion_rev_per_day > 0.0)) {
    two.fail(53, "mean motion",
             std::string(LineReader::trimmed(two.columns(53, 63))) +
                 " rev/day: must be positive (an orbit has a period)");
  }
  tle.revolution_number = two.integer(64, 68, "revolution number", true);
  return tle;
}

std::vector<TwoLineElementSet> parse_tle_text(std::string_view text, const std::string& file_name,
                                              const TleParseOptions& options) {
  if (starts_with_byte_order_mark(text))
    throw TleError(file_name + ":1:1: " + std::string(kByteOrderMarkMessage));
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  std::vector<TwoLineElementSet> sets;
  std::string title;
  long title_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = without_line_end(lines[i]);
    const long number = static_cast<long>(i) + 1;
    if (line.empty() || line.front() == '#') {
      if (title_line != 0) {
        throw TleError(file_name + ":" + std::to_string(number) +
                       ":1: line 1: missing after the title line " + std::to_string(title_line) + " (" +
                       quoted_value(title) + ")");
      }
      continue;
    }
    const bool next_is_line2 = i + 1 < lines.size() && lines[i + 1].starts_with("2 ");
    if (line.starts_with("1 ") && next_is_line2) {
      TwoLineElementSet tle = parse_tle(lines[i], lines[i + 1], {file_name, number}, options);
      tle.name = title;
      sets.push_back(std::move(tle));
      title.clear();
      title_line = 0;
      ++i;
      continue;
    }
    const std::string at = file_name + ":" + std::to_string(number);
    if (line.starts_with("1 ")) {
      throw TleError(file_name + ":" + std::to_string(number + 1) +
                     ":1: line 2: missing after the line 1 of line " + std::to_string(number) +
                     " (a truncated file?)");
    }
    if (title_line != 0) {
      throw TleError(at + ":1: line 1: expected after the title line " + std::to_string(title_line) + " (" +
                     quoted_value(title) + "), found " + quoted_value(line.substr(0, 24)));
    }
    if (line.starts_with("2 ")) throw TleError(at + ":1: line 1: missing before this line 2");
    std::string_view name = line;
    if (name.starts_with("0 ")) name.remove_prefix(2);
    title = std::string(LineReader::trimmed(name));
    title_line = number;
  }
  if (title_line != 0) {
    throw TleError(file_name + ":" + std::to_string(title_line) +
                   ":1: line 1: the file ends after the title " + quoted_value(title) +
                   " (a truncated file?)");
  }
  return sets;
}

std::vector<TwoLineElementSet> read_tle_file(const std::filesystem::path& path,
                                             const TleParseOptions& options) {
  // The whole public catalog with its analyst sets is about 200 MB: five times that is no catalog
  // (a pipe of garbage, an endless stream). A pipe is read, since catalogs are often piped in.
  constexpr std::uintmax_t kMaxTleFileBytes = std::uintmax_t{1} << 30;
  std::optional<std::string> text;
  try {
    text = read_text_file(path, kMaxTleFileBytes);
  } catch (const std::runtime_error& e) {
    throw TleError(e.what());
  }
  if (!text) throw TleError(path.string() + ": cannot be read");
  return parse_tle_text(*text, path.string(), options);
}

}  // namespace cambench
