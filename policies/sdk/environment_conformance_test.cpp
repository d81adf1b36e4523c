// The environment's conformance suite (environment_conformance_problems), beside the policies': every
// check under both presets and the options that change what is observed or scored.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cambench/policies/conformance.h"

namespace cambench {

namespace {

struct Variant {
  const char* preset;
  std::vector<std::pair<const char*, const char*>> overrides;
};

class EnvironmentConformanceTest : public ::testing::TestWithParam<EnvironmentCheck> {};

TEST_P(EnvironmentConformanceTest, EveryPresetAndVariantPasses) {
  const std::vector<Variant> variants = {
      {"paper", {}},
      {"space-navigator", {}},
      {"paper", {{"noise", "off"}}},
      {"paper", {{"obs", "raw"}, {"burn_cost", "0.5"}}},
  };
  for (const Variant& v : variants) {
    EnvironmentOptions o = EnvironmentOptions::preset_by_name(v.preset);
    for (const auto& [key, value] : v.overrides) o.set(key, value);
    for (const std::string& problem : environment_conformance_problems(o, GetParam()))
      ADD_FAILURE() << v.preset << " (" << v.overrides.size() << " overrides): " << problem;
  }
}

INSTANTIATE_TEST_SUITE_P(Checks, EnvironmentConformanceTest, ::testing::ValuesIn(kEnvironmentChecks),
                         [](const ::testing::TestParamInfo<EnvironmentCheck>& info) {
                           std::string name = to_string(info.param);
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace cambench
