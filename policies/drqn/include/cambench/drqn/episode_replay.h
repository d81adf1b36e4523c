// Episodic replay (design §15): whole episodes are stored, fixed-length subsequences sampled from them.
#pragma once

#include <deque>
#include <vector>

#include "cambench/base/random.h"
#include "cambench/drqn/td_learning.h"

namespace cambench::drqn {

struct StoredEpisode {
  MatrixX<float> observations;  // I x (n + 1): the observation of each decision, then the last one
  std::vector<int> actions;     // n
  std::vector<float> rewards;   // n (scaled)
  // The recurrent state before each decision's step (H x n), kept only for stored-state replay.
  MatrixX<float> h_before;
  MatrixX<float> c_before;
  // The last transition ends by a time limit, not a terminal state: its target bootstraps from the
  // last observation (which is then the real one at the end, not zeros).
  bool truncated = false;
  int size() const { return static_cast<int>(actions.size()); }
};

class EpisodeReplay {
 public:
  // `capacity` episodes, or with `count_transitions` that many transitions (the newest episode is kept
  // whole even if longer).
  explicit EpisodeReplay(int capacity, bool count_transitions = false)
      : capacity_(capacity), count_transitions_(count_transitions) {}
  // The oldest episodes go when the replay is full.
  void add(StoredEpisode episode);
  int episodes() const { return static_cast<int>(episodes_.size()); }
  long long transitions() const { return transitions_; }

  // `batch` sequences of `steps` transitions: an episode drawn uniformly, a start drawn uniformly
  // among those where the sequence fits (0 for a shorter episode, padded), `burn_in` steps before
  // it. Every episode ends with a terminal transition.
  SequenceBatch<float> sample(int batch, int steps, int burn_in, bool stored_state, int hidden,
                              Random& random) const;

 private:
  int capacity_;
  bool count_transitions_;
  long long transitions_ = 0;
  std::deque<StoredEpisode> episodes_;
};

}  // namespace cambench::drqn
