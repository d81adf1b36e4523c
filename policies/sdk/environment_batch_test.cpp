// The batch of environments: each one the same episode as a lone Environment given the same inputs,
// the same bytes for any thread count, and the three autoreset conventions.
#include "cambench/policies/environment_batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "cambench/base/random.h"
#include "cambench/policies/episode.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

using Autoreset = EnvironmentBatchOptions::Autoreset;

// Short windows (50 base steps), so that episodes end within a few dozen steps.
std::shared_ptr<const std::vector<Scenario>> short_bank() {
  static const auto bank = [] {
    GeneratorOptions o;  // not randomised: that would draw windows of days
    o.set("window_days", "0.05");
    o.set("n_debris", "2");
    auto b = std::make_shared<std::vector<Scenario>>();
    for (std::size_t k = 0; k < 5; ++k) b->push_back(generate_scenario(o, 31, k));
    return b;
  }();
  return bank;
}

EnvironmentOptions paper() { return EnvironmentOptions::preset_by_name("paper"); }

// Random actions of the paper's grid, from one stream: the same sequence for every batch compared.
std::vector<Action> draw_actions(Random& rng, int n) {
  std::vector<Action> a;
  for (int k = 0; k < n; ++k)
    a.push_back(discrete_action(static_cast<int>(rng.next_u64() % kDiscreteActionCount)));
  return a;
}

// Random burns, each followed by one base step (the grid's wait 0), so that episodes last.
std::vector<Action> draw_burns(Random& rng, int n) {
  std::vector<Action> a;
  for (int k = 0; k < n; ++k) a.push_back(discrete_action(static_cast<int>(rng.next_u64() % 125) * 5));
  return a;
}

struct Record {
  std::vector<double> features, rewards, terminal;
  std::vector<std::uint8_t> ended, started;
  bool operator==(const Record&) const = default;
};

Record record(const EnvironmentBatch& b) {
  return {{b.features().begin(), b.features().end()},
          {b.rewards().begin(), b.rewards().end()},
          {b.terminal_features().begin(), b.terminal_features().end()},
          {b.ended().begin(), b.ended().end()},
          {b.started().begin(), b.started().end()}};
}

std::vector<Record> play(int threads, Autoreset autoreset, int steps) {
  EnvironmentBatchOptions o;
  o.size = 4;
  o.threads = threads;
  o.autoreset = autoreset;
  EnvironmentBatch batch(short_bank(), paper(), o);
  batch.reset(2026);
  std::vector<Record> out{record(batch)};
  Random rng(5);
  for (int s = 0; s < steps; ++s) {
    batch.step(draw_actions(rng, o.size));
    out.push_back(record(batch));
  }
  return out;
}

TEST(EnvironmentBatchTest, SameBytesWhateverTheThreadCount) {
  for (const Autoreset autoreset : {Autoreset::kNextStep, Autoreset::kSameStep}) {
    const std::vector<Record> one = play(1, autoreset, 30);
    const std::vector<Record> three = play(3, autoreset, 30);
    ASSERT_EQ(one.size(), three.size());
    int ended = 0;
    for (std::size_t s = 0; s < one.size(); ++s) {
      // Compared as bytes: a NaN would fail ==, and a -0.0 would pass it.
      ASSERT_EQ(one[s].features.size(), three[s].features.size());
      EXPECT_EQ(std::memcmp(one[s].features.data(), three[s].features.data(),
                            one[s].features.size() * sizeof(double)),
                0)
          << "step " << s;
      EXPECT_TRUE(one[s] == three[s]) << "step " << s;
      for (const std::uint8_t e : one[s].ended) ended += e;
    }
    EXPECT_GE(ended, 3) << "the episodes should end and restart within the test";
  }
}

// Environment k, given a start, plays the episode a lone Environment plays with the same scenario,
// seed and actions, as play_episode shows it to a features-only policy.
TEST(EnvironmentBatchTest, EachEnvironmentIsTheLoneEnvironmentsEpisode) {
  const auto bank = short_bank();
  EnvironmentBatchOptions o;
  o.size = 4;  // the last one never started: left alone
  o.threads = 2;
  o.autoreset = Autoreset::kOff;
  EnvironmentBatch batch(bank, paper(), o);
  const std::vector<EpisodeStart> starts{{4, 11}, {0, 12}, {4, 13}};
  batch.start(starts);
  EXPECT_EQ(batch.started()[3], 0);
  std::vector<Environment> lone;
  std::vector<Observation> seen(3);
  for (const EpisodeStart& s : starts) {
    lone.emplace_back(paper());
    lone.back().reset((*bank)[s.scenario], s.noise_seed);
  }
  const ObservationNeeds features{false, true, false};
  Random rng(8);
  const auto f = static_cast<std::size_t>(batch.feature_count());
  int steps = 0;
  for (int step = 0; step < 200; ++step) {
    for (int k = 0; k < 3; ++k) {
      const std::vector<double> row(batch.features().begin() + k * f, batch.features().begin() + (k + 1) * f);
      EXPECT_EQ(row, observation_for(features, lone[k], &seen[k]).features)
          << "env " << k << " step " << step;
      EXPECT_EQ(batch.scenario_index(k), starts[k].scenario);
    }
    bool all_done = true;
    for (const Environment& e : lone) all_done = all_done && e.done();
    if (all_done) break;
    ++steps;
    const std::vector<Action> actions = draw_burns(rng, 4);
    batch.step(actions);
    for (int k = 0; k < 3; ++k) {
      if (lone[k].done()) {
        // Ended and off: left alone, its action ignored.
        EXPECT_EQ(batch.rewards()[k], 0.0);
        EXPECT_EQ(batch.ended()[k], 0);
        continue;
      }
      const StepResult r = lone[k].step(actions[k]);
      EXPECT_EQ(batch.rewards()[k], r.reward);
      EXPECT_EQ(batch.ended()[k], r.done ? 1 : 0);
      EXPECT_EQ(batch.last_step(k).burned, r.burned);
      if (r.done) {
        EXPECT_EQ(batch.outcome(k).reward.total, lone[k].outcome().reward.total);
      }
    }
  }
  for (const Environment& e : lone) EXPECT_TRUE(e.done());
  EXPECT_GE(steps, 4) << "the episodes should last a few steps";
  EXPECT_EQ(batch.rewards()[3], 0.0);
  EXPECT_EQ(batch.observation(3).decision, 0);
  EXPECT_EQ(batch.started()[0], 0);
}

// Next step: the ended environment starts at the following step (reward 0, not ended); same step: it
// ends and starts in one call, its last features kept apart.
TEST(EnvironmentBatchTest, AutoresetFollowsGymnasiumAndStableBaselines) {
  for (const Autoreset autoreset : {Autoreset::kNextStep, Autoreset::kSameStep}) {
    EnvironmentBatchOptions o;
    o.size = 2;
    o.autoreset = autoreset;
    EnvironmentBatch batch(short_bank(), paper(), o);
    batch.reset(3);
    EXPECT_EQ(batch.started()[0], 1);
    EXPECT_EQ(batch.started()[1], 1);
    Action coast;
    coast.wait_s = -1.0;  // no further decision: the episode ends at this step
    batch.step(std::vector<Action>{coast, coast});
    const std::size_t f = static_cast<std::size_t>(batch.feature_count());
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(batch.ended()[k], 1);
      EXPECT_NO_THROW(batch.outcome(k));
      if (autoreset == Autoreset::kSameStep) {
        EXPECT_EQ(batch.started()[k], 1);
        EXPECT_EQ(batch.environment(k).done(), false);
        EXPECT_EQ(batch.observation(k).decision, 0);
        bool any_nonzero = false;
        for (std::size_t j = 0; j < f; ++j)
          any_nonzero = any_nonzero || batch.terminal_features()[k * f + j] != 0.0;
        EXPECT_TRUE(any_nonzero);
      } else {
        EXPECT_EQ(batch.started()[k], 0);
        EXPECT_TRUE(batch.environment(k).done());
      }
    }
    if (autoreset == Autoreset::kNextStep) {
      Action burn;
      burn.dv_mps = Vec3(0.0, 1.0, 0.0);
      batch.step(std::vector<Action>{burn, burn});  // ignored: they start anew
      for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(batch.started()[k], 1);
        EXPECT_EQ(batch.ended()[k], 0);
        EXPECT_EQ(batch.rewards()[k], 0.0);
        EXPECT_FALSE(batch.last_step(k).burned);
        EXPECT_EQ(batch.observation(k).fuel_left_mps, batch.observation(k).fuel_budget_mps);
      }
    }
  }
}

// A seed for each environment: environment k of reset({..., s, ...}) is environment k of reset(s).
TEST(EnvironmentBatchTest, OneSeedIsTheSameSeedForEach) {
  EnvironmentBatchOptions o;
  o.size = 3;
  EnvironmentBatch one(short_bank(), paper(), o), each(short_bank(), paper(), o);
  one.reset(7);
  each.reset(std::vector<std::uint64_t>{7, 7, 7});
  EXPECT_TRUE(record(one) == record(each));
  each.reset(std::vector<std::uint64_t>{7, 8, 7});
  const auto f = static_cast<std::size_t>(one.feature_count());
  for (std::size_t k : {0UL, 2UL})
    EXPECT_TRUE(std::equal(one.features().begin() + k * f, one.features().begin() + (k + 1) * f,
                           each.features().begin() + k * f));
  EXPECT_THROW(each.reset(std::vector<std::uint64_t>{1, 2}), std::invalid_argument);
}

TEST(EnvironmentBatchTest, BadInputIsRefusedBeforeAnythingMoves) {
  EnvironmentBatchOptions o;
  o.size = 2;
  EnvironmentBatch batch(short_bank(), paper(), o);
  Action wait;
  wait.wait_s = 600.0;
  EXPECT_THROW(batch.step(std::vector<Action>{wait, wait}), std::logic_error);  // before reset
  batch.reset(1);
  const std::vector<double> before(batch.features().begin(), batch.features().end());
  Action bad = wait;
  bad.wait_s = 0.5;
  try {
    batch.step(std::vector<Action>{wait, bad});
    FAIL() << "a wait of 0.5 s was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("actions[1]"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::vector<double>(batch.features().begin(), batch.features().end()), before);
  EXPECT_EQ(batch.observation(0).decision, 0);
  EXPECT_THROW(batch.step(std::vector<Action>{wait}), std::invalid_argument);
  EXPECT_THROW(batch.start(std::vector<EpisodeStart>{{0, 1}, {5, 1}}), std::out_of_range);
  EXPECT_THROW(batch.start(std::vector<EpisodeStart>{{0, 1}, {0, 2}, {0, 3}}), std::invalid_argument);
  EXPECT_THROW(batch.start(std::vector<EpisodeStart>{}), std::invalid_argument);
  EXPECT_THROW(batch.outcome(0), std::logic_error);
  EXPECT_THROW(batch.observation(2), std::out_of_range);

  std::string why;
  for (const auto& [size, threads] : {std::pair{0, 1}, {4097, 1}, {2, 0}, {2, 257}}) {
    EnvironmentBatchOptions bad_options;
    bad_options.size = size;
    bad_options.threads = threads;
    EXPECT_FALSE(bad_options.IsValid(&why));
    EXPECT_THROW(EnvironmentBatch(short_bank(), paper(), bad_options), std::invalid_argument) << why;
  }
  EXPECT_THROW(EnvironmentBatch(std::make_shared<std::vector<Scenario>>(), paper(), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace cambench
