// The conformance suite every policy passes: each registered one with its defaults (and with
// info=truth where it has that parameter), and the example plug-in loaded as a plug-in is loaded.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cambench/core/environment.h"
#include "cambench/policies/drqn_model_file.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/plugin.h"
#include "cambench/policies/registry.h"
#include "cambench/scenarios/generator.h"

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
  return out;
}

// Short scenarios with 0, 1 and 5 debris (planted hits, so that planners act).
std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  for (const char* n : {"1", "5"}) {
    GeneratorOptions o;
    o.set("window_days", "0.1");
    o.set("n_debris", n);
    o.set("pos_sigma_m", "200");
    out.push_back(generate_scenario(o, 17, out.size()));
  }
  Scenario alone = out.front();
  alone.id = "alone";
  alone.objects.resize(1);
  out.push_back(alone);
  return out;
}

struct Trace {
  std::vector<Action> actions;
  EpisodeOutcome outcome;
};

// A policy seen through a wrapper that fills Observation::truth with nonsense before each decision:
// a policy that did not ask for the truth must act the same.
class PoisonedTruth final : public Policy {
 public:
  explicit PoisonedTruth(std::unique_ptr<Policy> inner) : inner_(std::move(inner)) {}
  ObservationNeeds needs() const override { return inner_->needs(); }
  void reset(const EpisodeInfo& info) override { inner_->reset(info); }
  Action act(const Observation& observation) override {
    Observation poisoned = observation;
    poisoned.truth = std::vector<CartesianState>(observation.debris.size() + 1,
                                                 CartesianState{Vec3(1, 2, 3), Vec3(4, 5, 6)});
    return inner_->act(poisoned);
  }

 private:
  std::unique_ptr<Policy> inner_;
};

// One episode as the runner plays it (play_episode, the runner's seeds for (scenario, seed)).
Trace drive(const std::string& spec, const Scenario& scenario, std::uint64_t seed, const std::string& preset,
            bool poisoned_truth) {
  Environment env(EnvironmentOptions::preset_by_name(preset));
  std::unique_ptr<Policy> policy = registry_with_plugin().make(spec);
  if (poisoned_truth) policy = std::make_unique<PoisonedTruth>(std::move(policy));
  Trace trace;
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation& obs, const Action& a, const Environment&) {
    EXPECT_TRUE(a.dv_mps.allFinite() && std::isfinite(a.wait_s)) << spec;
    EXPECT_LE(a.dv_mps.norm(), obs.fuel_left_mps + 1e-12) << spec << ": asks for more fuel than is left";
    trace.actions.push_back(a);
  };
  trace.outcome =
      *play_episode(env, *policy, scenario, EpisodeSeeds::for_scenario(scenario.id, seed), hooks).outcome;
  return trace;
}

class PolicyConformanceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PolicyConformanceTest, ValidActionsWithinTheFuelForZeroOneAndManyDebris) {
  for (const char* preset : {"paper", "space-navigator"}) {
    for (const Scenario& s : scenarios()) {
      const Trace t = drive(GetParam(), s, 3, preset, false);
      EXPECT_EQ(t.outcome.infeasible_actions, 0) << s.id;
      EXPECT_LE(t.outcome.dv_mps, s.objects[0].fuel_mps + 1e-9);
      EXPECT_GE(t.outcome.n_decisions, 1);
    }
  }
}

TEST_P(PolicyConformanceTest, DeterministicForASeed) {
  const Scenario s = scenarios()[1];
  const Trace a = drive(GetParam(), s, 5, "paper", false);
  const Trace b = drive(GetParam(), s, 5, "paper", false);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (std::size_t k = 0; k < a.actions.size(); ++k) {
    EXPECT_EQ(a.actions[k].dv_mps, b.actions[k].dv_mps);
    EXPECT_EQ(a.actions[k].wait_s, b.actions[k].wait_s);
  }
  EXPECT_EQ(a.outcome.reward.total, b.outcome.reward.total);
}

TEST_P(PolicyConformanceTest, ReadsTheTruthOnlyWithInfoTruth) {
  const bool oracle = GetParam().find("info=truth") != std::string::npos;
  EXPECT_EQ(registry_with_plugin().make(GetParam())->needs().truth, oracle);
  if (oracle) return;
  const Scenario s = scenarios()[1];
  const Trace plain = drive(GetParam(), s, 8, "paper", false);
  const Trace poisoned = drive(GetParam(), s, 8, "paper", true);
  ASSERT_EQ(plain.actions.size(), poisoned.actions.size());
  for (std::size_t k = 0; k < plain.actions.size(); ++k)
    EXPECT_EQ(plain.actions[k].dv_mps, poisoned.actions[k].dv_mps);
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
  try {
    load_plugin("libm.so.6", r);
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("not a cambench plug-in"), std::string::npos) << e.what();
  }
  // The same plug-in twice: its policy name is taken.
  load_plugin(CAMBENCH_EXAMPLE_PLUGIN, r);
  EXPECT_TRUE(r.find("radial-kick"));
  EXPECT_THROW(load_plugin(CAMBENCH_EXAMPLE_PLUGIN, r), PluginError);
}

}  // namespace
}  // namespace cambench
