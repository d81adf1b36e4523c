// The conformance suite every policy passes: each registered one with its defaults (and with
// info=truth where it has that parameter), and the example plug-in loaded as a plug-in is loaded.
#include "cambench/policies/conformance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cambench/drqn/model_file.h"
#include "cambench/env/environment.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/plugin.h"
#include "cambench/policies/registry.h"

namespace cambench {
namespace {

PolicyRegistry& registry_with_plugin() {
  static PolicyRegistry* r = [] {
    auto* registry = new PolicyRegistry;
    register_builtin_policies(*registry);
    load_plugin(CAMBENCH_EXAMPLE_PLUGIN, *registry);
    return registry;
  }();
  return *r;
}

// A drqn model with random weights for the paper preset's 43 features (both presets give the same
// feature definition). Written to a temporary name and renamed: test processes run in parallel.
std::string drqn_model_path() {
  namespace fs = std::filesystem;
  static const std::string path = [] {
    const fs::path target = fs::temp_directory_path() / "cambench_conformance_drqn.json";
    const fs::path tmp = target.string() + "." + std::to_string(::getpid());
    {
      std::ofstream out(tmp);
      out << drqn::model_file_text(drqn::LstmQParameters<float>::initial(43, 32, kDiscreteActionCount, 5),
                                   EnvironmentOptions::preset_by_name("paper"), DrqnOptions{}, "");
    }
    fs::rename(tmp, target);
    return target.string();
  }();
  return path;
}

std::vector<std::string> specs() {
  std::vector<std::string> out;
  for (const PolicyInfo* p : registry_with_plugin().policies()) {
    // drqn runs a trained model (random weights here: the contract is the same).
    out.push_back(p->name == "drqn" ? "drqn(model=" + drqn_model_path() + ")" : p->name);
    for (const PolicyParameter& q : p->parameters) {
      if (q.name == "info") out.push_back(p->name + "(info=truth)");
    }
  }
  // nlopt's other modes: a stochastic global algorithm with a local polish (seeded: deterministic),
  // a gradient-based one (finite differences), and the min-fuel objective.
  out.emplace_back("nlopt(algorithm=GN_ISRES,local=LN_COBYLA,budget=200)");
  out.emplace_back("nlopt(algorithm=LD_MMA,budget=100)");
  out.emplace_back("nlopt(objective=min-fuel,deviations=ignore)");
  // The planners as they were before belief and restoring burns, and min-fuel's chance constraint.
  out.emplace_back("nlopt(belief=point,restore=off,starts=3)");
  out.emplace_back("cem(belief=point,restore=off)");
  out.emplace_back("nlopt(objective=min-fuel,risk=0.01)");
  return out;
}

class PolicyConformanceTest : public ::testing::TestWithParam<std::string> {};

// The checks themselves are the library's (cambench/policies/conformance.h), so that plug-ins and
// Python policies pass the very same ones.
std::string listed(const std::vector<std::string>& problems) {
  std::string out;
  for (const std::string& p : problems) out += "\n  " + p;
  return out;
}

TEST_P(PolicyConformanceTest, ValidActionsWithinTheFuelForZeroOneAndManyDebris) {
  const auto problems =
      conformance_problems(registry_with_plugin(), GetParam(), ConformanceCheck::kValidActions);
  EXPECT_TRUE(problems.empty()) << GetParam() << listed(problems);
}

TEST_P(PolicyConformanceTest, DeterministicForASeed) {
  const auto problems =
      conformance_problems(registry_with_plugin(), GetParam(), ConformanceCheck::kDeterministic);
  EXPECT_TRUE(problems.empty()) << GetParam() << listed(problems);
}

TEST_P(PolicyConformanceTest, ReadsTheTruthOnlyWithInfoTruth) {
  const bool oracle = GetParam().find("info=truth") != std::string::npos;
  EXPECT_EQ(registry_with_plugin().make(GetParam())->needs().truth, oracle);
  const auto problems =
      conformance_problems(registry_with_plugin(), GetParam(), ConformanceCheck::kTruthOnlyWhenAsked);
  EXPECT_TRUE(problems.empty()) << GetParam() << listed(problems);
}

// The checks find what they look for: a policy that overspends, one that draws from a clock-seeded
// stream, one that peeks at the truth without asking.
class Misbehaving final : public Policy {
 public:
  enum class Kind { kOverspends, kNondeterministic, kPeeks };
  explicit Misbehaving(Kind kind) : kind_(kind) {}
  void reset(const EpisodeInfo&) override {}
  Action act(const Observation& obs) override {
    Action a;
    a.wait_s = 3600.0;
    if (kind_ == Kind::kOverspends) a.dv_mps = Vec3(0.0, obs.fuel_left_mps + 1.0, 0.0);
    if (kind_ == Kind::kNondeterministic)
      a.dv_mps = Vec3(0.0, 1e-5 * static_cast<double>(++global_ % 1000), 0.0);
    if (kind_ == Kind::kPeeks && obs.truth) a.dv_mps = Vec3(0.0, 0.01, 0.0);
    return a;
  }

 private:
  Kind kind_;
  static inline int global_ = 0;
};

TEST(ConformanceChecksTest, FindMisbehavingPolicies) {
  PolicyRegistry r;
  for (auto [name, kind] : {std::pair{"overspends", Misbehaving::Kind::kOverspends},
                            std::pair{"nondeterministic", Misbehaving::Kind::kNondeterministic},
                            std::pair{"peeks", Misbehaving::Kind::kPeeks}}) {
    r.add({name, "misbehaves", {}, [kind = kind](const PolicyConfig&) -> std::unique_ptr<Policy> {
             return std::make_unique<Misbehaving>(kind);
           }});
  }
  const auto overspends = conformance_problems(r, "overspends", ConformanceCheck::kValidActions);
  ASSERT_FALSE(overspends.empty());
  EXPECT_NE(overspends.front().find("m/s of fuel left"), std::string::npos) << overspends.front();
  EXPECT_TRUE(conformance_problems(r, "overspends", ConformanceCheck::kDeterministic).empty());
  EXPECT_FALSE(conformance_problems(r, "nondeterministic", ConformanceCheck::kDeterministic).empty());
  EXPECT_FALSE(conformance_problems(r, "peeks", ConformanceCheck::kTruthOnlyWhenAsked).empty());
  EXPECT_TRUE(conformance_problems(r, "peeks", ConformanceCheck::kValidActions).empty());
  // A spec that does not configure is a problem reported, not an exception.
  const auto unknown = conformance_problems(r, "nonexistent", ConformanceCheck::kValidActions);
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_NE(unknown.front().find("the policy failed"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(AllPolicies, PolicyConformanceTest, ::testing::ValuesIn(specs()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name;
                           for (char c : info.param)
                             name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

TEST(PluginTest, BadPluginsAreRefusedWithTheirReason) {
  PolicyRegistry r;
  try {
    load_plugin("/nonexistent/plugin.so", r);
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/plugin.so: cannot be loaded"), std::string::npos);
  }
  // A shared library that is not a plug-in.
  const std::string libm = "/lib/x86_64-linux-gnu/libm.so.6";
  if (std::filesystem::exists(libm)) {
    try {
      load_plugin(libm, r);
      FAIL();
    } catch (const PluginError& e) {
      EXPECT_NE(std::string(e.what()).find("not a cambench plug-in"), std::string::npos) << e.what();
    }
  }
  const auto refusal = [&r](const std::string& path) {
    try {
      load_plugin(path, r);
    } catch (const PluginError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  // Always by path: a bare name is a file in the working directory, never a search of the system's
  // library path.
  EXPECT_EQ(refusal("libm.so.6"), "libm.so.6: cannot be loaded: no such file");
  EXPECT_EQ(refusal("/tmp"), "/tmp: cannot be loaded: not a regular file");
  // A truncated library is refused before dlopen, which would die of SIGBUS on it; so is a text file.
  namespace fs = std::filesystem;
  const fs::path cut =
      fs::temp_directory_path() / ("cambench_truncated_" + std::to_string(::getpid()) + ".so");
  fs::copy_file(CAMBENCH_EXAMPLE_PLUGIN, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  EXPECT_NE(refusal(cut.string()).find("cannot be loaded: truncated (its contents end at byte"),
            std::string::npos)
      << refusal(cut.string());
  std::ofstream(cut, std::ios::trunc) << "not a library\n";
  EXPECT_EQ(refusal(cut.string()), cut.string() + ": cannot be loaded: not a 64-bit ELF shared library");
  fs::remove(cut);
  // The same plug-in twice: its policy name is taken.
  load_plugin(CAMBENCH_EXAMPLE_PLUGIN, r);
  EXPECT_TRUE(r.find("radial-kick"));
  EXPECT_THROW(load_plugin(CAMBENCH_EXAMPLE_PLUGIN, r), PluginError);
}

}  // namespace
}  // namespace cambench
