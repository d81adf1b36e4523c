#include "cambench/drqn/episode_replay.h"

#include <algorithm>

namespace cambench::drqn {

void EpisodeReplay::add(StoredEpisode episode) {
  if (episode.size() == 0) return;
  transitions_ += episode.size();
  episodes_.push_back(std::move(episode));
  const auto full = [&] {
    return count_transitions_ ? transitions_ > capacity_
                              : static_cast<long long>(episodes_.size()) > capacity_;
  };
  while (episodes_.size() > 1 && full()) {
    transitions_ -= episodes_.front().size();
    episodes_.pop_front();
  }
}

SequenceBatch<float> EpisodeReplay::sample(int batch, int steps, int burn_in, bool stored_state, int hidden,
                                           Random& random) const {
  const Eigen::Index inputs = episodes_.front().observations.rows();
  SequenceBatch<float> b;
  b.batch = batch;
  b.steps = steps;
  b.burn_in = burn_in;
  b.initial = LstmState<float>::zeros(hidden, batch);
  b.burn_in_inputs = MatrixX<float>::Zero(inputs, static_cast<Eigen::Index>(burn_in) * batch);
  b.burn_in_valid.assign(static_cast<std::size_t>(burn_in) * batch, 0);
  b.inputs = MatrixX<float>::Zero(inputs, static_cast<Eigen::Index>(steps + 1) * batch);
  const std::size_t n = static_cast<std::size_t>(steps) * batch;
  b.actions.assign(n, 0);
  b.rewards.assign(n, 0.0F);
  b.terminal.assign(n, 0);
  b.valid.assign(n, 0);
  for (int j = 0; j < batch; ++j) {
    const StoredEpisode& e = episodes_[random.next_u64() % episodes_.size()];
    const int length = e.size();
    const int start =
        static_cast<int>(random.next_u64() % static_cast<std::uint64_t>(std::max(1, length - steps + 1)));
    const int first = std::max(0, start - burn_in);  // the first real step of the burn-in
    if (stored_state) {
      b.initial.h.col(j) = e.h_before.col(first);
      b.initial.c.col(j) = e.c_before.col(first);
    }
    for (int k = 0; k < burn_in; ++k) {
      const int u = start - burn_in + k;
      if (u < 0) continue;
      b.burn_in_inputs.col(static_cast<Eigen::Index>(k) * batch + j) = e.observations.col(u);
      b.burn_in_valid[static_cast<std::size_t>(k) * batch + j] = 1;
    }
    for (int t = 0; t <= steps; ++t) {
      const int u = start + t;
      if (u > length) break;
      b.inputs.col(static_cast<Eigen::Index>(t) * batch + j) = e.observations.col(u);
      if (t == steps || u == length) continue;
      const std::size_t s = static_cast<std::size_t>(t) * batch + j;
      b.actions[s] = e.actions[static_cast<std::size_t>(u)];
      b.rewards[s] = e.rewards[static_cast<std::size_t>(u)];
      b.terminal[s] = u == length - 1 && !e.truncated ? 1 : 0;
      b.valid[s] = 1;
    }
  }
  return b;
}

}  // namespace cambench::drqn
