// GCC 12 warns "may be used uninitialized" inside Eigen's AVX-512 packet code (Eigen/src/Core/arch/
// AVX512/PacketMath.h) instantiated by these float products; the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/policies/drqn.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cambench/core/files.h"
#include "cambench/core/format.h"
#include "cambench/core/random.h"
#include "drqn/episode_replay.h"
#include "drqn/lstm_q_network.h"
#include "drqn/model_file.h"
#include "drqn/td_learning.h"

namespace cambench {

namespace {

using Json = nlohmann::json;
using drqn::LstmQParameters;
using drqn::LstmState;
using drqn::MatrixX;

constexpr const char* kModelSchema = "cambench.drqn/1";
constexpr std::uint64_t kInitPurpose = 0x696e6974;     // "init"
constexpr std::uint64_t kNoisePurpose = 0x6e6f697365;  // "noise"
constexpr std::uint64_t kExplorePurpose = 0x6578706c;  // "expl"
constexpr std::uint64_t kReplayPurpose = 0x7265706c;   // "repl"
constexpr std::uint64_t kOrderPurpose = 0x6f72646572;  // "order"
// The environment keys that decide what the features are; the others (noise, presets) may differ
// between training and evaluation.
constexpr std::array<const char*, 2> kFeatureKeys{"obs", "feature_slots"};

// First index of the largest value: ties (an untrained network's) resolve the same everywhere.
int argmax(const float* q, int n) {
  int best = 0;
  for (int a = 1; a < n; ++a) {
    if (q[a] > q[best]) best = a;
  }
  return best;
}

// |dv| of each discrete action, for keeping to the fuel left.
const std::array<double, kDiscreteActionCount>& action_dv_mps() {
  static const std::array<double, kDiscreteActionCount> table = [] {
    std::array<double, kDiscreteActionCount> t{};
    for (int a = 0; a < kDiscreteActionCount; ++a)
      t[static_cast<std::size_t>(a)] = discrete_action(a).dv_mps.norm();
    return t;
  }();
  return table;
}

// The best action whose burn fits in the fuel left (action 0, no burn, always does): the
// environment would refuse the others.
int feasible_argmax(const float* q, double fuel_left_mps) {
  const auto& dv = action_dv_mps();
  int best = 0;
  for (int a = 1; a < kDiscreteActionCount; ++a) {
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps && q[a] > q[best]) best = a;
  }
  return best;
}

// A uniformly random action among those that fit in the fuel left.
int feasible_random(Random& random, double fuel_left_mps) {
  const auto& dv = action_dv_mps();
  for (;;) {
    const int a = static_cast<int>(random.next_u64() % kDiscreteActionCount);
    if (dv[static_cast<std::size_t>(a)] <= fuel_left_mps) return a;
  }
}

std::string float_text(float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(v));  // 9 digits round-trip a float
  return buffer;
}

// PyTorch layout: a 2-D array as a list of rows, a 1-D one as a flat list.
std::string state_dict_text(LstmQParameters<float> p) {  // by value: views() needs a mutable one
  std::string out = "{";
  bool first_array = true;
  for (const auto& v : p.views()) {
    out += first_array ? "\n    \"" : ",\n    \"";
    first_array = false;
    out += v.name;
    out += "\": ";
    Eigen::Map<const MatrixX<float>> m(v.data, v.rows, v.cols);
    const bool matrix = v.matrix;
    out += "[";
    for (Eigen::Index r = 0; r < v.rows; ++r) {
      if (r > 0) out += matrix ? ",\n      " : ",";
      if (matrix) {
        out += "[";
        for (Eigen::Index c = 0; c < v.cols; ++c) {
          if (c > 0) out += ",";
          out += float_text(m(r, c));
        }
        out += "]";
      } else {
        out += float_text(m(r, 0));
      }
    }
    out += "]";
  }
  out += "\n  }";
  return out;
}

// "[rows x cols]" or "[rows]" (appended piecewise: GCC 12 warns falsely on "[" + std::string).
std::string shape_text(Eigen::Index rows, Eigen::Index cols, bool matrix) {
  std::string s(1, '[');
  s += std::to_string(rows);
  if (matrix) {
    s += " x ";
    s += std::to_string(cols);
  }
  s += ']';
  return s;
}

std::vector<PolicyParameter> drqn_parameters() {
  using T = PolicyParameter::Type;
  return {
      {"hidden", T::kInteger, "128", "LSTM hidden size"},
      {"lr", T::kNumber, "1e-4", "Adam learning rate"},
      {"batch", T::kInteger, "0", "sequences per learning step (0: 50 on one scenario, 100 on several)"},
      {"replay", T::kInteger, "1000", "replay capacity in episodes"},
      {"tau", T::kNumber, "0.1", "soft target update rate"},
      {"gamma", T::kNumber, "0.99", "discount factor"},
      {"unroll", T::kInteger, "32", "transitions per replayed sequence"},
      {"burn_in", T::kInteger, "0", "steps replayed before a sequence without a loss"},
      {"initial_state", T::kString, "zero", "a sequence's initial recurrent state: zero|stored"},
      {"double_dqn", T::kInteger, "0", "1: double DQN targets"},
      {"huber", T::kNumber, "1", "Huber loss delta (on scaled rewards)"},
      {"max_grad_norm", T::kNumber, "10", "gradient norm clip (0: none)"},
      {"reward_scale", T::kNumber, "0.01", "the network learns reward x scale"},
      {"eps_start", T::kNumber, "1", "epsilon at the first episode"},
      {"eps_end", T::kNumber, "0.05", "epsilon after the decay"},
      {"eps_decay", T::kNumber, "0.5", "fraction of the episodes over which epsilon falls linearly"},
      {"train_every", T::kInteger, "4", "environment steps per learning step"},
      {"learning_starts", T::kInteger, "2", "episodes in the replay before learning"},
  };
}

Json options_json(const DrqnOptions& o) {
  return {{"hidden", o.hidden},
          {"lr", o.learning_rate},
          {"batch", o.batch},
          {"replay", o.replay_episodes},
          {"tau", o.tau},
          {"gamma", o.gamma},
          {"unroll", o.unroll},
          {"burn_in", o.burn_in},
          {"initial_state", o.stored_state ? "stored" : "zero"},
          {"double_dqn", o.double_dqn ? 1 : 0},
          {"huber", o.huber_delta},
          {"max_grad_norm", o.max_grad_norm},
          {"reward_scale", o.reward_scale},
          {"eps_start", o.epsilon_start},
          {"eps_end", o.epsilon_end},
          {"eps_decay", o.epsilon_decay},
          {"train_every", o.train_every},
          {"learning_starts", o.learning_starts},
          {"optimizer", "adam(beta1=0.9,beta2=0.999,eps=1e-8)"},
          {"loss", "huber"}};
}

}  // namespace

std::string drqn::model_file_text(const LstmQParameters<float>& p, const EnvironmentOptions& environment,
                                  const DrqnOptions& options, std::string_view training_json) {
  Json j;
  j["schema"] = kModelSchema;
  j["state_dict"] = "@STATE_DICT@";
  j["architecture"] = {{"input_size", p.input_size()},
                       {"hidden_size", p.hidden_size()},
                       {"action_count", p.action_count()},
                       {"layers",
                        "torch.nn.LSTM(input_size, hidden_size) + torch.nn.Linear(hidden_size, "
                        "action_count) on the LSTM's output; gate order i, f, g, o"}};
  j["actions"] = {
      {"values", kDiscreteActionValues},
      {"index", "((iR * 5 + iT) * 5 + iN) * 5 + iWait"},
      {"units", "dv m/s in the environment's dv frame; wait days (0: one base step, < 0: coast)"}};
  Json env = Json::object();
  for (const auto& [key, value] : environment.key_values()) env[key] = value;
  j["features"] = {{"count", p.input_size()}, {"environment", std::move(env)}};
  j["hyperparameters"] = options_json(options);
  j["training"] = training_json.empty() ? Json::object() : Json::parse(training_json);
  j["evaluation"] = "greedy: epsilon 0, the first best action among ties";
  std::string text = j.dump(2);
  const std::string placeholder = "\"@STATE_DICT@\"";
  text.replace(text.find(placeholder), placeholder.size(), state_dict_text(p));
  return text + "\n";
}

// ---------------------------------------------------------------------------------------------------
// Options

std::vector<PolicyParameter> DrqnOptions::parameters() { return drqn_parameters(); }

DrqnOptions DrqnOptions::from_config(const PolicyConfig& c) {
  DrqnOptions o;
  o.hidden = static_cast<int>(c.integer("hidden"));
  o.learning_rate = c.number("lr");
  o.batch = static_cast<int>(c.integer("batch"));
  o.replay_episodes = static_cast<int>(c.integer("replay"));
  o.tau = c.number("tau");
  o.gamma = c.number("gamma");
  o.unroll = static_cast<int>(c.integer("unroll"));
  o.burn_in = static_cast<int>(c.integer("burn_in"));
  const std::string& initial = c.string("initial_state");
  if (initial != "zero" && initial != "stored")
    throw std::invalid_argument("drqn: parameter 'initial_state' must be zero or stored, got '" + initial +
                                "'");
  o.stored_state = initial == "stored";
  const long long double_dqn = c.integer("double_dqn");
  if (double_dqn != 0 && double_dqn != 1)
    throw std::invalid_argument("drqn: parameter 'double_dqn' must be 0 or 1");
  o.double_dqn = double_dqn == 1;
  o.huber_delta = c.number("huber");
  o.max_grad_norm = c.number("max_grad_norm");
  o.reward_scale = c.number("reward_scale");
  o.epsilon_start = c.number("eps_start");
  o.epsilon_end = c.number("eps_end");
  o.epsilon_decay = c.number("eps_decay");
  o.train_every = static_cast<int>(c.integer("train_every"));
  o.learning_starts = static_cast<int>(c.integer("learning_starts"));
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("drqn: " + error);
  return o;
}

bool DrqnOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (hidden < 1 || hidden > 4096) return fail("hidden must be in 1..4096");
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) return fail("lr must be positive");
  if (batch < 0 || batch > 100000) return fail("batch must be in 0..100000 (0: the paper's choice)");
  if (replay_episodes < 1) return fail("replay must be at least 1");
  if (!(tau > 0.0 && tau <= 1.0)) return fail("tau must be in (0, 1]");
  if (!(gamma >= 0.0 && gamma <= 1.0)) return fail("gamma must be in [0, 1]");
  if (unroll < 1 || unroll > 100000) return fail("unroll must be in 1..100000");
  if (burn_in < 0 || burn_in > 100000) return fail("burn_in must be in 0..100000");
  if (!(huber_delta > 0.0) || !std::isfinite(huber_delta)) return fail("huber must be positive");
  if (!(max_grad_norm >= 0.0) || !std::isfinite(max_grad_norm)) return fail("max_grad_norm must be >= 0");
  if (!(reward_scale > 0.0) || !std::isfinite(reward_scale)) return fail("reward_scale must be positive");
  for (double e : {epsilon_start, epsilon_end}) {
    if (!(e >= 0.0 && e <= 1.0)) return fail("eps_start and eps_end must be in [0, 1]");
  }
  if (!(epsilon_decay > 0.0 && epsilon_decay <= 1.0)) return fail("eps_decay must be in (0, 1]");
  if (train_every < 1) return fail("train_every must be at least 1");
  if (learning_starts < 1) return fail("learning_starts must be at least 1");
  return true;
}

// ---------------------------------------------------------------------------------------------------
// training.csv

std::string drqn_training_header() {
  return "episode,scenario_id,return,mean_loss,epsilon,steps,learning_steps,wall_s";
}

std::string drqn_training_line(const DrqnEpisodeRecord& r, bool timings) {
  std::string line =
      std::to_string(r.episode) + "," + csv_field(r.scenario_id) + "," + format_double(r.episode_return) +
      "," + (std::isnan(r.mean_loss) ? std::string() : format_double(r.mean_loss)) + "," +
      format_double(r.epsilon) + "," + std::to_string(r.steps) + "," + std::to_string(r.learning_steps) + ",";
  if (timings) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3f", r.wall_s);
    line += buffer;
  }
  return line;
}

// ---------------------------------------------------------------------------------------------------
// Trainer

struct DrqnTrainer::Impl {
  std::vector<Scenario> bank;
  Environment environment;
  DrqnOptions options;
  std::uint64_t seed;
  int episodes;
  int input_size = 0;
  LstmQParameters<float> online;
  LstmQParameters<float> target;
  LstmQParameters<float> grads;
  drqn::Adam<float> adam;
  drqn::TdWorkspace<float> workspace;
  drqn::EpisodeReplay replay;
  Random replay_random;
  std::vector<std::size_t> order;
  int done = 0;
  long long total_steps = 0;
  long long learning_steps = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  Impl(std::vector<Scenario> b, EnvironmentOptions env, DrqnOptions o, std::uint64_t s, int n, int inputs)
      : bank(std::move(b)),
        environment(std::move(env)),
        options(o),
        seed(s),
        episodes(n),
        input_size(inputs),
        online(LstmQParameters<float>::initial(inputs, o.hidden, kDiscreteActionCount,
                                               derive_seed(s, 0, kInitPurpose))),
        target(online),
        grads(LstmQParameters<float>::zeros(inputs, o.hidden, kDiscreteActionCount)),
        adam(online, {o.learning_rate, 0.9, 0.999, 1e-8}),
        replay(o.replay_episodes),
        replay_random(derive_seed(s, 0, kReplayPurpose)) {}

  double epsilon(int episode) const {
    const double span = std::max(1.0, options.epsilon_decay * episodes);
    const double x = std::min(1.0, episode / span);
    return options.epsilon_start * (1.0 - x) + options.epsilon_end * x;  // exactly eps_end after the decay
  }

  const Scenario& scenario_of(int episode) {
    const std::size_t n = bank.size();
    const auto pass = static_cast<std::size_t>(episode) / n;
    if (static_cast<std::size_t>(episode) % n == 0) {
      // A seeded Fisher-Yates shuffle at the start of every pass through the bank.
      order.resize(n);
      for (std::size_t k = 0; k < n; ++k) order[k] = k;
      Random r(derive_seed(seed, pass, kOrderPurpose));
      for (std::size_t k = n; k > 1; --k) std::swap(order[k - 1], order[r.next_u64() % k]);
    }
    return bank[order[static_cast<std::size_t>(episode) % n]];
  }

  double learn() {
    const drqn::SequenceBatch<float> b = replay.sample(options.batch, options.unroll, options.burn_in,
                                                       options.stored_state, options.hidden, replay_random);
    grads.set_zero();
    drqn::TdOptions td;
    td.gamma = options.gamma;
    td.huber_delta = options.huber_delta;
    td.double_dqn = options.double_dqn;
    const drqn::TdResult r = drqn::td_loss_and_gradient(online, target, b, td, &grads, &workspace);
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
  const int inputs = probe.feature_count();
  impl_ = std::make_unique<Impl>(std::move(bank), std::move(environment), options, seed, episodes, inputs);
}

DrqnTrainer::~DrqnTrainer() = default;

int DrqnTrainer::episodes_done() const { return impl_->done; }
const DrqnOptions& DrqnTrainer::options() const { return impl_->options; }

DrqnEpisodeRecord DrqnTrainer::run_episode() {
  Impl& m = *impl_;
  const int e = m.done;
  const Scenario& scenario = m.scenario_of(e);
  Environment& env = m.environment;
  env.reset(scenario, derive_seed(m.seed, static_cast<std::uint64_t>(e), kNoisePurpose));
  if (env.feature_count() != m.input_size) {
    throw std::invalid_argument("drqn training: scenario '" + scenario.id + "' gives " +
                                std::to_string(env.feature_count()) + " features, the first gave " +
                                std::to_string(m.input_size));
  }
  Random explore(derive_seed(m.seed, static_cast<std::uint64_t>(e), kExplorePurpose));
  const double eps = m.epsilon(e);
  LstmState<float> state = LstmState<float>::zeros(m.options.hidden, 1);
  MatrixX<float> x(m.input_size, 1);
  std::vector<float> observations;
  std::vector<float> h_before;
  std::vector<float> c_before;
  drqn::StoredEpisode stored;
  DrqnEpisodeRecord record;
  record.episode = e;
  record.scenario_id = scenario.id;
  record.epsilon = eps;
  double loss_sum = 0.0;
  int losses = 0;
  while (!env.done()) {
    Observation obs = env.observation();
    obs.predictions = env.predict(obs);
    const std::vector<double> features = env.features(obs);
    for (int k = 0; k < m.input_size; ++k)
      x(k, 0) = static_cast<float>(features[static_cast<std::size_t>(k)]);
    observations.insert(observations.end(), x.data(), x.data() + m.input_size);
    if (m.options.stored_state) {
      h_before.insert(h_before.end(), state.h.data(), state.h.data() + m.options.hidden);
      c_before.insert(c_before.end(), state.c.data(), state.c.data() + m.options.hidden);
    }
    drqn::lstm_step(m.online, x, &state);
    const MatrixX<float> q = drqn::head_forward<float>(m.online, state.h);
    int action = feasible_argmax(q.data(), obs.fuel_left_mps);
    if (explore.uniform() < eps) action = feasible_random(explore, obs.fuel_left_mps);
    const StepResult r = env.step(discrete_action(action));
    stored.actions.push_back(action);
    stored.rewards.push_back(static_cast<float>(r.reward * m.options.reward_scale));
    record.episode_return += r.reward;
    ++record.steps;
    ++m.total_steps;
    if (m.total_steps % m.options.train_every == 0 && m.replay.episodes() >= m.options.learning_starts) {
      loss_sum += m.learn();
      ++losses;
    }
  }
  observations.insert(observations.end(), static_cast<std::size_t>(m.input_size), 0.0F);  // after the end
  stored.observations = Eigen::Map<MatrixX<float>>(observations.data(), m.input_size, record.steps + 1);
  if (m.options.stored_state) {
    stored.h_before = Eigen::Map<MatrixX<float>>(h_before.data(), m.options.hidden, record.steps);
    stored.c_before = Eigen::Map<MatrixX<float>>(c_before.data(), m.options.hidden, record.steps);
  }
  m.replay.add(std::move(stored));
  ++m.done;
  record.mean_loss = losses > 0 ? loss_sum / losses : std::numeric_limits<double>::quiet_NaN();
  record.learning_steps = m.learning_steps;
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - m.start).count();
  return record;
}

std::string DrqnTrainer::model_json(std::string_view provenance_json) const {
  const Impl& m = *impl_;
  Json training = provenance_json.empty() ? Json::object() : Json::parse(provenance_json);
  training["seed"] = m.seed;
  training["episodes"] = m.done;
  training["environment_steps"] = m.total_steps;
  training["learning_steps"] = m.learning_steps;
  return drqn::model_file_text(m.online, m.environment.options(), m.options, training.dump());
}

// ---------------------------------------------------------------------------------------------------
// Model

namespace {

// A model file's contents, shared by every DrqnModel loaded from it (a benchmark builds one policy per
// episode).
struct LoadedModel {
  LstmQParameters<float> parameters;
  std::vector<std::pair<std::string, std::string>> environment;
  std::string hash;
};

}  // namespace

// A model's weights (shared) and its own recurrent state and buffers.
struct DrqnModel::Impl {
  explicit Impl(std::shared_ptr<const LoadedModel> m)
      : loaded(std::move(m)),
        state(LstmState<float>::zeros(loaded->parameters.hidden_size(), 1)),
        input(MatrixX<float>::Zero(loaded->parameters.input_size(), 1)),
        q(static_cast<std::size_t>(loaded->parameters.action_count()), 0.0F) {}
  std::shared_ptr<const LoadedModel> loaded;
  LstmState<float> state;
  MatrixX<float> input;
  std::vector<float> q;
};

DrqnModel::DrqnModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DrqnModel::~DrqnModel() = default;
DrqnModel::DrqnModel(DrqnModel&&) noexcept = default;
DrqnModel& DrqnModel::operator=(DrqnModel&&) noexcept = default;

namespace {

// "FILE: field 'WHERE' WHAT", the loader's one error form.
[[noreturn]] void field_error(const std::string& path, std::string_view where, std::string_view what) {
  std::string m = path;
  m += ": field '";
  m += where;
  m += "' ";
  m += what;
  throw std::runtime_error(m);
}

std::shared_ptr<LoadedModel> parse_model_file(std::string_view text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
  const auto field = [&](const Json& parent, const char* name, const std::string& where) -> const Json& {
    if (!parent.is_object() || !parent.contains(name))
      throw std::runtime_error(path + ": field '" + where + name + "' is missing");
    return parent.at(name);
  };
  const auto integer = [&](const Json& parent, const char* name, const std::string& where) {
    const Json& v = field(parent, name, where);
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1000000)
      throw std::runtime_error(path + ": field '" + where + name + "' must be a positive integer");
    return v.get<int>();
  };
  const Json& schema = field(j, "schema", "");
  if (!schema.is_string() || schema.get<std::string>() != kModelSchema)
    throw std::runtime_error(path + ": field 'schema' must be \"" + kModelSchema + "\"");
  const Json& arch = field(j, "architecture", "");
  const int inputs = integer(arch, "input_size", "architecture.");
  const int hidden = integer(arch, "hidden_size", "architecture.");
  const int actions = integer(arch, "action_count", "architecture.");
  if (actions != kDiscreteActionCount)
    throw std::runtime_error(path + ": field 'architecture.action_count' must be " +
                             std::to_string(kDiscreteActionCount));
  auto loaded = std::make_shared<LoadedModel>();
  loaded->parameters = LstmQParameters<float>::zeros(inputs, hidden, actions);
  const Json& dict = field(j, "state_dict", "");
  for (const auto& v : loaded->parameters.views()) {
    const std::string where = std::string("state_dict.") + v.name;
    const Json& a = field(dict, v.name, "state_dict.");
    Eigen::Map<MatrixX<float>> out(v.data, v.rows, v.cols);
    const bool matrix = v.matrix;
    const std::string shape = shape_text(v.rows, v.cols, matrix);
    if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != v.rows)
      field_error(path, where, "must have shape " + shape);
    for (Eigen::Index r = 0; r < v.rows; ++r) {
      const Json& row = a[static_cast<std::size_t>(r)];
      const bool row_ok = !matrix || (row.is_array() && static_cast<Eigen::Index>(row.size()) == v.cols);
      for (Eigen::Index c = 0; c < v.cols; ++c) {
        const Json* x = !row_ok ? nullptr : matrix ? &row[static_cast<std::size_t>(c)] : &row;
        if (!x || !x->is_number() || !std::isfinite(x->get<double>())) {
          std::string what = "row ";
          what += std::to_string(r);
          what += matrix ? ": expected " + std::to_string(v.cols) + " finite numbers"
                         : std::string(": expected a finite number");
          what += " (shape ";
          what += shape;
          what += ')';
          field_error(path, where, what);
        }
        out(r, c) = static_cast<float>(x->get<double>());
      }
    }
  }
  const Json& features = field(j, "features", "");
  if (integer(features, "count", "features.") != inputs)
    throw std::runtime_error(path + ": field 'features.count' differs from architecture.input_size");
  const Json& env = field(features, "environment", "features.");
  if (!env.is_object()) throw std::runtime_error(path + ": field 'features.environment' must be an object");
  for (const auto& [key, value] : env.items()) {
    if (!value.is_string()) field_error(path, "features.environment." + key, "must be a string");
    loaded->environment.emplace_back(key, value.get<std::string>());
  }
  loaded->hash = hex64(fnv1a64(text));
  return loaded;
}

}  // namespace

LstmQParameters<float> drqn::read_model_parameters(const std::string& path) {
  return parse_model_file(read_file(path), path)->parameters;
}

DrqnModel DrqnModel::load(const std::string& path) {
  // Cached by path, size and modification time: parsing a model takes milliseconds.
  namespace fs = std::filesystem;
  static std::mutex mutex;
  static std::map<std::string, std::pair<std::string, std::shared_ptr<const LoadedModel>>> cache;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec);
  const std::string key =
      ec ? std::string() : std::to_string(size) + "@" + std::to_string(mtime.time_since_epoch().count());
  if (!key.empty()) {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(path);
    if (it != cache.end() && it->second.first == key)
      return DrqnModel(std::make_unique<Impl>(it->second.second));
  }
  std::shared_ptr<const LoadedModel> loaded = parse_model_file(read_file(path), path);
  if (!key.empty()) {
    const std::lock_guard<std::mutex> lock(mutex);
    cache.insert_or_assign(path, std::make_pair(key, loaded));
  }
  return DrqnModel(std::make_unique<Impl>(std::move(loaded)));
}

DrqnModel DrqnModel::parse(std::string_view text, const std::string& path) {
  return DrqnModel(std::make_unique<Impl>(parse_model_file(text, path)));
}

int DrqnModel::input_size() const { return impl_->loaded->parameters.input_size(); }
int DrqnModel::hidden_size() const { return impl_->loaded->parameters.hidden_size(); }
int DrqnModel::action_count() const { return impl_->loaded->parameters.action_count(); }
const std::vector<std::pair<std::string, std::string>>& DrqnModel::environment() const {
  return impl_->loaded->environment;
}
const std::string& DrqnModel::file_hash() const { return impl_->loaded->hash; }

std::string DrqnModel::feature_mismatch(const EnvironmentOptions& options) const {
  std::string out;
  const auto now = options.key_values();
  for (const char* key : kFeatureKeys) {
    std::string trained = "(absent)";
    for (const auto& [k, v] : environment()) {
      if (k == key) trained = v;
    }
    for (const auto& [k, v] : now) {
      if (k == key && v != trained) {
        if (!out.empty()) out += ", ";
        out += key;
        out += '=';
        out += v;
        out += " (trained with ";
        out += trained;
        out += ')';
      }
    }
  }
  return out;
}

void DrqnModel::reset_state() { impl_->state = LstmState<float>::zeros(hidden_size(), 1); }

const std::vector<float>& DrqnModel::step(const std::vector<double>& features) {
  Impl& m = *impl_;
  if (static_cast<int>(features.size()) != input_size()) {
    throw std::invalid_argument("drqn model: " + std::to_string(features.size()) +
                                " features given, the model takes " + std::to_string(input_size()));
  }
  for (int k = 0; k < input_size(); ++k)
    m.input(k, 0) = static_cast<float>(features[static_cast<std::size_t>(k)]);
  const LstmQParameters<float>& p = m.loaded->parameters;
  drqn::lstm_step(p, m.input, &m.state);
  Eigen::Map<drqn::VectorX<float>> q(m.q.data(), action_count());
  q.noalias() = p.head_weight * m.state.h.col(0);
  q += p.head_bias;
  return m.q;
}

int DrqnModel::greedy_action() const { return argmax(impl_->q.data(), action_count()); }

// ---------------------------------------------------------------------------------------------------
// Policy

namespace {

class DrqnPolicy final : public Policy {
 public:
  DrqnPolicy(DrqnModel model, std::string path) : model_(std::move(model)), path_(std::move(path)) {}
  ObservationNeeds needs() const override {
    ObservationNeeds n;
    n.features = true;
    return n;
  }
  void reset(const EpisodeInfo& info) override {
    if (info.environment) {
      const std::string mismatch = model_.feature_mismatch(*info.environment);
      if (!mismatch.empty())
        throw std::invalid_argument("drqn: model " + path_ + " was trained on other features: " + mismatch);
    }
    if (info.feature_count != model_.input_size()) {
      throw std::invalid_argument("drqn: model " + path_ + " takes " + std::to_string(model_.input_size()) +
                                  " features, this environment gives " + std::to_string(info.feature_count));
    }
    model_.reset_state();
  }
  Action act(const Observation& observation) override {
    const std::vector<float>& q = model_.step(observation.features);
    return discrete_action(feasible_argmax(q.data(), observation.fuel_left_mps));
  }

 private:
  DrqnModel model_;
  std::string path_;
};

}  // namespace

PolicyInfo drqn_policy_info() {
  std::vector<PolicyParameter> parameters{{"model", PolicyParameter::Type::kString, "",
                                           "trained model file (cambench train); evaluation is greedy"}};
  for (PolicyParameter& p : drqn_parameters()) parameters.push_back(std::move(p));
  PolicyInfo info{
      "drqn", "LSTM Q-network over the 625 discrete actions (the paper's DRQN); greedy with a trained model",
      std::move(parameters), [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
        const std::string& path = c.string("model");
        if (path.empty()) {
          throw std::invalid_argument(
              "drqn: parameter 'model' is needed to run (a file written by cambench train)");
        }
        for (const auto& [key, value] : c.spec().params) {
          if (key != "model") {
            throw std::invalid_argument("drqn: parameter '" + key +
                                        "' is for training; a model's own are in its file");
          }
        }
        return std::make_unique<DrqnPolicy>(DrqnModel::load(path), path);
      }};
  info.describe = [](const PolicyConfig& c) -> std::string {
    const std::string& path = c.string("model");
    if (path.empty()) return {};
    return "model " + path + " (fnv1a64 " + DrqnModel::load(path).file_hash() + "), greedy: epsilon 0";
  };
  return info;
}

}  // namespace cambench
