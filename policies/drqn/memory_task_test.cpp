// A memory task for the DRQN's learning machinery (episodic replay, TD loss, BPTT, Adam, soft target
// updates): a cue shown at the first step decides which of two actions pays at the last step, several
// blank steps later. The recurrent network learns it; the same network with its state reset at every
// step (a memoryless Q-network of the current observation) cannot beat a coin.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include <gtest/gtest.h>

#include "cambench/base/random.h"
#include "cambench/drqn/episode_replay.h"
#include "cambench/drqn/lstm_q_network.h"
#include "cambench/drqn/td_learning.h"

namespace cambench::drqn {
namespace {

constexpr int kInputs = 3;  // cue A, cue B, "last step"
constexpr int kActions = 2;
constexpr int kSteps = 5;  // the cue, three blank steps, the decision
constexpr int kHidden = 16;

MatrixX<float> observation(int step, int cue) {
  MatrixX<float> x = MatrixX<float>::Zero(kInputs, 1);
  if (step == 0) x(cue, 0) = 1.0F;
  if (step == kSteps - 1) x(2, 0) = 1.0F;
  return x;
}

int greedy(const LstmQParameters<float>& p, const LstmState<float>& state) {
  const MatrixX<float> q = head_forward<float>(p, state.h);
  return q(1, 0) > q(0, 0) ? 1 : 0;
}

// Trains for `episodes` and returns the greedy policy's success rate over 400 fresh episodes.
double train_and_evaluate(bool memory, std::uint64_t seed) {
  auto online = LstmQParameters<float>::initial(kInputs, kHidden, kActions, seed);
  auto target = online;
  auto grads = LstmQParameters<float>::zeros(kInputs, kHidden, kActions);
  Adam<float> adam(online, {3e-3, 0.9, 0.999, 1e-8});
  EpisodeReplay replay(500);
  Random random(seed + 1);
  TdOptions td;
  td.gamma = 1.0;
  TdWorkspace<float> workspace;
  const int episodes = 800;
  const auto play = [&](double epsilon, drqn::StoredEpisode* stored) {
    const int cue = static_cast<int>(random.next_u64() % 2);
    LstmState<float> state = LstmState<float>::zeros(kHidden, 1);
    bool success = false;
    MatrixX<float> observations(kInputs, kSteps + 1);
    observations.setZero();
    for (int t = 0; t < kSteps; ++t) {
      const MatrixX<float> x = observation(t, cue);
      observations.col(t) = x.col(0);
      if (!memory) state = LstmState<float>::zeros(kHidden, 1);
      lstm_step(online, x, &state);
      int action = greedy(online, state);
      if (random.uniform() < epsilon) action = static_cast<int>(random.next_u64() % kActions);
      float reward = 0.0F;
      if (t == kSteps - 1) {
        success = action == cue;
        reward = success ? 1.0F : -1.0F;
      }
      if (stored) {
        stored->actions.push_back(action);
        stored->rewards.push_back(reward);
      }
    }
    if (stored) stored->observations = observations;
    return success;
  };
  for (int e = 0; e < episodes; ++e) {
    StoredEpisode stored;
    play(std::max(0.05, 1.0 - e / (0.5 * episodes)), &stored);
    replay.add(std::move(stored));
    if (replay.episodes() < 10) continue;
    for (int k = 0; k < 2; ++k) {
      // The memoryless network learns from single transitions with a zero state: what it acts on.
      const SequenceBatch<float> batch = replay.sample(32, memory ? kSteps : 1, 0, false, kHidden, random);
      grads.set_zero();
      td_loss_and_gradient(online, target, batch, td, &grads, &workspace);
      clip_gradient_norm(10.0, &grads);
      adam.step(grads, &online);
      soft_update(online, 0.1, &target);
    }
  }
  int successes = 0;
  for (int k = 0; k < 400; ++k) successes += play(0.0, nullptr) ? 1 : 0;
  return successes / 400.0;
}

TEST(DrqnMemoryTaskTest, RecurrentNetworkRemembersTheCueAMemorylessOneCannot) {
  const double recurrent = train_and_evaluate(true, 11);
  const double memoryless = train_and_evaluate(false, 11);
  RecordProperty("recurrent_success", std::to_string(recurrent));
  RecordProperty("memoryless_success", std::to_string(memoryless));
  EXPECT_GE(recurrent, 0.97);
  // Its last observation is the same for both cues, so one fixed action: success is the cue's
  // frequency, 0.5 +- 0.025 (one standard error over 400 episodes); 0.62 is over 4.5 errors away.
  EXPECT_LE(memoryless, 0.62);
  std::printf("success rate: recurrent %.3f, memoryless %.3f\n", recurrent, memoryless);
}

}  // namespace
}  // namespace cambench::drqn
