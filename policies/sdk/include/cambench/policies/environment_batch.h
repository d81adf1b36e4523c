// n environments over one bank, stepped together by one call on a pool of threads, with arrays in
// and out (EnvPool's pattern): what trainers and Python's VectorEnv step. Each environment's
// observation carries the learning features (and the predictions they are made from), as a
// features-only policy sees them in play_episode.
//
// Determinism: an environment's episodes depend only on its own inputs (its stream of scenarios and
// noise seeds, derived from the reset seed and its index, or the starts it is given, and its
// actions), never on which thread stepped it, so every array is the same bytes for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cambench/env/environment.h"
#include "cambench/env/scenario.h"

namespace cambench {

struct EnvironmentBatchOptions {
  // What an environment whose episode has ended does at the next step().
  enum class Autoreset {
    // Starts a new episode at the next step, whose action it ignores (reward 0, not ended):
    // Gymnasium's vector environments.
    kNextStep,
    // Starts a new episode within the step that ended the last one; the features it ended with are
    // kept apart (terminal_features): Stable-Baselines3's VecEnv.
    kSameStep,
    // Stays ended, its actions ignored, until start() or reset(): trainers that choose each episode.
    kOff,
  };

  int size = 8;     // environments, 1..4096
  int threads = 1;  // threads stepping them, 1..256 (the calling thread is one): changes no result
  Autoreset autoreset = Autoreset::kNextStep;

  bool IsValid(std::string* error) const;
};

// The episode an environment is to play: a scenario of the bank and the seed of its observation noise.
struct EpisodeStart {
  std::size_t scenario = 0;
  std::uint64_t noise_seed = 0;
};

class EnvironmentBatch {
 public:
  // Throws std::invalid_argument for an empty bank or options that are not valid.
  EnvironmentBatch(std::shared_ptr<const std::vector<Scenario>> bank, const EnvironmentOptions& environment,
                   const EnvironmentBatchOptions& options = {});
  ~EnvironmentBatch();
  EnvironmentBatch(const EnvironmentBatch&) = delete;
  EnvironmentBatch& operator=(const EnvironmentBatch&) = delete;

  int size() const;
  int feature_count() const;
  const EnvironmentBatchOptions& options() const;
  const std::vector<Scenario>& bank() const;

  // Every environment starts an episode drawn from a stream of its own, seeded by `seed` and its
  // index: the scenario uniformly from the bank, then the noise seed. Later automatic starts draw
  // from the same streams.
  void reset(std::uint64_t seed);
  // The same with a seed for each environment (size() of them): environment k's stream is the one
  // reset(seeds[k]) gives it, so reset(s) is reset({s, s, ...}).
  void reset(std::span<const std::uint64_t> seeds);
  // The streams reset(seeds) would give, without starting anything: for a caller that then start()s
  // chosen episodes and wants later automatic starts drawn from these streams.
  void seed(std::span<const std::uint64_t> seeds);
  // Environment k starts starts[k], for k below starts.size() (1..size()); the others are left as they
  // are. An index outside the bank is std::out_of_range, with nothing started.
  void start(std::span<const EpisodeStart> starts);
  // Steps environment k by actions[k] (size() of them), or starts it anew as the autoreset says (one
  // that has never started is left alone).
  // Every action is checked before any environment moves (std::invalid_argument naming the index);
  // a propagation failure is rethrown once every environment has stepped, and then the batch must
  // be reset. Throws std::logic_error before the first reset or start.
  void step(std::span<const Action> actions);

  // What the last reset, start or step left, environment by environment:
  // the current observation's features, size() x feature_count(), row-major;
  std::span<const double> features() const;
  // the step's reward (0 where no step was made);
  std::span<const double> rewards() const;
  // 1 where the episode ended in this call (its outcome: outcome(k));
  std::span<const std::uint8_t> ended() const;
  // 1 where a new episode began in this call (every one after reset or start; the autoreset ones
  // after a step);
  std::span<const std::uint8_t> started() const;
  // with kSameStep, the features the episode ended with where ended() (the rest zeros).
  std::span<const double> terminal_features() const;

  const Environment& environment(int k) const;
  // The current observation with its predictions and features.
  const Observation& observation(int k) const;
  // The last step's result (a default one where no step was made in the last call).
  const StepResult& last_step(int k) const;
  // The outcome of environment k's last ended episode; std::logic_error before one has ended.
  const EpisodeOutcome& outcome(int k) const;
  std::size_t scenario_index(int k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cambench
