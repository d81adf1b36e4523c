#include "cambench/policies/environment_batch.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "cambench/base/parallel.h"
#include "cambench/base/random.h"
#include "cambench/env/seed_purposes.h"
#include "cambench/policies/episode.h"

namespace cambench {

bool EnvironmentBatchOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (size < 1 || size > 4096) return fail("size must be in 1..4096, got " + std::to_string(size));
  if (threads < 1 || threads > 256) return fail("threads must be in 1..256, got " + std::to_string(threads));
  if (autoreset != Autoreset::kNextStep && autoreset != Autoreset::kSameStep && autoreset != Autoreset::kOff)
    return fail("autoreset is not one of next-step, same-step, off");
  return true;
}

namespace {

// The features and the predictions they are made from, as play_episode gives a features-only policy.
constexpr ObservationNeeds kFeatures{false, true, false};

struct Slot {
  explicit Slot(const EnvironmentOptions& options) : environment(options) {}
  Environment environment;
  Observation observation;
  StepResult last;
  std::optional<EpisodeOutcome> outcome;
  Random stream{0};
  std::size_t scenario = 0;
  bool pending_start = false;  // ended at the last step, to start at this one (kNextStep)
  bool has_episode = false;    // started at least once
};

}  // namespace

struct EnvironmentBatch::Impl {
  std::shared_ptr<const std::vector<Scenario>> bank;
  EnvironmentBatchOptions options;
  std::vector<std::unique_ptr<Slot>> slots;
  WorkerPool pool;
  int feature_count = 0;
  bool begun = false;
  std::vector<double> features, rewards, terminal_features;
  std::vector<std::uint8_t> ended, started;

  Impl(std::shared_ptr<const std::vector<Scenario>> b, const EnvironmentOptions& environment,
       const EnvironmentBatchOptions& o)
      : bank(std::move(b)), options(o), pool(o.threads) {
    for (int k = 0; k < o.size; ++k) slots.push_back(std::make_unique<Slot>(environment));
    Environment probe(environment);
    probe.reset(bank->front(), 0);
    feature_count = probe.feature_count();
    const auto n = static_cast<std::size_t>(o.size);
    features.assign(n * static_cast<std::size_t>(feature_count), 0.0);
    terminal_features.assign(features.size(), 0.0);
    rewards.assign(n, 0.0);
    ended.assign(n, 0);
    started.assign(n, 0);
  }

  std::span<double> row(std::vector<double>& table, std::size_t k) {
    const auto f = static_cast<std::size_t>(feature_count);
    return {table.data() + k * f, f};
  }

  // Each environment writes only its own slot and rows: the pool's order cannot change a byte.
  void begin(std::size_t k, std::size_t scenario, std::uint64_t noise_seed) {
    Slot& s = *slots[k];
    s.scenario = scenario;
    s.pending_start = false;
    s.has_episode = true;
    s.environment.reset((*bank)[scenario], noise_seed);
    observe(k);
    started[k] = 1;
  }
  void begin_from_stream(std::size_t k) {
    Slot& s = *slots[k];
    const std::size_t n = bank->size();
    const std::size_t scenario =
        std::min(n - 1, static_cast<std::size_t>(s.stream.uniform() * static_cast<double>(n)));
    begin(k, scenario, s.stream.next_u64());
  }
  void observe(std::size_t k) {
    Slot& s = *slots[k];
    observation_for(kFeatures, s.environment, &s.observation);
    if (static_cast<int>(s.observation.features.size()) != feature_count)
      throw std::invalid_argument("environment batch: scenario '" + (*bank)[s.scenario].id + "' gives " +
                                  std::to_string(s.observation.features.size()) +
                                  " features, the first gave " + std::to_string(feature_count));
    std::ranges::copy(s.observation.features, row(features, k).begin());
  }
  void clear_results() {
    std::ranges::fill(rewards, 0.0);
    std::ranges::fill(ended, 0);
    std::ranges::fill(started, 0);
    if (options.autoreset == EnvironmentBatchOptions::Autoreset::kSameStep)
      std::ranges::fill(terminal_features, 0.0);
    for (const auto& s : slots) s->last = StepResult{};
  }

  void step_one(std::size_t k, const Action& action) {
    using Autoreset = EnvironmentBatchOptions::Autoreset;
    Slot& s = *slots[k];
    if (s.pending_start) {
      begin_from_stream(k);
      return;
    }
    if (!s.has_episode || s.environment.done()) return;  // kOff: not started, or ended, waiting for start()
    s.last = s.environment.step(action);
    rewards[k] = s.last.reward;
    observe(k);
    if (!s.last.done) return;
    ended[k] = 1;
    s.outcome = s.environment.outcome();
    if (options.autoreset == Autoreset::kNextStep) {
      s.pending_start = true;
    } else if (options.autoreset == Autoreset::kSameStep) {
      std::ranges::copy(row(features, k), row(terminal_features, k).begin());
      begin_from_stream(k);
    }
  }
};

EnvironmentBatch::EnvironmentBatch(std::shared_ptr<const std::vector<Scenario>> bank,
                                   const EnvironmentOptions& environment,
                                   const EnvironmentBatchOptions& options) {
  if (!bank || bank->empty()) throw std::invalid_argument("environment batch: the bank holds no scenario");
  if (std::string why; !options.IsValid(&why)) throw std::invalid_argument("environment batch: " + why);
  impl_ = std::make_unique<Impl>(std::move(bank), environment, options);
}

EnvironmentBatch::~EnvironmentBatch() = default;

int EnvironmentBatch::size() const { return impl_->options.size; }
int EnvironmentBatch::feature_count() const { return impl_->feature_count; }
const EnvironmentBatchOptions& EnvironmentBatch::options() const { return impl_->options; }
const std::vector<Scenario>& EnvironmentBatch::bank() const { return *impl_->bank; }

void EnvironmentBatch::reset(std::uint64_t seed) {
  reset(std::vector<std::uint64_t>(impl_->slots.size(), seed));
}

void EnvironmentBatch::seed(std::span<const std::uint64_t> seeds) {
  Impl& m = *impl_;
  if (seeds.size() != m.slots.size())
    throw std::invalid_argument("environment batch: " + std::to_string(seeds.size()) + " seeds for " +
                                std::to_string(m.slots.size()) + " environments");
  for (std::size_t k = 0; k < m.slots.size(); ++k)
    m.slots[k]->stream = Random(derive_seed(seeds[k], k, seed_purpose::kVectorEnvStream));
}

void EnvironmentBatch::reset(std::span<const std::uint64_t> seeds) {
  Impl& m = *impl_;
  seed(seeds);
  m.begun = false;
  m.clear_results();
  m.pool.run(m.slots.size(), [&m](std::size_t k) { m.begin_from_stream(k); });
  m.begun = true;
}

void EnvironmentBatch::start(std::span<const EpisodeStart> starts) {
  Impl& m = *impl_;
  if (starts.empty() || starts.size() > m.slots.size())
    throw std::invalid_argument("environment batch: " + std::to_string(starts.size()) + " starts for " +
                                std::to_string(m.slots.size()) + " environments");
  for (std::size_t k = 0; k < starts.size(); ++k) {
    if (starts[k].scenario >= m.bank->size())
      throw std::out_of_range("environment batch: starts[" + std::to_string(k) + "]: scenario " +
                              std::to_string(starts[k].scenario) + " of a bank of " +
                              std::to_string(m.bank->size()));
  }
  m.begun = false;
  m.clear_results();
  m.pool.run(starts.size(),
             [&m, starts](std::size_t k) { m.begin(k, starts[k].scenario, starts[k].noise_seed); });
  m.begun = true;
}

void EnvironmentBatch::step(std::span<const Action> actions) {
  Impl& m = *impl_;
  if (!m.begun) throw std::logic_error("environment batch: step() before reset() or start()");
  if (actions.size() != m.slots.size())
    throw std::invalid_argument("environment batch: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(m.slots.size()) + " environments");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    try {
      Environment::check_action(actions[k]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("actions[" + std::to_string(k) + "]: " + e.what());
    }
  }
  m.clear_results();
  try {
    m.pool.run(m.slots.size(), [&m, actions](std::size_t k) { m.step_one(k, actions[k]); });
  } catch (...) {
    m.begun = false;  // some environments stepped and some did not: only a reset makes sense now
    throw;
  }
}

std::span<const double> EnvironmentBatch::features() const { return impl_->features; }
std::span<const double> EnvironmentBatch::rewards() const { return impl_->rewards; }
std::span<const std::uint8_t> EnvironmentBatch::ended() const { return impl_->ended; }
std::span<const std::uint8_t> EnvironmentBatch::started() const { return impl_->started; }
std::span<const double> EnvironmentBatch::terminal_features() const { return impl_->terminal_features; }

namespace {

template <typename Slots>
const Slot& slot_at(const Slots& slots, int k) {
  if (k < 0 || static_cast<std::size_t>(k) >= slots.size())
    throw std::out_of_range("environment batch: no environment " + std::to_string(k));
  return *slots[static_cast<std::size_t>(k)];
}

}  // namespace

const Environment& EnvironmentBatch::environment(int k) const { return slot_at(impl_->slots, k).environment; }
const Observation& EnvironmentBatch::observation(int k) const { return slot_at(impl_->slots, k).observation; }
const StepResult& EnvironmentBatch::last_step(int k) const { return slot_at(impl_->slots, k).last; }
std::size_t EnvironmentBatch::scenario_index(int k) const { return slot_at(impl_->slots, k).scenario; }

const EpisodeOutcome& EnvironmentBatch::outcome(int k) const {
  const Slot& s = slot_at(impl_->slots, k);
  if (!s.outcome)
    throw std::logic_error("environment batch: environment " + std::to_string(k) +
                           " has not ended an episode");
  return *s.outcome;
}

}  // namespace cambench
