// GCC 12 warns "may be used uninitialized" inside Eigen's AVX-512 packet code (Eigen/src/Core/arch/
// AVX512/PacketMath.h) instantiated by these float products; the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/drqn/td_learning.h"

#include <algorithm>
#include <cmath>

namespace cambench::drqn {

namespace {

template <typename Scalar>
LstmState<Scalar> burned_in_state(const LstmQParameters<Scalar>& p, const SequenceBatch<Scalar>& b) {
  LstmState<Scalar> state = b.initial;
  const Eigen::Index batch = b.batch;
  for (int k = 0; k < b.burn_in; ++k) {
    const LstmState<Scalar> before = state;
    lstm_step(p, MatrixX<Scalar>(b.burn_in_inputs.middleCols(k * batch, batch)), &state);
    for (Eigen::Index j = 0; j < batch; ++j) {
      if (b.burn_in_valid[static_cast<std::size_t>(k * batch + j)]) continue;
      state.h.col(j) = before.h.col(j);
      state.c.col(j) = before.c.col(j);
    }
  }
  return state;
}

struct Targets {
  std::vector<double> y;
  std::vector<int> actions;  // -1 where the transition is padding
  int transitions = 0;
};

// y_t = r_t + gamma (1 - terminal_t) min(Q_target(h_{t+1}, a*), q_max), a* the target's (or, double
// DQN, the online network's) greedy action at t + 1.
template <typename Scalar>
Targets td_targets(const LstmQParameters<Scalar>& online, const LstmQParameters<Scalar>& target,
                   const SequenceBatch<Scalar>& b, const TdOptions& options, TdWorkspace<Scalar>* w) {
  const Eigen::Index n = static_cast<Eigen::Index>(b.steps) * b.batch;
  lstm_forward(target, b.inputs, b.steps + 1, burned_in_state(target, b), &w->target);
  // Outputs of steps 1..T: the h blocks after the initial state's and step 0's.
  head_forward<Scalar>(target, w->target.h.rightCols(n), &w->next_target_q);
  const MatrixX<Scalar>& next_target = w->next_target_q;
  if (options.double_dqn) head_forward<Scalar>(online, w->online.h.rightCols(n), &w->next_online_q);
  const MatrixX<Scalar>& next_online = w->next_online_q;
  Targets t;
  t.y.assign(static_cast<std::size_t>(n), 0.0);
  t.actions.assign(static_cast<std::size_t>(n), -1);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto s = static_cast<std::size_t>(k);
    if (!b.valid[s]) continue;
    ++t.transitions;
    t.actions[s] = b.actions[s];
    double next = 0.0;
    if (!b.terminal[s]) {
      Eigen::Index best = 0;
      if (!options.actions.empty()) {
        // The best allowed action by the online network (double DQN) or the target, valued by the target.
        const MatrixX<Scalar>& chooser = options.double_dqn ? next_online : next_target;
        best = options.actions.front();
        for (int a : options.actions) {
          if (chooser(a, k) > chooser(best, k)) best = a;
        }
        next = static_cast<double>(next_target(best, k));
      } else if (options.double_dqn) {
        next_online.col(k).maxCoeff(&best);
        next = static_cast<double>(next_target(best, k));
      } else {
        next = static_cast<double>(next_target.col(k).maxCoeff());
      }
    }
    const double reward = static_cast<double>(b.rewards[s]);
    // The bound applies to what is bootstrapped, never to a terminal transition's 0; and min(x, +inf)
    // is x: without a bound the targets are the same bits as before it existed.
    double next_value = options.value_rescale ? value_unrescale(next) : next;
    if (!b.terminal[s]) next_value = std::min(next_value, options.q_max);
    t.y[s] = options.value_rescale ? value_rescale(reward + options.gamma * next_value)
                                   : reward + options.gamma * next_value;
  }
  return t;
}

template <typename Scalar>
double selected_q(const LstmQParameters<Scalar>& p, const LstmTrace<Scalar>& trace, Eigen::Index column,
                  int action) {
  // Column `column` of step outputs (steps 0..), i.e. h block column + batch.
  return static_cast<double>(p.head_weight.row(action).dot(trace.h.col(column + trace.batch)) +
                             p.head_bias[action]);
}

// The mean Huber loss of the TD errors Q(h_t, a_t) - y_t over the real transitions, and, when asked,
// its derivative with respect to each of those Q-values.
template <typename Scalar>
double huber_loss(const LstmQParameters<Scalar>& online, const LstmTrace<Scalar>& trace, const Targets& t,
                  double kappa, VectorX<Scalar>* d_q) {
  double loss = 0.0;
  for (std::size_t k = 0; k < t.actions.size(); ++k) {
    const int a = t.actions[k];
    if (a < 0) continue;
    const double delta = selected_q(online, trace, static_cast<Eigen::Index>(k), a) - t.y[k];
    const double abs_delta = std::abs(delta);
    loss += abs_delta <= kappa ? 0.5 * delta * delta : kappa * (abs_delta - 0.5 * kappa);
    if (d_q)
      (*d_q)[static_cast<Eigen::Index>(k)] =
          static_cast<Scalar>(std::clamp(delta, -kappa, kappa) / t.transitions);
  }
  return loss / t.transitions;
}

}  // namespace

constexpr double kRescaleEpsilon = 1e-3;

double value_rescale(double x) {
  return std::copysign(std::sqrt(std::abs(x) + 1.0) - 1.0, x) + kRescaleEpsilon * x;
}

double value_unrescale(double y) {
  const double e = kRescaleEpsilon;
  const double root = (std::sqrt(1.0 + 4.0 * e * (std::abs(y) + 1.0 + e)) - 1.0) / (2.0 * e);
  return std::copysign(root * root - 1.0, y);
}

template <typename Scalar>
TdResult td_loss_and_gradient(const LstmQParameters<Scalar>& online, const LstmQParameters<Scalar>& target,
                              const SequenceBatch<Scalar>& batch, const TdOptions& options,
                              LstmQParameters<Scalar>* grads, TdWorkspace<Scalar>* workspace) {
  const Eigen::Index n = static_cast<Eigen::Index>(batch.steps) * batch.batch;
  TdWorkspace<Scalar> local;
  TdWorkspace<Scalar>& w = workspace ? *workspace : local;
  const LstmTrace<Scalar>& trace = w.online;
  lstm_forward(online, batch.inputs, batch.steps + 1, burned_in_state(online, batch), &w.online);
  const Targets t = td_targets(online, target, batch, options, &w);
  TdResult result;
  result.transitions = t.transitions;
  if (t.transitions == 0) return result;
  VectorX<Scalar> d_q = VectorX<Scalar>::Zero(n);
  result.loss = huber_loss(online, trace, t, options.huber_delta, &d_q);
  w.d_outputs.resize(online.hidden_size(), n + batch.batch);
  w.d_outputs.rightCols(batch.batch).setZero();  // the bootstrap step has no loss
  head_backward_selected<Scalar>(online, trace.h.middleCols(batch.batch, n), t.actions, d_q, grads,
                                 &w.d_outputs);
  lstm_backward(online, batch.inputs, trace, w.d_outputs, grads);
  return result;
}

template <typename Scalar>
double td_loss(const LstmQParameters<Scalar>& online, const LstmQParameters<Scalar>& target,
               const SequenceBatch<Scalar>& batch, const TdOptions& options,
               const LstmQParameters<Scalar>* burn_in_online) {
  TdWorkspace<Scalar> w;
  lstm_forward(online, batch.inputs, batch.steps + 1,
               burned_in_state(burn_in_online ? *burn_in_online : online, batch), &w.online);
  const Targets t = td_targets(online, target, batch, options, &w);
  if (t.transitions == 0) return 0.0;
  return huber_loss<Scalar>(online, w.online, t, options.huber_delta, nullptr);
}

template TdResult td_loss_and_gradient<float>(const LstmQParameters<float>&, const LstmQParameters<float>&,
                                              const SequenceBatch<float>&, const TdOptions&,
                                              LstmQParameters<float>*, TdWorkspace<float>*);
template TdResult td_loss_and_gradient<double>(const LstmQParameters<double>&, const LstmQParameters<double>&,
                                               const SequenceBatch<double>&, const TdOptions&,
                                               LstmQParameters<double>*, TdWorkspace<double>*);
template double td_loss<float>(const LstmQParameters<float>&, const LstmQParameters<float>&,
                               const SequenceBatch<float>&, const TdOptions&, const LstmQParameters<float>*);
template double td_loss<double>(const LstmQParameters<double>&, const LstmQParameters<double>&,
                                const SequenceBatch<double>&, const TdOptions&,
                                const LstmQParameters<double>*);

}  // namespace cambench::drqn
