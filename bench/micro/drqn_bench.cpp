// DRQN speed (the aims: a learning step, batch 64 x unroll 32, hidden 128, 625 actions, <= 10 ms
// on one core; a greedy act <= 10 us). Inputs are the paper preset's 43 relative features (3 slots).
// bench/drqn_torch_bench.py times the same learning step in PyTorch.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cambench/base/random.h"
#include "cambench/drqn/drqn.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/drqn/model_file.h"
#include "cambench/drqn/td_learning.h"
#include "cambench/env/environment.h"
#include "cambench/policies/builtins.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

constexpr int kInputs = 43;
constexpr int kHidden = 128;

drqn::SequenceBatch<float> random_batch(int batch, int steps) {
  Random r(3);
  drqn::SequenceBatch<float> b;
  b.batch = batch;
  b.steps = steps;
  b.initial = drqn::LstmState<float>::zeros(kHidden, batch);
  b.inputs = drqn::MatrixX<float>(kInputs, (steps + 1) * batch);
  for (Eigen::Index k = 0; k < b.inputs.size(); ++k) b.inputs.data()[k] = static_cast<float>(r.normal());
  for (int k = 0; k < steps * batch; ++k) {
    b.actions.push_back(static_cast<int>(r.next_u64() % kDiscreteActionCount));
    b.rewards.push_back(static_cast<float>(r.normal()));
    b.terminal.push_back(k >= (steps - 1) * batch ? 1 : 0);
    b.valid.push_back(1);
  }
  return b;
}

// One learning step: TD targets from the target network, loss and BPTT, gradient clipping, Adam and
// the soft target update.
void BM_DrqnTrainStep(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const int steps = static_cast<int>(state.range(1));
  const bool double_dqn = state.range(2) != 0;
  auto online = drqn::LstmQParameters<float>::initial(kInputs, kHidden, kDiscreteActionCount, 1);
  auto target = drqn::LstmQParameters<float>::initial(kInputs, kHidden, kDiscreteActionCount, 2);
  auto grads = drqn::LstmQParameters<float>::zeros(kInputs, kHidden, kDiscreteActionCount);
  drqn::Adam<float> adam(online, {});
  const drqn::SequenceBatch<float> b = random_batch(batch, steps);
  drqn::TdOptions td;
  td.double_dqn = double_dqn;
  drqn::TdWorkspace<float> workspace;
  for (auto _ : state) {
    grads.set_zero();
    const drqn::TdResult r = drqn::td_loss_and_gradient(online, target, b, td, &grads, &workspace);
    drqn::clip_gradient_norm(10.0, &grads);
    adam.step(grads, &online);
    drqn::soft_update(online, 0.1, &target);
    benchmark::DoNotOptimize(r.loss);
  }
  state.SetItemsProcessed(state.iterations() * batch * steps);
}
BENCHMARK(BM_DrqnTrainStep)
    ->Args({64, 32, 0})
    ->Args({64, 32, 1})
    ->Args({100, 32, 0})
    ->Unit(benchmark::kMillisecond);

// The same step with its batch in slices (drqn's `slices`) on one or more threads (train --threads).
// Wall time: the calling thread waits while the workers compute.
void BM_DrqnTrainStepSliced(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const int slices = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  constexpr int kSteps = 32;
  auto online = drqn::LstmQParameters<float>::initial(kInputs, kHidden, kDiscreteActionCount, 1);
  auto target = drqn::LstmQParameters<float>::initial(kInputs, kHidden, kDiscreteActionCount, 2);
  auto grads = drqn::LstmQParameters<float>::zeros(kInputs, kHidden, kDiscreteActionCount);
  drqn::Adam<float> adam(online, {});
  const drqn::SequenceBatch<float> b = random_batch(batch, kSteps);
  const drqn::TdOptions td;
  drqn::SlicedTdWorkspace<float> workspace;
  for (auto _ : state) {
    grads.set_zero();
    const drqn::TdResult r =
        drqn::td_loss_and_gradient_sliced(online, target, b, td, slices, threads, &grads, &workspace);
    drqn::clip_gradient_norm(10.0, &grads);
    adam.step(grads, &online);
    drqn::soft_update(online, 0.1, &target);
    benchmark::DoNotOptimize(r.loss);
  }
  state.SetItemsProcessed(state.iterations() * batch * kSteps);
}
BENCHMARK(BM_DrqnTrainStepSliced)
    ->ArgNames({"batch", "slices", "threads"})
    ->Args({64, 1, 1})
    ->Args({64, 2, 1})
    ->Args({64, 2, 2})
    ->Args({100, 1, 1})
    ->Args({100, 2, 2})
    ->Args({100, 4, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// A greedy decision of a loaded model: one LSTM step and the head, argmax.
void BM_DrqnAct(benchmark::State& state) {
  const auto p = drqn::LstmQParameters<float>::initial(kInputs, kHidden, kDiscreteActionCount, 4);
  const std::string path =
      (std::filesystem::temp_directory_path() / "cambench_bench_drqn_model.json").string();
  {
    std::ofstream out(path);
    out << drqn::model_file_text(p, EnvironmentOptions::preset_by_name("paper"), DrqnOptions{}, "");
  }
  DrqnModel model = DrqnModel::load(path);
  std::filesystem::remove(path);
  std::vector<double> features(kInputs);
  Random r(5);
  for (double& f : features) f = r.normal();
  for (auto _ : state) {
    model.step(features);
    benchmark::DoNotOptimize(model.greedy_action());
  }
}
BENCHMARK(BM_DrqnAct)->Unit(benchmark::kMicrosecond);

// A whole training as `cambench train` runs one: the paper's hyperparameters on one planted hit (the
// reproduction's single environment), `episodes` episodes, with `envs` environments at once, the
// learning step in `slices`, on `threads` threads, and the features exact or fast. The paper's own
// schedule is envs=1, slices=1, threads=1, exact: the others are the faster ways to train (each
// changes the arithmetic or the schedule, so their models differ). Wall time.
void BM_DrqnTraining(benchmark::State& state) {
  const int episodes = static_cast<int>(state.range(0));
  const int envs = static_cast<int>(state.range(1));
  const int slices = static_cast<int>(state.range(2));
  const int threads = static_cast<int>(state.range(3));
  const bool fast = state.range(4) != 0;
  const Scenario planted = generate_scenario(GeneratorOptions{}, 2026, 0);
  EnvironmentOptions environment = EnvironmentOptions::preset_by_name("paper");
  if (fast) environment.feature_prediction = EnvironmentOptions::FeaturePrediction::kFast;
  const DrqnOptions options = DrqnOptions::from_config(global_policy_registry().configure(
      "drqn(envs=" + std::to_string(envs) + ",slices=" + std::to_string(slices) + ")"));
  long long steps = 0, learning_steps = 0;
  for (auto _ : state) {
    DrqnTrainer trainer({planted}, environment, options, 1, episodes);
    trainer.set_threads(threads);
    std::vector<DrqnEpisodeRecord> last;
    while (trainer.episodes_done() < episodes) {
      last = trainer.run_episodes();
      for (const DrqnEpisodeRecord& r : last) steps += r.steps;
    }
    learning_steps += last.back().learning_steps;
  }
  state.counters["env_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["learning_steps"] =
      benchmark::Counter(static_cast<double>(learning_steps), benchmark::Counter::kAvgIterations);
}
// A smoke size (4 episodes, learning from the third) for ctest, and the paper's 200.
BENCHMARK(BM_DrqnTraining)
    ->ArgNames({"episodes", "envs", "slices", "threads", "fast"})
    ->Args({4, 2, 2, 2, 0})
    ->Args({200, 1, 1, 1, 0})
    ->Args({200, 1, 2, 2, 0})
    ->Args({200, 4, 2, 2, 0})
    ->Args({200, 4, 2, 2, 1})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace cambench
