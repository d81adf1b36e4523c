// The DRQN of the reference paper (design §15): an LSTM Q-network over the environment's learning
// features, trained by episodic replay, and its model files (PyTorch state_dict names and layout,
// design §11). The policy `drqn(model=FILE)` acts greedily with a trained model; `cambench train`
// drives DrqnTrainer.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/env/environment.h"
#include "cambench/env/scenario.h"
#include "cambench/policies/registry.h"

namespace cambench {

// Hyperparameters. Defaults are the paper's (Tables 2-3) where it gives them; the rest are stated.
struct DrqnOptions {
  int hidden = 128;
  double learning_rate = 1e-4;
  int batch = 0;  // sequences per learning step; 0: 50 on one scenario, 100 on several (the paper's two)
  int replay_episodes = 1000;
  double tau = 0.1;  // target <- tau online + (1 - tau) target after every learning step
  double gamma = 0.99;
  int unroll = 32;            // transitions per replayed sequence (the paper does not say)
  int burn_in = 0;            // steps replayed before them without a loss, to warm the state up
  bool stored_state = false;  // initial state of a sequence: the one stored while acting, else zero
  bool double_dqn = false;
  double huber_delta = 1.0;
  double max_grad_norm = 10.0;  // 0: no clipping
  double reward_scale = 0.01;   // the network learns reward * scale (Space Navigator's rewards reach 1e4)
  double epsilon_start = 1.0;
  double epsilon_end = 0.05;
  double epsilon_decay = 0.5;  // fraction of the episodes over which epsilon falls linearly
  int train_every = 4;         // environment steps per learning step
  int learning_starts = 2;     // episodes in the replay before learning starts
  // The choices the paper leaves open (docs/drqn.md); each default is the behaviour before they existed.
  // Exploration: uniform over the feasible actions, or factored: "no burn" (any wait) half the time,
  // else a uniform feasible burn, so that not burning is tried as often as burning.
  bool factored_exploration = false;
  // The window's end: a terminal transition (no bootstrap; the reward is complete there), or a time
  // limit (bootstrap from the observation at the end, as for a truncated episode).
  bool bootstrap_at_time_limit = false;
  // The previous action as 5 more inputs (dv R, T, N over 0.1 m/s, wait over 0.1 day, a flag that
  // there was one): the paper's LSTM tracks "past observations and actions".
  bool previous_action_input = false;
  // Replay capacity counted in transitions (the paper's "replay 1000") instead of episodes.
  bool replay_in_transitions = false;
  // The head's initial values. Unset: PyTorch's uniform initialisation, which gives every action a
  // random Q-value that only that action's own samples move; with rewards that are
  // never positive, an action never tried then looks better than one tried and found harmless. Set:
  // head weights 0 and every bias this value, so that an untried action starts at it (pessimism below
  // the returns' range).
  std::optional<double> q_init;
  // The actions the agent may take (sorted indices of the 625, with a no-burn one); empty: all. The
  // network keeps its 625 outputs; acting, exploring and the TD target's max keep to these.
  std::vector<int> actions;
  // R2D2's value rescaling: the network learns h(Q) with h(x) = sign(x)(sqrt(|x| + 1) - 1) + 1e-3 x
  // (drqn/td_learning.h), so that a harmless burn's cost and a collision's fit one regression.
  bool value_rescale = false;
  // The most a TD target may bootstrap from (scaled reward units): the next state's value is
  // min(max_a Q_target, q_max). Every reward of the task is a penalty, so every true Q is at most 0:
  // q_max = 0 keeps the maximum over 625 estimates from lifting the targets above what any return can
  // be. Unset: no bound (the paper's).
  std::optional<double> q_max;
  // A learning step's batch cut into this many slices of sequences whose gradients are computed apart
  // (one thread each where the trainer has them) and added in slice order: results depend on it, in
  // float rounding, and never on the thread count. 1: the whole batch at once (the arithmetic before
  // the option existed).
  int slices = 1;
  // Episodes played at once, on as many environments stepped together (EnvironmentBatch, on the
  // trainer's threads): each step's decisions are made, and its transitions learnt from, in
  // environment order, so results depend on it and never on the thread count. 1: one episode at a
  // time (the paper's schedule, and the arithmetic before the option existed).
  int envs = 1;

  // The drqn policy's parameters besides `model`, in spec syntax (names as in `drqn(...)`).
  static std::vector<PolicyParameter> parameters();
  static DrqnOptions from_config(const PolicyConfig& config);
  bool IsValid(std::string* error) const;
};

// One row of training.csv.
struct DrqnEpisodeRecord {
  int episode = 0;
  std::string scenario_id;
  double episode_return = 0.0;  // the environment's reward (unscaled)
  double mean_loss = 0.0;       // over this episode's learning steps; NaN when there was none
  double epsilon = 0.0;
  int steps = 0;
  long long learning_steps = 0;  // cumulative
  // Diagnostics: the online network's Q of the actions taken and the discounted return that followed,
  // each a mean over the decisions in scaled reward units (Q above the return: overestimation); the
  // burns and their total delta-v.
  double q_taken_mean = 0.0;
  double discounted_return_mean = 0.0;
  int burns = 0;
  double dv_mps = 0.0;
  double wall_s = 0.0;  // since training began
};
std::string drqn_training_header();
std::string drqn_training_line(const DrqnEpisodeRecord& record, bool timings);

class DrqnTrainer {
 public:
  // Episodes cycle through `bank` in a seeded order reshuffled every pass; the observation noise of
  // episode e and every random choice derive from `seed`. Throws std::invalid_argument for invalid
  // options, an empty bank or a scenario the environment cannot run.
  DrqnTrainer(std::vector<Scenario> bank, EnvironmentOptions environment, DrqnOptions options,
              std::uint64_t seed, int episodes);
  ~DrqnTrainer();
  DrqnTrainer(const DrqnTrainer&) = delete;
  DrqnTrainer& operator=(const DrqnTrainer&) = delete;

  // Plays the next DrqnOptions::envs episodes (fewer where the training's episodes end sooner; at
  // least one) at once, epsilon-greedy, learning as they go; their records in episode order.
  std::vector<DrqnEpisodeRecord> run_episodes();
  int episodes_done() const;
  const DrqnOptions& options() const;  // with batch resolved
  // Threads for the slices of each learning step (DrqnOptions::slices; at most that many are used)
  // and for stepping the environments (DrqnOptions::envs): they change how long training takes,
  // never a bit of what it writes. Default 1.
  void set_threads(int threads);

  // The model file (design §11) of the online network now: weights, hyperparameters, the feature
  // definition (every environment key) and `provenance` (a JSON object text) under "training".
  std::string model_json(std::string_view provenance_json) const;
  // The greedy policy of the online network now (a copy of its weights): what the model file would
  // run as drqn(model=...), for evaluation during training.
  std::unique_ptr<Policy> greedy_policy() const;

  struct Impl;  // the networks, optimiser and replay (drqn_trainer.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

// A trained network loaded from its file, acting on feature vectors with its recurrent state.
class DrqnModel {
 public:
  // Throws std::runtime_error naming the file and the field that is missing or malformed.
  static DrqnModel load(const std::string& path);
  static DrqnModel parse(std::string_view json_text, const std::string& path);
  ~DrqnModel();
  DrqnModel(DrqnModel&&) noexcept;
  DrqnModel& operator=(DrqnModel&&) noexcept;

  int input_size() const;
  int hidden_size() const;
  int action_count() const;
  // The environment keys the model was trained with (its feature definition).
  const std::vector<std::pair<std::string, std::string>>& environment() const;
  // Empty when `options` produce the features this model was trained on, else what differs.
  std::string feature_mismatch(const EnvironmentOptions& options) const;
  // Whether the network takes the previous action after the environment's features
  // (DrqnOptions::previous_action_input; its input size is then feature_count + 5).
  bool previous_action_input() const;
  // The actions it may take (DrqnOptions::actions; empty: all 625).
  const std::vector<int>& actions() const;
  const std::string& file_hash() const;  // FNV-1a 64 of the file's bytes, hex

  void reset_state();
  // Advances the state by one feature vector and returns the Q-values of every action.
  const std::vector<float>& step(const std::vector<double>& features);
  int greedy_action() const;  // of the last step, among actions() (lowest index among ties)

 private:
  struct Impl;
  explicit DrqnModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

PolicyInfo drqn_policy_info();
// The policy drqn(model=...) of a loaded model; `label` names it in errors.
std::unique_ptr<Policy> drqn_greedy_policy(DrqnModel model, std::string label);

}  // namespace cambench
