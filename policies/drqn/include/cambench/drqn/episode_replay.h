// Episodic replay (design §15): whole episodes are stored, fixed-length subsequences sampled from them.
#pragma once

#include <deque>
#include <vector>

#include "cambench/core/random.h"
#include "cambench/drqn/td_learning.h"

namespace cambench::drqn {

struct StoredEpisode {
  MatrixX<float> observations;  // I x (n + 1): the observation of each decision, then the last one
  std::vector<int> actions;     // n
  std::vector<float> rewards;   // n (scaled)
  // The recurrent state before each decision's step (H x n), kept only for stored-state replay.
  MatrixX<float> h_before;
  MatrixX<float> c_before;
  int size() const { return static_cast<int>(actions.size()); }
};

class EpisodeReplay {
 public:
  explicit EpisodeReplay(int capacity_episodes) : capacity_(capacity_episodes) {}
  // The oldest episode goes when the replay is full.
  void add(StoredEpisode episode);
  int episodes() const { return static_cast<int>(episodes_.size()); }

  // `batch` sequences of `steps` transitions: an episode drawn uniformly, a start drawn uniformly
  // among those where the sequence fits (0 for a shorter episode, padded), `burn_in` steps before
  // it. Every episode ends with a terminal transition.
  SequenceBatch<float> sample(int batch, int steps, int burn_in, bool stored_state, int hidden,
                              Random& random) const;

 private:
  int capacity_;
  std::deque<StoredEpisode> episodes_;
};

}  // namespace cambench::drqn
