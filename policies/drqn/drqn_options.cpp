// DrqnOptions: the drqn policy's parameters, their checks and their record in model files.
#include <cmath>
#include <optional>
#include <stdexcept>

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/drqn/drqn.h"
#include "cambench/env/discrete_actions.h"
#include "hyperparameters.h"

namespace cambench {

std::vector<PolicyParameter> DrqnOptions::parameters() {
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
      {"explore", T::kString, "uniform",
       "uniform over the feasible actions, or factored: no burn half the time"},
      {"time_limit", T::kString, "terminal", "the window's end: terminal (no bootstrap) or bootstrap"},
      {"prev_action", T::kInteger, "0", "1: the previous action as 5 more inputs"},
      {"replay_unit", T::kString, "episodes", "what `replay` counts: episodes or transitions"},
      {"actions", T::kString, "all", "the actions allowed: all, or indices joined by + (with a no-burn one)"},
      {"value_rescale", T::kInteger, "0", "1: R2D2's value rescaling h(Q) of the targets"},
      {"q_init", T::kString, "uniform",
       "the head's start: uniform (PyTorch's) or a number Q: weights 0, every Q-value Q (scaled reward)"},
      {"q_max", T::kString, "none",
       "none, or a number: the TD target bootstraps from min(max Q_target, q_max) (scaled reward; 0 bounds a "
       "penalty-only reward)"},
      {"slices", T::kInteger, "1",
       "a learning step's batch in this many slices, one thread each (train --threads); the result depends "
       "on "
       "it, never on the threads"},
      {"envs", T::kInteger, "1",
       "episodes played at once on as many environments (stepped on train --threads); the result depends on "
       "it, never on the threads; 1: one at a time"},
  };
}

nlohmann::json drqn::hyperparameters_json(const DrqnOptions& o) {
  nlohmann::json j = {{"hidden", o.hidden},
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
                      {"explore", o.factored_exploration ? "factored" : "uniform"},
                      {"time_limit", o.bootstrap_at_time_limit ? "bootstrap" : "terminal"},
                      {"prev_action", o.previous_action_input ? 1 : 0},
                      {"replay_unit", o.replay_in_transitions ? "transitions" : "episodes"},
                      {"actions", action_set_text(o.actions)},
                      {"value_rescale", o.value_rescale ? 1 : 0},
                      {"q_init", o.q_init ? nlohmann::json(*o.q_init) : nlohmann::json("uniform")},
                      {"optimizer", "adam(beta1=0.9,beta2=0.999,eps=1e-8)"},
                      {"loss", "huber"}};
  // Written only when set, so that a model trained without a bound has the bytes it had before the
  // option existed.
  if (o.q_max) j["q_max"] = *o.q_max;
  if (o.slices != 1) j["slices"] = o.slices;
  if (o.envs != 1) j["envs"] = o.envs;
  return j;
}

namespace {

// The integer parameters' ranges, shared by from_config (before narrowing) and IsValid.
constexpr int kMaxHidden = 4096;
constexpr int kMaxSequence = 100000;   // batch, unroll, burn_in
constexpr int kMaxCount = 1000000000;  // replay, train_every, learning_starts
constexpr int kMaxSlices = 256;
constexpr int kMaxEnvs = 256;

// A parameter of two values: false for `off`, true for `on`; anything else is an error naming both.
bool choice(const PolicyConfig& c, const char* name, const char* off, const char* on) {
  const std::string& value = c.string(name);
  if (value != off && value != on) {
    throw std::invalid_argument(std::string("drqn: parameter '") + name + "' must be " + off + " or " + on +
                                ", got " + quoted_value(value));
  }
  return value == on;
}

// An integer parameter, refused unless in [low, high], checked before it is narrowed to int
// (narrowed first, 2^32 + 1 would pass as 1).
int bounded(const PolicyConfig& c, const char* name, int low, int high) {
  const long long value = c.integer(name);
  if (value < low || value > high) {
    throw std::invalid_argument(std::string("drqn: parameter '") + name + "' must be in " +
                                std::to_string(low) + ".." + std::to_string(high) + ", got " +
                                std::to_string(value));
  }
  return static_cast<int>(value);
}

// A parameter that is a word (`none_word`, unset) or a finite number; anything else is an error
// naming both forms.
std::optional<double> number_or(const PolicyConfig& c, const char* name, const char* none_word) {
  const std::string& value = c.string(name);
  if (value == none_word) return std::nullopt;
  try {
    return parse_finite_double(value, name);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(std::string("drqn: parameter '") + name + "' must be " + none_word +
                                " or a number, got " + quoted_value(value));
  }
}

}  // namespace

DrqnOptions DrqnOptions::from_config(const PolicyConfig& c) {
  DrqnOptions o;
  o.hidden = bounded(c, "hidden", 1, kMaxHidden);
  o.learning_rate = c.number("lr");
  o.batch = bounded(c, "batch", 0, kMaxSequence);
  o.replay_episodes = bounded(c, "replay", 1, kMaxCount);
  o.tau = c.number("tau");
  o.gamma = c.number("gamma");
  o.unroll = bounded(c, "unroll", 1, kMaxSequence);
  o.burn_in = bounded(c, "burn_in", 0, kMaxSequence);
  o.stored_state = choice(c, "initial_state", "zero", "stored");
  o.double_dqn = choice(c, "double_dqn", "0", "1");
  o.huber_delta = c.number("huber");
  o.max_grad_norm = c.number("max_grad_norm");
  o.reward_scale = c.number("reward_scale");
  o.epsilon_start = c.number("eps_start");
  o.epsilon_end = c.number("eps_end");
  o.epsilon_decay = c.number("eps_decay");
  o.train_every = bounded(c, "train_every", 1, kMaxCount);
  o.learning_starts = bounded(c, "learning_starts", 1, kMaxCount);
  o.factored_exploration = choice(c, "explore", "uniform", "factored");
  o.bootstrap_at_time_limit = choice(c, "time_limit", "terminal", "bootstrap");
  o.previous_action_input = choice(c, "prev_action", "0", "1");
  o.replay_in_transitions = choice(c, "replay_unit", "episodes", "transitions");
  o.value_rescale = choice(c, "value_rescale", "0", "1");
  o.actions = parse_action_set(c.string("actions"), "drqn: parameter 'actions'");
  o.q_init = number_or(c, "q_init", "uniform");
  o.q_max = number_or(c, "q_max", "none");
  o.slices = bounded(c, "slices", 1, kMaxSlices);
  o.envs = bounded(c, "envs", 1, kMaxEnvs);
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("drqn: " + error);
  return o;
}

bool DrqnOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const auto range = [](int low, int high) {
    return " must be in " + std::to_string(low) + ".." + std::to_string(high);
  };
  if (hidden < 1 || hidden > kMaxHidden) return fail("hidden" + range(1, kMaxHidden));
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) return fail("lr must be positive");
  if (batch < 0 || batch > kMaxSequence)
    return fail("batch" + range(0, kMaxSequence) + " (0: the paper's choice)");
  if (replay_episodes < 1 || replay_episodes > kMaxCount) return fail("replay" + range(1, kMaxCount));
  if (!(tau > 0.0 && tau <= 1.0)) return fail("tau must be in (0, 1]");
  if (!(gamma >= 0.0 && gamma <= 1.0)) return fail("gamma must be in [0, 1]");
  if (unroll < 1 || unroll > kMaxSequence) return fail("unroll" + range(1, kMaxSequence));
  if (burn_in < 0 || burn_in > kMaxSequence) return fail("burn_in" + range(0, kMaxSequence));
  if (!(huber_delta > 0.0) || !std::isfinite(huber_delta)) return fail("huber must be positive");
  if (!(max_grad_norm >= 0.0) || !std::isfinite(max_grad_norm)) return fail("max_grad_norm must be >= 0");
  if (!(reward_scale > 0.0) || !std::isfinite(reward_scale)) return fail("reward_scale must be positive");
  for (double e : {epsilon_start, epsilon_end}) {
    if (!(e >= 0.0 && e <= 1.0)) return fail("eps_start and eps_end must be in [0, 1]");
  }
  if (!(epsilon_decay > 0.0 && epsilon_decay <= 1.0)) return fail("eps_decay must be in (0, 1]");
  if (train_every < 1 || train_every > kMaxCount) return fail("train_every" + range(1, kMaxCount));
  if (learning_starts < 1 || learning_starts > kMaxCount)
    return fail("learning_starts" + range(1, kMaxCount));
  if (q_init && !(std::abs(*q_init) <= 1e6)) return fail("q_init must be uniform or in [-1e6, 1e6]");
  if (q_max && !(std::abs(*q_max) <= 1e6)) return fail("q_max must be none or in [-1e6, 1e6]");
  if (slices < 1 || slices > kMaxSlices) return fail("slices" + range(1, kMaxSlices));
  if (envs < 1 || envs > kMaxEnvs) return fail("envs" + range(1, kMaxEnvs));
  if (batch > 0 && slices > batch) {
    return fail("slices must be at most the batch (" + std::to_string(batch) + " sequences), got " +
                std::to_string(slices));
  }
  return true;
}

}  // namespace cambench
