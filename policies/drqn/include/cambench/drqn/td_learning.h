// One DRQN learning step's arithmetic: the Huber loss on the TD errors of a batch of replayed
// subsequences and its gradient with respect to the online network (the target network is held
// fixed, as in DQN).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cambench/base/parallel.h"
#include "cambench/drqn/lstm_q_network.h"

namespace cambench::drqn {

// B subsequences of `steps` transitions each, with `burn_in` steps before them. Column of sequence b
// at step t: t * batch + b.
template <typename Scalar>
struct SequenceBatch {
  int batch = 0;
  int steps = 0;              // transitions with a loss (the unroll length)
  int burn_in = 0;            // steps run before, without a loss, to warm the recurrent state up
  LstmState<Scalar> initial;  // H x B: zero, or the state stored when the burn-in's first step was acted on
  MatrixX<Scalar> burn_in_inputs;  // I x (burn_in B)
  // Burn-in steps before the episode's start (a sequence starting near it) leave the state as is.
  std::vector<char> burn_in_valid;  // burn_in B
  MatrixX<Scalar>
      inputs;  // I x ((steps + 1) B): observations o_s .. o_{s+steps} (the last for bootstrapping)
  std::vector<int> actions;     // steps B
  std::vector<Scalar> rewards;  // steps B
  std::vector<char> terminal;   // steps B: the episode ended with this transition (no bootstrap)
  std::vector<char> valid;      // steps B: 0 past the episode's end (padding)
};

struct TdOptions {
  double gamma = 0.99;
  double huber_delta = 1.0;
  bool double_dqn = false;   // the next action chosen by the online network, valued by the target
  std::vector<int> actions;  // the max over these action indices only; empty: all
  // R2D2's invertible value rescaling (Kapturowski et al. 2019, after Pohlen et al. 2018): the network
  // learns h(Q), targets h(r + gamma h^-1(Q_target)), so that returns spanning orders of magnitude
  // (a harmless burn ~1e-2, a collision ~1e3 scaled) fit one network. Greedy choices are unchanged (h
  // is increasing).
  bool value_rescale = false;
  // The next state's value is at most this (unrescaled units; +inf: no bound).
  double q_max = std::numeric_limits<double>::infinity();

  // gamma in [0, 1], huber_delta positive and finite, q_max not NaN, actions distinct non-negative
  // indices in increasing order.
  bool IsValid(std::string* error) const;
};

// h(x) = sign(x) (sqrt(|x| + 1) - 1) + eps x with eps = 1e-3, and its inverse.
double value_rescale(double x);
double value_unrescale(double y);

struct TdResult {
  double loss = 0.0;  // mean Huber loss over the valid transitions
  int transitions = 0;
};

// The buffers of a learning step, kept between steps: reallocating these megabytes every step cost
// a fifth of the step in page faults.
template <typename Scalar>
struct TdWorkspace {
  LstmTrace<Scalar> online;
  LstmTrace<Scalar> target;
  MatrixX<Scalar> next_target_q;  // A x (T B)
  MatrixX<Scalar> next_online_q;  // double DQN only
  MatrixX<Scalar> d_outputs;      // H x ((T + 1) B)
};

// Loss and gradient (added to `grads`, which the caller zeroes) of the online network. No gradient
// flows into the burn-in.
template <typename Scalar>
TdResult td_loss_and_gradient(const LstmQParameters<Scalar>& online, const LstmQParameters<Scalar>& target,
                              const SequenceBatch<Scalar>& batch, const TdOptions& options,
                              LstmQParameters<Scalar>* grads, TdWorkspace<Scalar>* workspace = nullptr);

// Sequences [first, first + count) of `batch` as a batch of their own, into `slice` (its memory
// reused). Throws std::invalid_argument for a range outside the batch.
template <typename Scalar>
void sequence_slice(const SequenceBatch<Scalar>& batch, int first, int count, SequenceBatch<Scalar>* slice);

// The buffers of each slice of a sliced learning step.
template <typename Scalar>
struct SlicedTdWorkspace {
  struct Part {
    SequenceBatch<Scalar> batch;
    TdWorkspace<Scalar> workspace;
    LstmQParameters<Scalar> grads;
    TdResult result;
  };
  std::vector<Part> parts;
  // The threads of the learning steps, kept from one step to the next (made on first use with more
  // than one thread; shared by copies of the workspace, which must not step at the same time).
  std::shared_ptr<WorkerPool> pool;
};

// td_loss_and_gradient with the batch's sequences cut into `slices` consecutive groups (sizes
// differing by at most one; slices in 1..batch): each group's forward and backward pass runs on its
// own, up to `threads` at a time, and the groups' gradients and losses are added to `grads` and the
// result in group order. The sum differs from the whole batch's in float rounding only; it depends on
// `slices` and never on `threads`. With one slice it is td_loss_and_gradient, bit for bit.
template <typename Scalar>
TdResult td_loss_and_gradient_sliced(const LstmQParameters<Scalar>& online,
                                     const LstmQParameters<Scalar>& target,
                                     const SequenceBatch<Scalar>& batch, const TdOptions& options, int slices,
                                     int threads, LstmQParameters<Scalar>* grads,
                                     SlicedTdWorkspace<Scalar>* workspace = nullptr);

// The same loss without the gradient (finite-difference tests). The gradient stops at the burn-in
// (its state is an input, as in R2D2), so the burn-in runs with `burn_in_online` (default: online).
template <typename Scalar>
double td_loss(const LstmQParameters<Scalar>& online, const LstmQParameters<Scalar>& target,
               const SequenceBatch<Scalar>& batch, const TdOptions& options,
               const LstmQParameters<Scalar>* burn_in_online = nullptr);

}  // namespace cambench::drqn
