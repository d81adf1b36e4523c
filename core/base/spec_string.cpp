#include "cambench/base/spec_string.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "cambench/base/format.h"

namespace cambench {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

bool valid_identifier(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

[[noreturn]] void fail(std::string_view text, const std::string& why) {
  throw std::invalid_argument("spec " + quoted_value(text) + ": " + why);
}

}  // namespace

std::string Spec::to_string() const {
  if (params.empty()) return name;
  std::string out = name + "(";
  for (std::size_t i = 0; i < params.size(); ++i) {
    out += (i ? "," : "") + params[i].first + "=" + params[i].second;
  }
  return out + ")";
}

Spec parse_spec(std::string_view text) {
  const std::string_view s = trim(text);
  Spec spec;
  const auto open = s.find('(');
  if (open == std::string_view::npos) {
    if (s.find(')') != std::string_view::npos) fail(text, "')' without '('");
    spec.name = std::string(s);
  } else {
    if (s.back() != ')') fail(text, "missing ')' at the end");
    spec.name = std::string(trim(s.substr(0, open)));
    const std::string_view body = s.substr(open + 1, s.size() - open - 2);
    if (body.find_first_of("()") != std::string_view::npos) fail(text, "nested parentheses");
    if (!trim(body).empty()) {
      for (const std::string_view piece : split(body, ',')) {
        const std::string_view item = trim(piece);
        const auto eq = item.find('=');
        if (eq == std::string_view::npos) fail(text, "parameter " + quoted_value(item) + " is not key=value");
        const std::string key(trim(item.substr(0, eq)));
        const std::string value(trim(item.substr(eq + 1)));
        if (!valid_identifier(key)) fail(text, "bad parameter name " + quoted_value(key));
        if (value.empty()) fail(text, "parameter " + quoted_value(key) + " has no value");
        for (const auto& [k, v] : spec.params) {
          if (k == key) fail(text, "parameter " + quoted_value(key) + " given twice");
        }
        spec.params.emplace_back(key, value);
      }
    }
  }
  if (!valid_identifier(spec.name)) fail(text, "bad or missing name");
  return spec;
}

std::vector<Spec> parse_spec_sum(std::string_view text) {
  std::vector<Spec> terms;
  int depth = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : '+';
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == '+' && depth == 0) {
      terms.push_back(parse_spec(text.substr(start, i - start)));
      start = i + 1;
    }
  }
  return terms;
}

double parse_finite_double(std::string_view text, std::string_view what) {
  const std::string_view s = trim(text);
  double value = 0.0;
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (!s.empty() && *begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (s.empty() || ec != std::errc() || ptr != end) {
    throw std::invalid_argument(std::string(what) + ": " + quoted_value(text) + " is not a number");
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + ": " + quoted_value(text) + " is not finite");
  }
  return value;
}

long long parse_integer(std::string_view text, std::string_view what) {
  const std::string_view s = trim(text);
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    throw std::invalid_argument(std::string(what) + ": " + quoted_value(text) + " is not an integer");
  }
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> pieces;
  std::size_t start = 0;
  while (true) {
    const auto at = text.find(separator, start);
    pieces.push_back(text.substr(start, at == std::string_view::npos ? text.npos : at - start));
    if (at == std::string_view::npos) return pieces;
    start = at + 1;
  }
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

SpecParams::SpecParams(const Spec& spec, std::vector<std::string> valid_keys) : spec_(spec) {
  for (const auto& [key, value] : spec_.params) {
    if (std::find(valid_keys.begin(), valid_keys.end(), key) == valid_keys.end()) {
      throw std::invalid_argument(
          quoted_value(spec_.name) + " has no parameter " + quoted_value(key) +
          " (valid: " + (valid_keys.empty() ? std::string("none") : join_names(valid_keys)) + ")");
    }
  }
}

const std::string* SpecParams::find(std::string_view key) const {
  for (const auto& [k, v] : spec_.params) {
    if (k == key) return &v;
  }
  return nullptr;
}

bool SpecParams::has(std::string_view key) const { return find(key) != nullptr; }

double SpecParams::get_double(std::string_view key, double fallback) const {
  const std::string* v = find(key);
  return v ? parse_finite_double(*v, spec_.name + "(" + std::string(key) + ")") : fallback;
}

long long SpecParams::get_integer(std::string_view key, long long fallback) const {
  const std::string* v = find(key);
  return v ? parse_integer(*v, spec_.name + "(" + std::string(key) + ")") : fallback;
}

std::string SpecParams::get_string(std::string_view key, const std::string& fallback) const {
  const std::string* v = find(key);
  return v ? *v : fallback;
}

}  // namespace cambench
