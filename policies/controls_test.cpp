// The controls for learned policies: `random` (uniform over the 625-action grid, within the fuel) and
// `blind` (one fixed burn at a fixed time, whatever it observes).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>

#include "cambench/astro/frames.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/registry.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

Scenario scenario(double window_days) {
  GeneratorOptions o;
  o.set("window_days", std::to_string(window_days));
  o.set("n_debris", "2");
  return generate_scenario(o, 21, 0);
}

struct Played {
  std::vector<Action> actions;
  std::vector<double> times_s;
  EpisodeOutcome outcome;
};

Played play(const std::string& spec, const Scenario& s, std::uint64_t seed, const char* preset = "paper") {
  Environment env(EnvironmentOptions::preset_by_name(preset));
  std::unique_ptr<Policy> policy = global_policy_registry().make(spec);
  Played p;
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation& obs, const Action& a, const Environment&) {
    p.actions.push_back(a);
    p.times_s.push_back(obs.time_s);
  };
  p.outcome = *play_episode(env, *policy, s, EpisodeSeeds::for_scenario(s.id, seed), hooks).outcome;
  return p;
}

// The index of a value in the grid {0, 0.01, 0.05, 0.1, -0.05}.
int grid_index(double v) {
  for (int k = 0; k < 5; ++k) {
    if (std::abs(v - kDiscreteActionValues[static_cast<std::size_t>(k)]) < 1e-12) return k;
  }
  return -1;
}

TEST(ControlsTest, RandomDrawsTheGridUniformlyFromItsOwnSeed) {
  const Scenario s = scenario(0.5);
  std::array<int, 5> radial{};
  std::array<int, 5> wait{};
  int decisions = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Played p = play("random", s, seed);
    EXPECT_EQ(p.outcome.infeasible_actions, 0);
    for (const Action& a : p.actions) {
      const int r = grid_index(a.dv_mps.x());
      const int w = grid_index(a.wait_s / 86400.0);
      ASSERT_GE(r, 0);
      ASSERT_GE(w, 0);
      ++radial[static_cast<std::size_t>(r)];
      ++wait[static_cast<std::size_t>(w)];
      ++decisions;
    }
  }
  // Each of the 5 values about a fifth of the time: within 5 standard deviations of a binomial.
  const double expected = decisions / 5.0;
  const double sd = std::sqrt(decisions * 0.2 * 0.8);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(radial[static_cast<std::size_t>(k)], expected, 5.0 * sd) << "dv_R value " << k;
    EXPECT_NEAR(wait[static_cast<std::size_t>(k)], expected, 5.0 * sd) << "wait value " << k;
  }
  // The same scenario and seed give the same actions; another seed others.
  const Played a = play("random", s, 3), b = play("random", s, 3), c = play("random", s, 4);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (std::size_t k = 0; k < a.actions.size(); ++k) EXPECT_EQ(a.actions[k].dv_mps, b.actions[k].dv_mps);
  bool differs = a.actions.size() != c.actions.size();
  for (std::size_t k = 0; !differs && k < a.actions.size(); ++k)
    differs = a.actions[k].dv_mps != c.actions[k].dv_mps;
  EXPECT_TRUE(differs);
}

TEST(ControlsTest, BlindBurnsOnceAtItsTimeThenCoasts) {
  const Scenario s = scenario(1.0);
  const Played p = play("blind(dv=0.3,direction=-N,at_hours=5)", s, 0);
  ASSERT_EQ(p.actions.size(), 2U);  // a wait until 5 h, then the burn and a coast
  EXPECT_EQ(p.actions[0].dv_mps, Vec3::Zero());
  EXPECT_DOUBLE_EQ(p.times_s[1], 5 * 3600.0);
  EXPECT_EQ(p.actions[1].dv_mps, Vec3(0.0, 0.0, -0.3));
  EXPECT_LT(p.actions[1].wait_s, 0.0);
  EXPECT_EQ(p.outcome.n_burns, 1);
  EXPECT_NEAR(p.outcome.dv_mps, 0.3, 1e-15);
  // Whatever the noise: the same burn for another seed.
  EXPECT_EQ(play("blind(dv=0.3,direction=-N,at_hours=5)", s, 7).actions[1].dv_mps, Vec3(0.0, 0.0, -0.3));
  // Never more than the fuel; no burn when the window ends first.
  EXPECT_NEAR(play("blind(dv=50)", s, 0).outcome.dv_mps, s.objects[0].fuel_mps, 1e-12);
  EXPECT_EQ(play("blind(at_hours=30)", s, 0).outcome.n_burns, 0);
}

TEST(ControlsTest, BlindBurnsInTheRtnFrameWhateverTheEnvironmentsFrame) {
  const Scenario s = scenario(0.2);
  Environment env(EnvironmentOptions::preset_by_name("space-navigator"));  // inertial dv
  std::unique_ptr<Policy> policy = global_policy_registry().make("blind(dv=0.2,direction=R)");
  Vec3 burn = Vec3::Zero();
  CartesianState at;
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation& obs, const Action& a, const Environment&) {
    if (burn.isZero()) {
      burn = a.dv_mps;
      at = obs.protected_object.state;
    }
  };
  play_episode(env, *policy, s, {1, 2}, hooks);
  EXPECT_LT((burn - 0.2 * rtn_basis(at.position_m, at.velocity_mps).col(0)).norm(), 1e-12);
}

TEST(ControlsTest, BadParametersAreRefused) {
  const PolicyRegistry& r = global_policy_registry();
  EXPECT_THROW(r.make("blind(dv=0)"), std::invalid_argument);
  EXPECT_THROW(r.make("blind(dv=-1)"), std::invalid_argument);
  EXPECT_THROW(r.make("blind(at_hours=-2)"), std::invalid_argument);
  EXPECT_THROW(r.make("blind(direction=up)"), std::invalid_argument);
  EXPECT_THROW(r.make("random(seed=3)"), std::invalid_argument);  // it has no parameters
}

}  // namespace
}  // namespace cambench
