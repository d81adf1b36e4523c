// The DRQN's options the paper leaves open (docs/drqn.md): factored exploration, time-limit bootstrapping,
// the previous action as an input, replay counted in transitions, the head's initial values, action
// sets; and training.csv's diagnostics.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cambench/base/random.h"
#include "cambench/drqn/drqn.h"
#include "cambench/drqn/episode_replay.h"
#include "cambench/env/discrete_actions.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/registry.h"
#include "cambench/scenarios/generator.h"
#include "inputs.h"

namespace cambench {
namespace {

using drqn::EpisodeReplay;
using drqn::MatrixX;
using drqn::StoredEpisode;

StoredEpisode episode_of(int length, float tag) {
  StoredEpisode e;
  e.observations = MatrixX<float>::Constant(2, length + 1, tag);
  e.observations(0, length) = tag + 0.5F;  // the one after the last decision
  e.actions.assign(static_cast<std::size_t>(length), 1);
  e.rewards.assign(static_cast<std::size_t>(length), tag);
  return e;
}

TEST(DrqnOptionsTest, ReplayCountsEpisodesOrTransitions) {
  EpisodeReplay by_episodes(2);
  EpisodeReplay by_transitions(10, true);
  for (int k = 0; k < 4; ++k) {
    by_episodes.add(episode_of(4, static_cast<float>(k)));
    by_transitions.add(episode_of(4, static_cast<float>(k)));
  }
  EXPECT_EQ(by_episodes.episodes(), 2);
  EXPECT_EQ(by_transitions.episodes(), 2);  // 8 transitions; a third episode would make 12 > 10
  EXPECT_EQ(by_transitions.transitions(), 8);
  by_transitions.add(episode_of(30, 9.0F));  // longer than the capacity: kept alone
  EXPECT_EQ(by_transitions.episodes(), 1);
  EXPECT_EQ(by_transitions.transitions(), 30);
}

TEST(DrqnOptionsTest, ATruncatedEpisodeBootstrapsFromItsLastObservation) {
  for (bool truncated : {false, true}) {
    EpisodeReplay replay(10);
    StoredEpisode e = episode_of(3, 1.0F);
    e.truncated = truncated;
    replay.add(std::move(e));
    Random r(1);
    const drqn::SequenceBatch<float> b = replay.sample(1, 3, 0, false, 4, r);
    EXPECT_EQ(b.terminal[0], 0);
    EXPECT_EQ(b.terminal[2], truncated ? 0 : 1);
    EXPECT_EQ(b.valid[2], 1);
    EXPECT_EQ(b.inputs(0, 3), 1.5F);  // the observation the last transition leads to
  }
}

TEST(DrqnOptionsTest, FactoredExplorationTriesNoBurnHalfTheTime) {
  Random r(5);
  int no_burn_factored = 0, no_burn_uniform = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    no_burn_factored += discrete_action(feasible_random_factored(r, 10.0)).dv_mps.isZero();
    no_burn_uniform += discrete_action(feasible_random(r, 10.0)).dv_mps.isZero();
  }
  EXPECT_NEAR(no_burn_factored, n / 2.0, 5 * std::sqrt(n * 0.25));
  EXPECT_NEAR(no_burn_uniform, n * 5.0 / 625.0, 5 * std::sqrt(n * 0.008));
  // Without fuel for the smallest burn (0.01 m/s), only the waits remain.
  for (int k = 0; k < 200; ++k) EXPECT_LT(feasible_random_factored(r, 0.009), 5);
}

TEST(DrqnOptionsTest, ThePreviousActionIsFiveInputs) {
  std::vector<double> input{7.0};
  drqn::append_previous_action(-1, &input);
  EXPECT_EQ(input, (std::vector<double>{7.0, 0, 0, 0, 0, 0}));
  input.clear();
  drqn::append_previous_action(((3 * 5 + 4) * 5 + 1) * 5 + 2, &input);  // dv 0.1, -0.05, 0.01; wait 0.05
  ASSERT_EQ(input.size(), 5U);
  EXPECT_NEAR(input[0], 1.0, 1e-12);
  EXPECT_NEAR(input[1], -0.5, 1e-12);
  EXPECT_NEAR(input[2], 0.1, 1e-12);
  EXPECT_NEAR(input[3], 0.5, 1e-12);
  EXPECT_EQ(input[4], 1.0);
}

std::vector<Scenario> small_bank() {
  GeneratorOptions o;
  o.set("window_days", "0.05");
  o.set("n_debris", "1");
  return {generate_scenario(o, 3, 0), generate_scenario(o, 3, 1)};
}

DrqnOptions small_options(const std::string& extra) {
  PolicyConfig c = global_policy_registry().configure(
      "drqn(hidden=8,batch=4,unroll=4,learning_starts=1,train_every=1" + extra + ")");
  return DrqnOptions::from_config(c);
}

std::vector<DrqnEpisodeRecord> train(const std::string& extra, int episodes, std::string* model = nullptr,
                                     int threads = 1) {
  DrqnTrainer t(small_bank(), EnvironmentOptions::preset_by_name("paper"), small_options(extra), 4, episodes);
  t.set_threads(threads);
  std::vector<DrqnEpisodeRecord> rows;
  while (t.episodes_done() < episodes) {
    for (DrqnEpisodeRecord& r : t.run_episodes()) rows.push_back(std::move(r));
  }
  if (model) *model = t.model_json("");
  return rows;
}

// The weights of a model file's text.
std::string weights_of(const std::string& model) {
  const auto at = model.find("\"state_dict\"");
  return model.substr(at, model.find("\n  }", at) - at);
}

TEST(DrqnOptionsTest, EveryOptionTrainsDeterministicallyIsRecordedAndMatters) {
  std::string defaults;
  train("", 4, &defaults);
  for (const char* extra :
       {",explore=factored", ",time_limit=bootstrap", ",prev_action=1", ",replay_unit=transitions,replay=1",
        ",q_init=-1", ",value_rescale=1", ",q_max=0", ",slices=2", ",envs=3"}) {
    std::string model_a, model_b;
    const auto a = train(extra, 4, &model_a);
    const auto b = train(extra, 4, &model_b);
    // Slicing a batch changes only the order of a float sum, which on some processors leaves every
    // weight of so small a network as it was; what it must keep is determinism and its record.
    if (std::string(extra) != ",slices=2") {
      EXPECT_TRUE(weights_of(model_a) != weights_of(defaults)) << extra << " changed nothing";
    }
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].episode_return, b[k].episode_return) << extra;
    EXPECT_EQ(model_a, model_b) << extra;
    EXPECT_GT(a.back().learning_steps, 0) << extra;
    const std::string key(extra + 1, std::string(extra + 1).find('='));
    EXPECT_NE(model_a.find("\"" + key + "\""), std::string::npos) << key;
  }
  EXPECT_THROW(small_options(",explore=greedy"), std::invalid_argument);
  EXPECT_THROW(small_options(",time_limit=maybe"), std::invalid_argument);
  EXPECT_THROW(small_options(",prev_action=2"), std::invalid_argument);
  EXPECT_THROW(small_options(",replay_unit=days"), std::invalid_argument);
  EXPECT_THROW(small_options(",q_init=low"), std::invalid_argument);
  EXPECT_THROW(small_options(",q_init=1e9"), std::invalid_argument);
  EXPECT_THROW(small_options(",q_max=high"), std::invalid_argument);
  EXPECT_THROW(small_options(",q_max=1e9"), std::invalid_argument);
  EXPECT_THROW(small_options(",q_max=nan"), std::invalid_argument);
  EXPECT_THROW(small_options(",slices=0"), std::invalid_argument);
  EXPECT_THROW(small_options(",slices=5"), std::invalid_argument);  // more slices than the batch's 4
  EXPECT_THROW(small_options(",slices=300"), std::invalid_argument);
  EXPECT_THROW(small_options(",envs=0"), std::invalid_argument);
  EXPECT_THROW(small_options(",envs=257"), std::invalid_argument);
  // Unset, q_max, slices and envs are not written: such a model has the bytes it had before they existed.
  EXPECT_EQ(defaults.find("\"q_max\""), std::string::npos);
  EXPECT_EQ(defaults.find("\"slices\""), std::string::npos);
  EXPECT_EQ(defaults.find("\"envs\""), std::string::npos);
}

// The threads change no bit of a training: the same rows and model file with one, two or more threads
// than slices or environments; and with the default one slice and one environment, they are unused.
TEST(DrqnOptionsTest, ThreadsChangeNoBitOfATraining) {
  for (const char* extra : {",slices=2", ",slices=3", "", ",envs=3", ",envs=2,slices=2"}) {
    std::string one, two, eight;
    const auto a = train(extra, 4, &one, 1);
    const auto b = train(extra, 4, &two, 2);
    train(extra, 4, &eight, 8);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].episode_return, b[k].episode_return) << extra;
      // NaN before learning starts; every other loss the same bits.
      EXPECT_TRUE(a[k].mean_loss == b[k].mean_loss ||
                  (std::isnan(a[k].mean_loss) && std::isnan(b[k].mean_loss)))
          << extra << " episode " << k;
    }
    EXPECT_GT(a.back().learning_steps, 0);
    EXPECT_EQ(one, two) << extra;
    EXPECT_EQ(one, eight) << extra;
  }
  DrqnTrainer t(small_bank(), EnvironmentOptions::preset_by_name("paper"), small_options(""), 4, 1);
  EXPECT_THROW(t.set_threads(0), std::invalid_argument);
}

// q_init=Q: before any learning every action's Q-value is Q, whatever the input (the head's weights
// are zero), so no untried action looks better than another; the default gives them a spread.
TEST(DrqnOptionsTest, QInitStartsEveryActionAtTheSameValue) {
  for (const char* extra : {",q_init=-0.5", ""}) {
    DrqnTrainer t(small_bank(), EnvironmentOptions::preset_by_name("paper"), small_options(extra), 4, 1);
    DrqnModel m = DrqnModel::parse(t.model_json(""), "m.json");
    std::vector<double> x(static_cast<std::size_t>(m.input_size()), 0.3);
    const std::vector<float> q = m.step(x);
    ASSERT_EQ(q.size(), static_cast<std::size_t>(kDiscreteActionCount));
    const auto [lo, hi] = std::minmax_element(q.begin(), q.end());
    if (*extra) {
      EXPECT_EQ(*lo, -0.5F);
      EXPECT_EQ(*hi, -0.5F);
      EXPECT_NE(t.model_json("").find("\"q_init\": -0.5"), std::string::npos);
    } else {
      EXPECT_GT(*hi - *lo, 0.1F);
      EXPECT_NE(t.model_json("").find("\"q_init\": \"uniform\""), std::string::npos);
    }
  }
}

// An action set: parsed and refused by name; acting and exploring keep to it; the whole set is the
// unrestricted choice, draw for draw.
TEST(DrqnOptionsTest, TheActionSetBoundsEveryChoice) {
  EXPECT_TRUE(parse_action_set("all", "a").empty());
  EXPECT_EQ(parse_action_set("75+0", "a"), (std::vector<int>{0, 75}));
  EXPECT_EQ(action_set_text(parse_action_set("75+0+3", "a")), "0+3+75");
  for (const char* bad : {"625", "-1", "x", "0+0", "75", "0++75", ""})
    EXPECT_THROW(parse_action_set(bad, "a"), std::invalid_argument) << bad;
  const std::vector<int> allowed{0, 75, 600};
  std::vector<float> q(kDiscreteActionCount, 0.0F);
  q[3] = 5.0F;    // not allowed
  q[75] = 2.0F;   // 0.1 m/s
  q[600] = 1.0F;  // 0.071 m/s
  EXPECT_EQ(feasible_argmax(q.data(), 10.0, allowed), 75);
  EXPECT_EQ(feasible_argmax(q.data(), 0.08, allowed), 600);  // 75's burn does not fit
  EXPECT_EQ(feasible_argmax(q.data(), 0.0, allowed), 0);
  Random r(1), a(2), b(2);
  int coasts = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const int x = feasible_random(r, 10.0, allowed);
    EXPECT_TRUE(x == 0 || x == 75 || x == 600) << x;
    coasts += feasible_random_factored(r, 10.0, allowed) == 0;
    EXPECT_EQ(feasible_random(a, 10.0, {}), feasible_random(b, 10.0));
    EXPECT_EQ(feasible_random_factored(a, 10.0, {}), feasible_random_factored(b, 10.0));
  }
  EXPECT_NEAR(coasts, n / 2.0, 5 * std::sqrt(n * 0.25));
  EXPECT_THROW(small_options(",actions=75"), std::invalid_argument);
}

// A model trained on an action set records it and acts within it as a policy.
TEST(DrqnOptionsTest, AModelKeepsToItsActionSet) {
  std::string text;
  const auto rows = train(",actions=0+75,eps_start=0.5", 3, &text);
  EXPECT_NE(text.find("\"actions\": \"0+75\""), std::string::npos);
  const DrqnModel model = DrqnModel::parse(text, "m.json");
  EXPECT_EQ(model.actions(), (std::vector<int>{0, 75}));
  for (const auto& row : rows) EXPECT_NEAR(row.dv_mps, 0.1 * row.burns, 1e-12);
  std::string bad = text;
  bad.replace(bad.find("\"0+75\""), 6, "\"75\"");
  try {
    DrqnModel::parse(bad, "m.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("hyperparameters.actions"), std::string::npos) << e.what();
  }
}

TEST(DrqnOptionsTest, AModelWithThePreviousActionRunsAsAPolicy) {
  std::string text;
  train(",prev_action=1", 2, &text);
  const DrqnModel model = DrqnModel::parse(text, "m.json");
  EXPECT_TRUE(model.previous_action_input());
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  const Scenario s = small_bank()[0];
  env.reset(s, 1);
  EXPECT_EQ(model.input_size(), env.feature_count() + drqn::kPreviousActionInputs);
  const std::string path = ::testing::TempDir() + "cambench_prev_action_model.json";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_TRUE(f);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  std::unique_ptr<Policy> policy = global_policy_registry().make("drqn(model=" + path + ")");
  const EpisodeSummary played = play_episode(env, *policy, s, {1, 2});
  EXPECT_GE(played.outcome->n_decisions, 1);
  std::remove(path.c_str());
}

TEST(DrqnOptionsTest, TheDiagnosticsAreTheEpisodesOwn) {
  // gamma 0: each decision's discounted return is its own (scaled) reward, so their mean is the
  // episode's return over its decisions, scaled.
  for (const auto& r : train(",gamma=0,reward_scale=0.5", 3)) {
    EXPECT_NEAR(r.discounted_return_mean, 0.5 * r.episode_return / r.steps,
                1e-5 * (1 + std::abs(r.episode_return)));
    EXPECT_TRUE(std::isfinite(r.q_taken_mean));
    EXPECT_LE(r.burns, r.steps);
    EXPECT_GE(r.dv_mps, 0.0);
    EXPECT_EQ(r.burns == 0, r.dv_mps == 0.0);
  }
}

}  // namespace
}  // namespace cambench
