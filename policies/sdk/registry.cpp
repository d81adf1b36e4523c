#include "cambench/policies/registry.h"

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "cambench/base/format.h"

namespace cambench {

namespace {

void check_value(const std::string& policy, const PolicyParameter& p, const std::string& text) {
  const std::string what = "policy " + quoted_value(policy) + ": parameter " + quoted_value(p.name);
  switch (p.type) {
    case PolicyParameter::Type::kNumber:
      (void)parse_finite_double(text, what);
      break;
    case PolicyParameter::Type::kInteger:
      (void)parse_integer(text, what);
      break;
    case PolicyParameter::Type::kString:
    case PolicyParameter::Type::kFile:
      break;
  }
}

std::vector<std::string> parameter_names(const std::vector<PolicyParameter>& parameters) {
  std::vector<std::string> names;
  names.reserve(parameters.size());
  for (const PolicyParameter& p : parameters) names.push_back(p.name);
  return names;
}

}  // namespace

std::string_view to_string(PolicyParameter::Type type) {
  switch (type) {
    case PolicyParameter::Type::kNumber:
      return "number";
    case PolicyParameter::Type::kInteger:
      return "integer";
    case PolicyParameter::Type::kString:
      return "string";
    case PolicyParameter::Type::kFile:
      return "file";
  }
  return "?";
}

PolicyConfig::PolicyConfig(const Spec& spec, const std::vector<PolicyParameter>& parameters,
                           std::string base_dir)
    : spec_(spec), base_dir_(std::move(base_dir)) {
  for (const PolicyParameter& p : parameters) values_.emplace_back(p.name, p.default_value);
  for (const auto& given : spec.params) {
    const std::string& key = given.first;
    const std::string& text = given.second;
    const auto it = std::find_if(parameters.begin(), parameters.end(),
                                 [&](const PolicyParameter& p) { return p.name == key; });
    if (it == parameters.end()) {
      const auto names = parameter_names(parameters);
      throw std::invalid_argument(
          "policy " + quoted_value(spec.name) + ": unknown parameter " + quoted_value(key) +
          " (valid: " + (names.empty() ? std::string("none") : join_names(names)) + ")");
    }
    check_value(spec.name, *it, text);
    values_[static_cast<std::size_t>(it - parameters.begin())].second = text;
  }
}

const std::string& PolicyConfig::value(std::string_view name) const {
  for (const auto& [key, text] : values_) {
    if (key == name) return text;
  }
  throw std::logic_error("policy " + quoted_value(spec_.name) + " has no parameter " + quoted_value(name));
}

double PolicyConfig::number(std::string_view name) const {
  return parse_finite_double(value(name),
                             "policy " + quoted_value(spec_.name) + ": parameter " + quoted_value(name));
}

long long PolicyConfig::integer(std::string_view name) const {
  return parse_integer(value(name),
                       "policy " + quoted_value(spec_.name) + ": parameter " + quoted_value(name));
}

const std::string& PolicyConfig::string(std::string_view name) const { return value(name); }

std::string PolicyConfig::file(std::string_view name) const {
  const std::filesystem::path path(value(name));
  if (path.empty() || path.is_absolute() || base_dir_.empty()) return path.string();
  return (std::filesystem::path(base_dir_) / path).string();
}

void PolicyRegistry::add(PolicyInfo info) {
  if (info.name.empty()) throw std::invalid_argument("a policy needs a name");
  if (!info.make) throw std::invalid_argument("policy " + quoted_value(info.name) + " has no factory");
  if (find(info.name))
    throw std::invalid_argument("policy " + quoted_value(info.name) + " is already registered");
  for (const PolicyParameter& p : info.parameters) check_value(info.name, p, p.default_value);
  policies_.push_back(std::move(info));
}

const PolicyInfo* PolicyRegistry::find(std::string_view name) const {
  for (const PolicyInfo& p : policies_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::vector<std::string> PolicyRegistry::names() const {
  std::vector<std::string> names;
  for (const PolicyInfo& p : policies_) names.push_back(p.name);
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<const PolicyInfo*> PolicyRegistry::policies() const {
  std::vector<const PolicyInfo*> out;
  for (const PolicyInfo& p : policies_) out.push_back(&p);
  std::sort(out.begin(), out.end(),
            [](const PolicyInfo* a, const PolicyInfo* b) { return a->name < b->name; });
  return out;
}

PolicyConfig PolicyRegistry::configure(std::string_view text, const std::string& base_dir) const {
  const Spec spec = parse_spec(text);
  const PolicyInfo* info = find(spec.name);
  if (!info) {
    throw std::invalid_argument("unknown policy " + quoted_value(spec.name) +
                                " (valid: " + join_names(names()) + ")");
  }
  return PolicyConfig(spec, info->parameters, base_dir);
}

std::unique_ptr<Policy> PolicyRegistry::make(const PolicyConfig& config) const {
  const PolicyInfo* info = find(config.spec().name);
  if (!info) throw std::invalid_argument("unknown policy '" + config.spec().name + "'");
  return info->make(config);
}

std::string PolicyRegistry::describe(const PolicyConfig& config) const {
  const PolicyInfo* info = find(config.spec().name);
  if (!info) throw std::invalid_argument("unknown policy '" + config.spec().name + "'");
  return info->describe ? info->describe(config) : std::string();
}

}  // namespace cambench
