// DrqnTrainer (design §15): epsilon-greedy episodes on a batch of environments, episodic replay, TD
// learning with a soft-updated target network; and the rows of training.csv.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cambench/base/format.h"
#include "cambench/base/random.h"
#include "cambench/drqn/drqn.h"
#include "cambench/drqn/episode_replay.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/drqn/model_file.h"
#include "cambench/drqn/td_learning.h"
#include "cambench/env/discrete_actions.h"
#include "cambench/env/seed_purposes.h"
#include "cambench/policies/environment_batch.h"
#include "cambench/policies/episode.h"
#include "inputs.h"

namespace cambench {

namespace {

using Json = nlohmann::json;
using drqn::LstmQParameters;
using drqn::LstmState;
using drqn::MatrixX;

// PyTorch's initialisation, then DrqnOptions::q_init's head when it is set.
LstmQParameters<float> initial_parameters(int inputs, const DrqnOptions& o, std::uint64_t seed) {
  LstmQParameters<float> p = LstmQParameters<float>::initial(inputs, o.hidden, kDiscreteActionCount, seed);
  if (o.q_init) {
    p.head_weight.setZero();
    p.head_bias.setConstant(static_cast<float>(*o.q_init));
  }
  return p;
}

}  // namespace

std::string drqn_training_header() {
  return "episode,scenario_id,return,mean_loss,epsilon,steps,learning_steps,q_taken,discounted_return,burns,"
         "dv_mps,wall_s";
}

std::string drqn_training_line(const DrqnEpisodeRecord& r, bool timings) {
  std::string line =
      std::to_string(r.episode) + "," + csv_field(r.scenario_id) + "," + format_double(r.episode_return) +
      "," + (std::isnan(r.mean_loss) ? std::string() : format_double(r.mean_loss)) + "," +
      format_double(r.epsilon) + "," + std::to_string(r.steps) + "," + std::to_string(r.learning_steps) +
      "," + format_double(r.q_taken_mean) + "," + format_double(r.discounted_return_mean) + "," +
      std::to_string(r.burns) + "," + format_double(r.dv_mps) + ",";
  if (timings) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3f", r.wall_s);
    line += buffer;
  }
  return line;
}

struct DrqnTrainer::Impl {
  std::shared_ptr<const std::vector<Scenario>> bank;
  EnvironmentOptions environment;
  DrqnOptions options;
  std::uint64_t seed;
  int episodes;
  int feature_count = 0;  // the environment's
  int input_size = 0;     // the network's: the features and, with previous_action_input, 5 more
  LstmQParameters<float> online;
  LstmQParameters<float> target;
  LstmQParameters<float> grads;
  drqn::Adam<float> adam;
  drqn::TdOptions td;  // the TD loss's options, made once from `options`
  drqn::SlicedTdWorkspace<float> workspace;
  int threads = 1;  // for the learning step's slices and the environments; changes no result
  std::unique_ptr<EnvironmentBatch> batch;  // DrqnOptions::envs of them, made on first use
  drqn::EpisodeReplay replay;
  Random replay_random;
  std::vector<std::size_t> order;
  int done = 0;
  long long total_steps = 0;
  long long learning_steps = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  Impl(std::vector<Scenario> b, EnvironmentOptions env, const DrqnOptions& o, std::uint64_t s, int n,
       int features, int inputs)
      : bank(std::make_shared<const std::vector<Scenario>>(std::move(b))),
        environment(std::move(env)),
        options(o),
        seed(s),
        episodes(n),
        feature_count(features),
        input_size(inputs),
        online(initial_parameters(inputs, o, derive_seed(s, 0, seed_purpose::kDrqnInit))),
        target(online),
        grads(LstmQParameters<float>::zeros(inputs, o.hidden, kDiscreteActionCount)),
        adam(online, {o.learning_rate, 0.9, 0.999, 1e-8}),
        td{.gamma = o.gamma,
           .huber_delta = o.huber_delta,
           .double_dqn = o.double_dqn,
           .actions = o.actions,
           .value_rescale = o.value_rescale,
           .q_max = o.q_max.value_or(std::numeric_limits<double>::infinity())},
        replay(o.replay_episodes, o.replay_in_transitions),
        replay_random(derive_seed(s, 0, seed_purpose::kDrqnReplay)) {
    if (std::string why; !td.IsValid(&why)) throw std::invalid_argument("drqn training: " + why);
  }

  double epsilon(int episode) const {
    const double span = std::max(1.0, options.epsilon_decay * episodes);
    const double x = std::min(1.0, episode / span);
    return options.epsilon_start * (1.0 - x) + options.epsilon_end * x;  // exactly eps_end after the decay
  }

  // The bank index of episode `episode`'s scenario.
  std::size_t scenario_of(int episode) {
    const std::size_t n = bank->size();
    const auto pass = static_cast<std::size_t>(episode) / n;
    if (static_cast<std::size_t>(episode) % n == 0) {
      // A seeded Fisher-Yates shuffle at the start of every pass through the bank.
      order.resize(n);
      for (std::size_t k = 0; k < n; ++k) order[k] = k;
      Random r(derive_seed(seed, pass, seed_purpose::kDrqnOrder));
      for (std::size_t k = n; k > 1; --k) std::swap(order[k - 1], order[r.next_u64() % k]);
    }
    return order[static_cast<std::size_t>(episode) % n];
  }

  EnvironmentBatch& environments() {
    const int batch_threads = std::min(threads, options.envs);
    if (!batch || batch->options().threads != batch_threads) {
      EnvironmentBatchOptions o;
      o.size = options.envs;
      o.threads = batch_threads;
      o.autoreset = EnvironmentBatchOptions::Autoreset::kOff;
      batch = std::make_unique<EnvironmentBatch>(bank, environment, o);
    }
    return *batch;
  }

  double learn() {
    const drqn::SequenceBatch<float> b = replay.sample(options.batch, options.unroll, options.burn_in,
                                                       options.stored_state, options.hidden, replay_random);
    grads.set_zero();
    const drqn::TdResult r =
        drqn::td_loss_and_gradient_sliced(online, target, b, td, options.slices, threads, &grads, &workspace);
    drqn::clip_gradient_norm(options.max_grad_norm, &grads);
    adam.step(grads, &online);
    drqn::soft_update(online, options.tau, &target);
    ++learning_steps;
    return r.loss;
  }
};

DrqnTrainer::DrqnTrainer(std::vector<Scenario> bank, EnvironmentOptions environment, DrqnOptions options,
                         std::uint64_t seed, int episodes) {
  if (bank.empty()) throw std::invalid_argument("drqn training: the bank has no scenarios");
  if (episodes < 1) throw std::invalid_argument("drqn training: episodes must be at least 1");
  if (options.batch == 0) options.batch = bank.size() == 1 ? 50 : 100;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("drqn: " + error);
  Environment probe(environment);
  probe.reset(bank.front(), 0);
  const int features = probe.feature_count();
  const int inputs = features + (options.previous_action_input ? drqn::kPreviousActionInputs : 0);
  impl_ = std::make_unique<Impl>(std::move(bank), std::move(environment), options, seed, episodes, features,
                                 inputs);
}

DrqnTrainer::~DrqnTrainer() = default;

int DrqnTrainer::episodes_done() const { return impl_->done; }
const DrqnOptions& DrqnTrainer::options() const { return impl_->options; }

void DrqnTrainer::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("drqn training: threads must be at least 1");
  impl_->threads = threads;
}

namespace {

// The trainer's behaviour policy: epsilon-greedy on the online network (only burns that fit in the
// fuel left), recording what it saw and did for the replay and learning after every step.
class Learner final : public Policy {
 public:
  Learner(DrqnTrainer::Impl& trainer, double epsilon, DrqnEpisodeRecord* record)
      : m_(trainer), epsilon_(epsilon), record_(record) {}

  ObservationNeeds needs() const override {
    ObservationNeeds n;
    n.features = true;
    return n;
  }

  void reset(const EpisodeInfo& info) override {
    if (info.feature_count != m_.feature_count) {
      throw std::invalid_argument("drqn training: scenario '" + info.scenario_id + "' gives " +
                                  std::to_string(info.feature_count) + " features, the first gave " +
                                  std::to_string(m_.feature_count));
    }
    explore_ = Random(info.seed);
    state_ = LstmState<float>::zeros(m_.options.hidden, 1);
    x_.resize(m_.input_size, 1);
  }

  Action act(const Observation& observation) override {
    store_input(observation.features);
    if (m_.options.stored_state) {
      h_before_.insert(h_before_.end(), state_.h.data(), state_.h.data() + m_.options.hidden);
      c_before_.insert(c_before_.end(), state_.c.data(), state_.c.data() + m_.options.hidden);
    }
    drqn::lstm_step(m_.online, x_, &state_);
    const MatrixX<float> q = drqn::head_forward<float>(m_.online, state_.h);
    const double fuel = observation.fuel_left_mps;
    const std::vector<int>& allowed = m_.options.actions;
    int action = feasible_argmax(q.data(), fuel, allowed);
    if (explore_.uniform() < epsilon_) {
      action = m_.options.factored_exploration ? feasible_random_factored(explore_, fuel, allowed)
                                               : feasible_random(explore_, fuel, allowed);
    }
    // In the discounted return's units: with value rescaling the network's output is h(Q).
    q_taken_sum_ += m_.options.value_rescale ? drqn::value_unrescale(q(action, 0)) : q(action, 0);
    stored_.actions.push_back(action);
    Action a = discrete_action(action);  // not const: returned, so moved
    const double dv = a.dv_mps.norm();
    record_->burns += dv > 0.0;
    record_->dv_mps += dv;
    return a;
  }

  // After each step: its reward, and a learning step every train_every environment steps; after the
  // last, with time-limit bootstrapping, the observation at the end (`observation`: the one the step
  // led to, with its features).
  void learn_from(const StepResult& result, const Observation& observation) {
    stored_.rewards.push_back(static_cast<float>(result.reward * m_.options.reward_scale));
    record_->episode_return += result.reward;
    ++record_->steps;
    ++m_.total_steps;
    if (m_.total_steps % m_.options.train_every == 0 && m_.replay.episodes() >= m_.options.learning_starts) {
      loss_sum_ += m_.learn();
      ++losses_;
    }
    if (result.done && m_.options.bootstrap_at_time_limit) {
      store_input(observation.features);
      stored_.truncated = true;
    }
  }

  // The episode for the replay: each decision's input, then the one at the end (zeros for a terminal
  // end, where nothing bootstraps); the record's diagnostics.
  drqn::StoredEpisode finish() {
    const int steps = record_->steps;
    if (!stored_.truncated)
      observations_.insert(observations_.end(), static_cast<std::size_t>(m_.input_size), 0.0F);
    stored_.observations = Eigen::Map<MatrixX<float>>(observations_.data(), m_.input_size, steps + 1);
    if (m_.options.stored_state) {
      stored_.h_before = Eigen::Map<MatrixX<float>>(h_before_.data(), m_.options.hidden, steps);
      stored_.c_before = Eigen::Map<MatrixX<float>>(c_before_.data(), m_.options.hidden, steps);
    }
    record_->mean_loss = losses_ > 0 ? loss_sum_ / losses_ : std::numeric_limits<double>::quiet_NaN();
    record_->q_taken_mean = q_taken_sum_ / std::max(1, steps);
    // Each decision's discounted return from then on, in the network's (scaled) reward units.
    double g = 0.0, g_sum = 0.0;
    for (int t = steps - 1; t >= 0; --t) {
      g = stored_.rewards[static_cast<std::size_t>(t)] + m_.options.gamma * g;
      g_sum += g;
    }
    record_->discounted_return_mean = g_sum / std::max(1, steps);
    return std::move(stored_);
  }

 private:
  // The network's input for these features (and the previous action), kept for the replay.
  void store_input(const std::vector<double>& features) {
    input_ = features;
    if (m_.options.previous_action_input)
      drqn::append_previous_action(stored_.actions.empty() ? -1 : stored_.actions.back(), &input_);
    for (int k = 0; k < m_.input_size; ++k)
      x_(k, 0) = static_cast<float>(input_[static_cast<std::size_t>(k)]);
    observations_.insert(observations_.end(), x_.data(), x_.data() + m_.input_size);
  }

  DrqnTrainer::Impl& m_;
  double epsilon_;
  DrqnEpisodeRecord* record_;
  Random explore_{0};
  LstmState<float> state_;
  MatrixX<float> x_;
  std::vector<double> input_;
  std::vector<float> observations_, h_before_, c_before_;
  drqn::StoredEpisode stored_;
  double loss_sum_ = 0.0;
  int losses_ = 0;
  double q_taken_sum_ = 0.0;
};

}  // namespace

std::vector<DrqnEpisodeRecord> DrqnTrainer::run_episodes() {
  Impl& m = *impl_;
  EnvironmentBatch& batch = m.environments();
  const int group = std::clamp(m.episodes - m.done, 1, m.options.envs);
  std::vector<DrqnEpisodeRecord> records(static_cast<std::size_t>(group));
  std::vector<std::unique_ptr<Learner>> learners;
  std::vector<EpisodeStart> starts;
  std::vector<std::uint64_t> policy_seeds;
  for (int k = 0; k < group; ++k) {
    const int e = m.done + k;
    const std::size_t scenario = m.scenario_of(e);
    DrqnEpisodeRecord& record = records[static_cast<std::size_t>(k)];
    record.episode = e;
    record.scenario_id = (*m.bank)[scenario].id;
    record.epsilon = m.epsilon(e);
    learners.push_back(std::make_unique<Learner>(m, record.epsilon, &record));
    const auto index = static_cast<std::uint64_t>(e);
    starts.push_back({scenario, derive_seed(m.seed, index, seed_purpose::kDrqnNoise)});
    policy_seeds.push_back(derive_seed(m.seed, index, seed_purpose::kDrqnExplore));
  }
  batch.start(starts);
  for (int k = 0; k < group; ++k)
    learners[static_cast<std::size_t>(k)]->reset(
        episode_info(batch.environment(k), policy_seeds[static_cast<std::size_t>(k)]));
  // Each step: the decisions in environment order, the environments stepped together, then each
  // transition learnt from in environment order; an episode goes to the replay as soon as it ends.
  std::vector<char> playing(static_cast<std::size_t>(group), 1);
  std::vector<Action> actions(static_cast<std::size_t>(batch.size()));  // unused ones stay waits of a step
  int left = group;
  while (left > 0) {
    for (int k = 0; k < group; ++k) {
      if (playing[static_cast<std::size_t>(k)])
        actions[static_cast<std::size_t>(k)] =
            learners[static_cast<std::size_t>(k)]->act(batch.observation(k));
    }
    batch.step(actions);
    for (int k = 0; k < group; ++k) {
      if (!playing[static_cast<std::size_t>(k)]) continue;
      Learner& learner = *learners[static_cast<std::size_t>(k)];
      learner.learn_from(batch.last_step(k), batch.observation(k));
      if (!batch.ended()[static_cast<std::size_t>(k)]) continue;
      m.replay.add(learner.finish());
      ++m.done;
      DrqnEpisodeRecord& record = records[static_cast<std::size_t>(k)];
      record.learning_steps = m.learning_steps;
      record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - m.start).count();
      playing[static_cast<std::size_t>(k)] = 0;
      --left;
    }
  }
  return records;
}

std::string DrqnTrainer::model_json(std::string_view provenance_json) const {
  const Impl& m = *impl_;
  Json training = provenance_json.empty() ? Json::object() : Json::parse(provenance_json);
  training["seed"] = m.seed;
  training["episodes"] = m.done;
  training["environment_steps"] = m.total_steps;
  training["learning_steps"] = m.learning_steps;
  return drqn::model_file_text(m.online, m.environment, m.options, training.dump());
}

std::unique_ptr<Policy> DrqnTrainer::greedy_policy() const {
  return drqn_greedy_policy(DrqnModel::parse(model_json(""), "(training)"), "(the network in training)");
}

}  // namespace cambench
