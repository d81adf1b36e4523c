// The episode driver: the seeds it derives, the observation it builds from a policy's needs, and its
// loop against the environment stepped by hand.
#include "cambench/policies/episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

Scenario short_scenario() {
  GeneratorOptions o;
  o.set("window_days", "0.05");
  o.set("n_debris", "2");
  return generate_scenario(o, 9, 0);
}

// Waits a fixed time and burns once, at its second decision.
class Scripted final : public Policy {
 public:
  explicit Scripted(ObservationNeeds needs = {}) : needs_(needs) {}
  ObservationNeeds needs() const override { return needs_; }
  void reset(const EpisodeInfo& info) override {
    info_ = info;
    seen_.clear();
  }
  Action act(const Observation& observation) override {
    seen_.push_back(observation);
    Action a;
    a.wait_s = 600.0;
    if (seen_.size() == 2) a.dv_mps = Vec3(0.0, 0.05, 0.0);
    return a;
  }
  EpisodeInfo info_;
  std::vector<Observation> seen_;

 private:
  ObservationNeeds needs_;
};

// Policies see the same noise for the same (scenario, seed): common random numbers.
TEST(EpisodeTest, SeedsAreCommonToAllPoliciesAndDistinctAcrossScenarios) {
  const EpisodeSeeds a = EpisodeSeeds::for_scenario("gen-5-0", 3);
  EXPECT_EQ(a.noise, EpisodeSeeds::for_scenario("gen-5-0", 3).noise);
  EXPECT_NE(a.noise, EpisodeSeeds::for_scenario("gen-5-1", 3).noise);
  EXPECT_NE(a.noise, EpisodeSeeds::for_scenario("gen-5-0", 4).noise);
  EXPECT_NE(a.noise, a.policy);
}

TEST(EpisodeTest, InfoDescribesTheScenarioAndTheEnvironment) {
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  const Scenario s = short_scenario();
  env.reset(s, 1);
  const EpisodeInfo info = episode_info(env, 77);
  EXPECT_EQ(info.scenario_id, s.id);
  EXPECT_EQ(info.duration_s, s.duration_s);
  EXPECT_EQ(info.n_debris, 2);
  EXPECT_EQ(info.fuel_budget_mps, s.objects[0].fuel_mps);
  EXPECT_EQ(info.seed, 77U);
  EXPECT_EQ(info.environment, &env.options());
  EXPECT_EQ(info.predictor, &env.predictor());
  EXPECT_EQ(info.feature_count, env.feature_count());
}

TEST(EpisodeTest, TheObservationCarriesWhatTheNeedsAskForAndNothingElse) {
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  env.reset(short_scenario(), 4);
  Observation scratch;
  // Nothing asked: the environment's own observation, without predictions or features.
  const Observation& plain = observation_for({}, env, &scratch);
  EXPECT_EQ(&plain, &env.observation());
  EXPECT_TRUE(plain.predictions.empty());
  EXPECT_TRUE(plain.features.empty());
  EXPECT_FALSE(plain.truth);

  ObservationNeeds predictions;
  predictions.predictions = true;
  const Observation& p = observation_for(predictions, env, &scratch);
  ASSERT_EQ(p.predictions.size(), 2U);
  EXPECT_TRUE(p.features.empty());
  EXPECT_FALSE(p.truth);
  EXPECT_EQ(p.predictions[1].tca_s, env.predict(env.observation())[1].tca_s);

  ObservationNeeds features;
  features.features = true;
  const Observation& f = observation_for(features, env, &scratch);
  EXPECT_EQ(static_cast<int>(f.features.size()), env.feature_count());
  EXPECT_EQ(f.predictions.size(), 2U);

  // An oracle: the true states replace the noisy ones.
  ObservationNeeds truth;
  truth.truth = true;
  const Observation& t = observation_for(truth, env, &scratch);
  const std::vector<CartesianState> states = env.truth();
  ASSERT_TRUE(t.truth);
  EXPECT_EQ(t.protected_object.state.position_m, states[0].position_m);
  EXPECT_EQ(t.debris[1].state.velocity_mps, states[2].velocity_mps);
  EXPECT_NE(env.observation().debris[1].state.position_m, states[2].position_m);  // the noise is on
}

// play_episode is the loop one would write by hand: the same seeds, actions and outcome.
TEST(EpisodeTest, PlaysTheEpisodeAsSteppingByHandDoes) {
  const Scenario s = short_scenario();
  const EpisodeSeeds seeds = EpisodeSeeds::for_scenario(s.id, 2);
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  ObservationNeeds needs;
  needs.predictions = true;
  Scripted played(needs);
  int decisions = 0;
  int steps = 0;
  double reward = 0.0;
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation& obs, const Action& a, const Environment& e) {
    EXPECT_EQ(obs.decision, decisions);
    EXPECT_EQ(&e, &env);
    EXPECT_EQ(a.wait_s, 600.0);
    ++decisions;
  };
  hooks.on_step = [&](const StepResult& r, const Environment&) {
    ++steps;
    reward += r.reward;
  };
  const EpisodeSummary summary = play_episode(env, played, s, seeds, hooks);
  const EpisodeOutcome outcome = *summary.outcome;
  EXPECT_EQ(played.info_.seed, seeds.policy);
  EXPECT_FALSE(summary.oracle);
  EXPECT_GE(summary.decision_s, 0.0);
  EXPECT_EQ(decisions, outcome.n_decisions);
  EXPECT_EQ(steps, outcome.n_decisions);
  EXPECT_EQ(reward, outcome.shaped_return);
  EXPECT_EQ(outcome.n_burns, 1);

  Environment by_hand(EnvironmentOptions::preset_by_name("paper"));
  Scripted manual(needs);
  by_hand.reset(s, seeds.noise);
  manual.reset(episode_info(by_hand, seeds.policy));
  while (!by_hand.done()) {
    Observation obs = by_hand.observation();
    obs.predictions = by_hand.predict(obs);
    by_hand.step(manual.act(obs));
  }
  ASSERT_EQ(manual.seen_.size(), played.seen_.size());
  for (std::size_t k = 0; k < manual.seen_.size(); ++k) {
    EXPECT_EQ(manual.seen_[k].debris[0].state.position_m, played.seen_[k].debris[0].state.position_m);
    EXPECT_EQ(manual.seen_[k].predictions[0].miss_m, played.seen_[k].predictions[0].miss_m);
  }
  EXPECT_EQ(by_hand.outcome().reward.total, outcome.reward.total);
  EXPECT_EQ(by_hand.outcome().pc_total, outcome.pc_total);
}

TEST(EpisodeTest, WhatThePolicyThrowsReachesTheCaller) {
  class Throws final : public Policy {
   public:
    void reset(const EpisodeInfo&) override {}
    Action act(const Observation&) override { throw std::runtime_error("policy failed"); }
  } policy;
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  EXPECT_THROW(play_episode(env, policy, short_scenario(), {1, 2}), std::runtime_error);
}

// The memo gives what Environment::predict gives, byte for byte, shares it only for the very same
// observation, and forgets what it made for another scenario.
TEST(EpisodeTest, PredictionMemoSharesOnlyTheSameObservation) {
  const auto same = [](const std::vector<PredictedConjunction>& a,
                       const std::vector<PredictedConjunction>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k].found != b[k].found || a[k].tca_s != b[k].tca_s || a[k].miss_m != b[k].miss_m ||
          a[k].pc != b[k].pc || a[k].cov_debris_m2 != b[k].cov_debris_m2)
        return false;
    }
    return true;
  };
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  const Scenario s = short_scenario();
  env.reset(s, 1);
  PredictionMemo memo;
  Observation obs = env.observation();
  const std::vector<PredictedConjunction> direct = env.predict(obs);
  EXPECT_TRUE(same(memo.predict(env, obs), direct));
  EXPECT_TRUE(same(memo.predict(env, obs), direct));
  EXPECT_EQ(memo.misses(), 1);
  EXPECT_EQ(memo.hits(), 1);
  // One bit of one debris' velocity is another observation.
  Observation moved = obs;
  moved.debris[1].state.velocity_mps.x() = std::nextafter(moved.debris[1].state.velocity_mps.x(), 1e9);
  memo.predict(env, moved);
  EXPECT_EQ(memo.misses(), 2);
  Observation later = obs;
  later.time_s += 1.0;
  memo.predict(env, later);
  EXPECT_EQ(memo.misses(), 3);
  // Other environment options: nothing made before is used.
  EnvironmentOptions loose = EnvironmentOptions::preset_by_name("paper");
  loose.set("prediction_rtol", "1e-6");
  Environment other(loose);
  other.reset(s, 1);
  EXPECT_TRUE(same(memo.predict(other, obs), other.predict(obs)));
  EXPECT_EQ(memo.misses(), 4);
  EXPECT_TRUE(same(memo.predict(env, obs), direct));
  EXPECT_EQ(memo.misses(), 5);
}

}  // namespace
}  // namespace cambench
