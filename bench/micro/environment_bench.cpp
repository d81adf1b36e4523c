// Episodes of the environment (design §9). The aim: a noop episode (1 day, 3 debris, J2,
// noise on, 100 decisions) in <= 5 ms on one core. The baseline in the same run is the bare truth
// propagation of the same scenarios (one propagate_to over the window, closest approaches watched),
// so the ratio is the environment's own overhead.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "cambench/base/random.h"
#include "cambench/env/environment.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> bank = generate_bank(GeneratorOptions{}, 1, 16, 1);
  return bank;
}

void BM_TruthPropagationBaseline(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    const Scenario& s = scenarios()[k++ % scenarios().size()];
    std::vector<CartesianState> states;
    for (const ScenarioObject& o : s.objects) states.push_back(o.state);
    Propagator p(scenario_force_model(s), 0.0, states);
    p.watch_closest_approaches(0);
    benchmark::DoNotOptimize(p.propagate_to(s.duration_s + 600.0));
  }
}
BENCHMARK(BM_TruthPropagationBaseline)->Unit(benchmark::kMillisecond);

// range(0): decisions per day; range(1): noise on (1) or off (0).
void BM_NoopEpisode(benchmark::State& state) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  o.noise = state.range(1) != 0;
  Environment env(o);
  Action wait;
  wait.wait_s = 86400.0 / static_cast<double>(state.range(0));
  std::size_t k = 0;
  for (auto _ : state) {
    env.reset(scenarios()[k % scenarios().size()], k);
    ++k;
    while (!env.done()) env.step(wait);
    benchmark::DoNotOptimize(env.outcome().pc_total);
  }
}
BENCHMARK(BM_NoopEpisode)->Args({100, 1})->Args({100, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

// The learning features of one observation (a prediction propagated to the window's end).
void BM_RelativeFeatures(benchmark::State& state) {
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  env.reset(scenarios()[0], 1);
  for (auto _ : state) benchmark::DoNotOptimize(env.features(env.observation()));
}
BENCHMARK(BM_RelativeFeatures)->Unit(benchmark::kMillisecond);

// What a prediction's tolerance buys: the first observation of 16 scenarios predicted at
// prediction_rtol 10^-range(0) and at 1e-13 (the reference, not timed). Counters: the largest miss
// difference of a conjunction within the screening distance and the largest relative Pc difference
// where the reference Pc is above 1e-10 (smaller Pc carry no decision: the threshold policy's is 1e-4).
void BM_PredictionTolerance(benchmark::State& state) {
  EnvironmentOptions reference_options = EnvironmentOptions::preset_by_name("paper");
  reference_options.prediction_rtol = 1e-13;
  EnvironmentOptions options = EnvironmentOptions::preset_by_name("paper");
  options.prediction_rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  Environment reference(reference_options), env(options);
  double worst_miss_m = 0.0, worst_pc = 0.0;
  for (std::size_t k = 0; k < scenarios().size(); ++k) {
    reference.reset(scenarios()[k], k);
    env.reset(scenarios()[k], k);
    const std::vector<PredictedConjunction> a = reference.predict(reference.observation());
    const std::vector<PredictedConjunction> b = env.predict(reference.observation());
    for (std::size_t d = 0; d < a.size(); ++d) {
      if (!a[d].found || !b[d].found || a[d].miss_m > options.screening_distance_m) continue;
      worst_miss_m = std::max(worst_miss_m, std::abs(a[d].miss_m - b[d].miss_m));
      if (a[d].pc > 1e-10) worst_pc = std::max(worst_pc, std::abs(b[d].pc / a[d].pc - 1.0));
    }
  }
  std::size_t k = 0;
  for (auto _ : state) {
    env.reset(scenarios()[k % scenarios().size()], k);
    ++k;
    benchmark::DoNotOptimize(env.predict(env.observation()));
  }
  state.counters["worst_miss_m"] = worst_miss_m;
  state.counters["worst_pc_relative"] = worst_pc;
}
BENCHMARK(BM_PredictionTolerance)->DenseRange(7, 12, 1)->Unit(benchmark::kMillisecond);

// A learning step: what a learner's environment does per decision, on a randomised bank (1 to 5
// debris, windows of half a day to two days) at the base step (86.4 s). range(0): 0 the truth alone
// (no features), 1 features=fast, 2 features=exact; range(1): 0 coasting, 1 a random action of the
// paper's grid at every decision (the protected object burns at most of them); range(2): the
// observation noise on (1) or off (0: the observations are the truth, one trajectory an object). One
// iteration is one step with its features, the episodes' resets included; counter anchors_per_step: the fast
// features' references integrated per step.
const std::vector<Scenario>& randomised_scenarios() {
  static const std::vector<Scenario> bank = [] {
    GeneratorOptions g;
    g.randomised = 1;
    return generate_bank(g, 3, 8, 1);
  }();
  return bank;
}

void BM_LearningStep(benchmark::State& state) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  const int features = static_cast<int>(state.range(0));
  const bool random_actions = state.range(1) != 0;
  o.noise = state.range(2) != 0;
  o.feature_prediction = features == 2 ? EnvironmentOptions::FeaturePrediction::kExact
                                       : EnvironmentOptions::FeaturePrediction::kFast;
  Environment env(o);
  Random rng(derive_seed(3, 0, 0));
  const auto next_action = [&] {
    Action a =
        random_actions ? discrete_action(static_cast<int>(rng.next_u64() % kDiscreteActionCount)) : Action{};
    a.wait_s = 0.0;  // one base step
    return a;
  };
  std::size_t k = 0;
  double anchors = 0.0, steps = 0.0;
  env.reset(randomised_scenarios()[0], 0);
  for (auto _ : state) {
    if (env.done()) {
      anchors += env.feature_anchors();
      ++k;
      env.reset(randomised_scenarios()[k % randomised_scenarios().size()], k);
    }
    env.step(next_action());
    if (features != 0) benchmark::DoNotOptimize(env.features(env.observation()));
    steps += 1.0;
  }
  state.counters["anchors_per_step"] = (anchors + env.feature_anchors()) / steps;
}
BENCHMARK(BM_LearningStep)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {1, 0}})
    ->ArgNames({"features", "random", "noise"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cambench
