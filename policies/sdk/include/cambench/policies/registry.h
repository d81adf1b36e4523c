// Policies by name, each with a parameter specification, built from spec strings such as
// `threshold(pc=1e-4,dv=0.1)`. Unknown names and parameters are errors that list the valid ones.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/base/spec_string.h"
#include "cambench/policies/policy.h"

namespace cambench {

struct PolicyParameter {
  // kFile: a file's path, written in specs as given; a relative one is read relative to the folder the
  // spec was configured for (PolicyConfig::file), so that a spec means the same file wherever the
  // process runs.
  enum class Type { kNumber, kInteger, kString, kFile };
  std::string name;
  Type type = Type::kNumber;
  std::string default_value;  // as it would be written in a spec
  std::string doc;
};
std::string_view to_string(PolicyParameter::Type type);  // "number", "integer", "string", "file"

// A spec's parameters, checked against the policy's specification (names known, values of the right
// type), with the defaults filled in. `base_dir` is the folder relative file parameters are in (empty:
// the working directory).
class PolicyConfig {
 public:
  PolicyConfig(const Spec& spec, const std::vector<PolicyParameter>& parameters, std::string base_dir = {});
  double number(std::string_view name) const;
  long long integer(std::string_view name) const;
  const std::string& string(std::string_view name) const;  // as written
  std::string file(std::string_view name) const;           // the path to open: base_dir / value if relative
  const Spec& spec() const { return spec_; }               // as written (canonical form), for outputs

 private:
  const std::string& value(std::string_view name) const;
  Spec spec_;
  std::vector<std::pair<std::string, std::string>> values_;  // every parameter, default or given
  std::string base_dir_;
};

struct PolicyInfo {
  std::string name;
  std::string doc;
  std::vector<PolicyParameter> parameters;
  std::function<std::unique_ptr<Policy>(const PolicyConfig&)> make;
  // Optional: what decides a configured policy's behaviour beyond its spec (a model file's hash),
  // recorded in a run's fingerprint and provenance; empty when nothing does.
  std::function<std::string(const PolicyConfig&)> describe = nullptr;
};

class PolicyRegistry {
 public:
  // Throws std::invalid_argument for a duplicate or empty name, or a bad default value.
  void add(PolicyInfo info);
  const PolicyInfo* find(std::string_view name) const;
  std::vector<std::string> names() const;           // sorted
  std::vector<const PolicyInfo*> policies() const;  // sorted by name

  // Parses and checks a spec; throws std::invalid_argument listing the valid names or parameters.
  // Relative file parameters are read from `base_dir` (empty: the working directory).
  PolicyConfig configure(std::string_view spec, const std::string& base_dir = {}) const;
  std::unique_ptr<Policy> make(const PolicyConfig& config) const;
  std::unique_ptr<Policy> make(std::string_view spec) const { return make(configure(spec)); }
  std::string describe(const PolicyConfig& config) const;  // PolicyInfo::describe, or empty

 private:
  std::vector<PolicyInfo> policies_;
};

}  // namespace cambench
