// Spec strings name a configurable thing with parameters: `threshold(pc=1e-4,dv=0.1)`, `j2+drag(cd=2.2)`.
// Unknown parameters are errors that list the valid ones.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cambench {

struct Spec {
  std::string name;
  std::vector<std::pair<std::string, std::string>> params;  // in the order written
  std::string to_string() const;                            // canonical form: name(k=v,...) or name
};

// Parses `name` or `name(key=value,...)`; white space around tokens is ignored.
// Throws std::invalid_argument naming the offending text.
Spec parse_spec(std::string_view text);
// Parses `a+b(x=1)+c`: several specs joined by '+' outside parentheses.
std::vector<Spec> parse_spec_sum(std::string_view text);

// Strict number parsing: the whole text must be a finite number. `what` names the field in the error.
double parse_finite_double(std::string_view text, std::string_view what);
long long parse_integer(std::string_view text, std::string_view what);

// Typed access to a spec's parameters against a list of valid keys (checked on construction).
class SpecParams {
 public:
  SpecParams(const Spec& spec, std::vector<std::string> valid_keys);
  bool has(std::string_view key) const;
  double get_double(std::string_view key, double fallback) const;
  long long get_integer(std::string_view key, long long fallback) const;
  std::string get_string(std::string_view key, const std::string& fallback) const;

 private:
  const std::string* find(std::string_view key) const;
  Spec spec_;
};

// The pieces of `text` between separators, untrimmed: "a,,b" gives "a", "", "b"; "" gives one "".
std::vector<std::string_view> split(std::string_view text, char separator);

// "a, b, c" from a list of names, for error messages.
std::string join_names(const std::vector<std::string>& names);

}  // namespace cambench
