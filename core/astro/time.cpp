#include "cambench/astro/time.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cambench/base/format.h"

namespace cambench {
namespace {

int days_in_month(long long y, int m) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap_year(y) ? 29 : kDays[m - 1];
}

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (the era-based civil algorithm).
long long days_from_civil(long long y, int m, int d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const long long yoe = y - era * 400;
  const long long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

constexpr long long kDays1970To2000 = 10957;

[[noreturn]] void bad(std::string_view text, const std::string& why) {
  throw std::invalid_argument(quoted_value(text) + " is not a UTC epoch: " + why);
}

int digits(std::string_view text, std::size_t pos, std::size_t count) {
  if (pos + count > text.size()) bad(text, "too short");
  int value = 0;
  for (std::size_t i = pos; i < pos + count; ++i) {
    if (text[i] < '0' || text[i] > '9') bad(text, "expected a digit at position " + std::to_string(i + 1));
    value = value * 10 + (text[i] - '0');
  }
  return value;
}

}  // namespace

bool is_leap_year(long long year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

double day_of_year_to_mjd2000(int year, double day_of_year) {
  return static_cast<double>(days_from_civil(year, 1, 1) - kDays1970To2000) + (day_of_year - 1.0);
}

double parse_utc_to_mjd2000(std::string_view text) {
  if (!text.empty() && (text.back() == 'Z' || text.back() == 'z')) text.remove_suffix(1);
  const auto t = text.find('T');
  if (t == std::string_view::npos) bad(text, "no 'T' between date and time");
  const std::string_view date = text.substr(0, t), time = text.substr(t + 1);
  const int year = digits(date, 0, 4);
  if (date.size() < 5 || date[4] != '-') bad(text, "expected YYYY-MM-DD or YYYY-DDD");
  long long day_number = 0;
  if (date.size() == 10 && date[7] == '-') {
    const int month = digits(date, 5, 2), day = digits(date, 8, 2);
    if (month < 1 || month > 12) bad(text, "month " + std::to_string(month) + " does not exist");
    if (day < 1 || day > days_in_month(year, month)) {
      char ym[16];
      std::snprintf(ym, sizeof(ym), "%04d-%02d", year, month);
      bad(text, "day " + std::to_string(day) + " does not exist in " + ym);
    }
    day_number = days_from_civil(year, month, day);
  } else if (date.size() == 8) {
    const int doy = digits(date, 5, 3);
    if (doy < 1 || doy > (is_leap_year(year) ? 366 : 365))
      bad(text, "day of year " + std::to_string(doy) + " does not exist");
    day_number = days_from_civil(year, 1, 1) + doy - 1;
  } else {
    bad(text, "expected YYYY-MM-DD or YYYY-DDD");
  }
  if (time.size() < 8 || time[2] != ':' || time[5] != ':') bad(text, "expected hh:mm:ss");
  const int hour = digits(time, 0, 2), minute = digits(time, 3, 2), second = digits(time, 6, 2);
  if (hour > 23 || minute > 59 || second > 60) bad(text, "time of day out of range");
  double fraction = 0.0;
  if (time.size() > 8) {
    if (time[8] != '.' || time.size() == 9) bad(text, "expected a decimal fraction of a second after ss");
    double scale = 0.1;
    for (std::size_t i = 9; i < time.size(); ++i, scale *= 0.1) fraction += scale * digits(time, i, 1);
  }
  const double seconds = hour * 3600.0 + minute * 60.0 + second + fraction;
  return static_cast<double>(day_number - kDays1970To2000) + seconds / 86400.0;
}

std::string format_mjd2000_as_utc(double mjd2000_days) {
  const double whole_days = std::floor(mjd2000_days);
  long long micros = std::llround((mjd2000_days - whole_days) * 86400e6);
  long long days = static_cast<long long>(whole_days) + kDays1970To2000;
  if (micros >= 86400'000000LL) {
    micros -= 86400'000000LL;
    ++days;
  }
  // Civil date from days since 1970-01-01 (inverse of days_from_civil).
  const long long z = days + 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const long long doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  const int d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  const long long y = yoe + era * 400 + (m <= 2);
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%04lld-%02d-%02dT%02lld:%02lld:%02lld.%06lld", y, m, d,
                micros / 3600'000000LL, micros / 60'000000LL % 60, micros / 1'000000LL % 60,
                micros % 1'000000LL);
  return buffer;
}

}  // namespace cambench
