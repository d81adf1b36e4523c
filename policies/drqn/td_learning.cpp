// GCC 12 warns "may be used uninitialized" inside Eigen's AVX-512 packet code (Eigen/src/Core/arch/
// AVX512/PacketMath.h) instantiated by these float products; the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/drqn/td_learning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cambench/base/parallel.h"

namespace cambench::drqn {

bool TdOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (!(gamma >= 0.0 && gamma <= 1.0)) return fail("gamma: must be in [0, 1]");
  if (!(huber_delta > 0.0 && std::isfinite(huber_delta)))
    return fail("huber_delta: must be positive and finite");
  if (std::isnan(q_max)) return fail("q_max: must be a number");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    if (actions[k] < 0 || (k > 0 && actions[k] <= actions[k - 1]))
      return fail("actions: must be distinct non-negative indices in increasing order");
  }
  return true;
}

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
                  double kappa, int normaliser, VectorX<Scalar>* d_q) {
  double loss = 0.0;
  for (std::size_t k = 0; k < t.actions.size(); ++k) {
    const int a = t.actions[k];
    if (a < 0) continue;
    const double delta = selected_q(online, trace, static_cast<Eigen::Index>(k), a) - t.y[k];
    const double abs_delta = std::abs(delta);
    loss += abs_delta <= kappa ? 0.5 * delta * delta : kappa * (abs_delta - 0.5 * kappa);
    if (d_q)
      (*d_q)[static_cast<Eigen::Index>(k)] =
          static_cast<Scalar>(std::clamp(delta, -kappa, kappa) / normaliser);
  }
  return loss / normaliser;
}

// td_loss_and_gradient with the mean taken over `normaliser` transitions (0: the batch's own), so that
// slices of one batch add up to the whole batch's loss and gradient.
template <typename Scalar>
TdResult loss_and_gradient(const LstmQParameters<Scalar>& online, const LstmQParameters<Scalar>& target,
                           const SequenceBatch<Scalar>& batch, const TdOptions& options, int normaliser,
                           LstmQParameters<Scalar>* grads, TdWorkspace<Scalar>& w) {
  const Eigen::Index n = static_cast<Eigen::Index>(batch.steps) * batch.batch;
  const LstmTrace<Scalar>& trace = w.online;
  lstm_forward(online, batch.inputs, batch.steps + 1, burned_in_state(online, batch), &w.online);
  const Targets t = td_targets(online, target, batch, options, &w);
  TdResult result;
  result.transitions = t.transitions;
  if (t.transitions == 0) return result;
  VectorX<Scalar> d_q = VectorX<Scalar>::Zero(n);
  result.loss =
      huber_loss(online, trace, t, options.huber_delta, normaliser > 0 ? normaliser : t.transitions, &d_q);
  w.d_outputs.resize(online.hidden_size(), n + batch.batch);
  w.d_outputs.rightCols(batch.batch).setZero();  // the bootstrap step has no loss
  head_backward_selected<Scalar>(online, trace.h.middleCols(batch.batch, n), t.actions, d_q, grads,
                                 &w.d_outputs);
  lstm_backward(online, batch.inputs, trace, w.d_outputs, grads);
  return result;
}

// The columns of sequences [first, first + count) of every step block of a batch-major matrix (into
// `out`, whose memory is reused when the size is the same).
template <typename Scalar>
void sequence_columns(const MatrixX<Scalar>& m, int batch, int first, int count, MatrixX<Scalar>* out) {
  const Eigen::Index blocks = m.cols() / batch;
  out->resize(m.rows(), blocks * count);
  for (Eigen::Index k = 0; k < blocks; ++k)
    out->middleCols(k * count, count) = m.middleCols(k * batch + first, count);
}

template <typename T>
void sequence_entries(const std::vector<T>& v, int batch, int first, int count, std::vector<T>* out) {
  out->clear();
  for (std::size_t k = 0; k < v.size(); k += static_cast<std::size_t>(batch)) {
    out->insert(out->end(), v.begin() + static_cast<std::ptrdiff_t>(k) + first,
                v.begin() + static_cast<std::ptrdiff_t>(k) + first + count);
  }
}

template <typename Scalar>
bool same_shape(const LstmQParameters<Scalar>& a, const LstmQParameters<Scalar>& b) {
  return a.input_size() == b.input_size() && a.hidden_size() == b.hidden_size() &&
         a.action_count() == b.action_count();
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
  TdWorkspace<Scalar> local;
  return loss_and_gradient(online, target, batch, options, 0, grads, workspace ? *workspace : local);
}

template <typename Scalar>
void sequence_slice(const SequenceBatch<Scalar>& b, int first, int count, SequenceBatch<Scalar>* s) {
  if (first < 0 || count < 1 || first + count > b.batch) {
    throw std::invalid_argument("sequence_slice: sequences " + std::to_string(first) + ".." +
                                std::to_string(first + count - 1) + " are not in a batch of " +
                                std::to_string(b.batch));
  }
  s->batch = count;
  s->steps = b.steps;
  s->burn_in = b.burn_in;
  s->initial.h = b.initial.h.middleCols(first, count);
  s->initial.c = b.initial.c.middleCols(first, count);
  sequence_columns(b.burn_in_inputs, b.batch, first, count, &s->burn_in_inputs);
  sequence_entries(b.burn_in_valid, b.batch, first, count, &s->burn_in_valid);
  sequence_columns(b.inputs, b.batch, first, count, &s->inputs);
  sequence_entries(b.actions, b.batch, first, count, &s->actions);
  sequence_entries(b.rewards, b.batch, first, count, &s->rewards);
  sequence_entries(b.terminal, b.batch, first, count, &s->terminal);
  sequence_entries(b.valid, b.batch, first, count, &s->valid);
}

template <typename Scalar>
TdResult td_loss_and_gradient_sliced(const LstmQParameters<Scalar>& online,
                                     const LstmQParameters<Scalar>& target,
                                     const SequenceBatch<Scalar>& batch, const TdOptions& options, int slices,
                                     int threads, LstmQParameters<Scalar>* grads,
                                     SlicedTdWorkspace<Scalar>* workspace) {
  if (slices < 1 || slices > batch.batch) throw std::invalid_argument("td loss: slices must be in 1..batch");
  SlicedTdWorkspace<Scalar> local;
  SlicedTdWorkspace<Scalar>& w = workspace ? *workspace : local;
  w.parts.resize(static_cast<std::size_t>(slices));
  if (slices == 1) return loss_and_gradient(online, target, batch, options, 0, grads, w.parts[0].workspace);
  int normaliser = 0;
  for (char v : batch.valid) normaliser += v ? 1 : 0;
  TdResult total;
  if (normaliser == 0) return total;
  // Slice k holds sequences [first_k, first_k + count_k): the first (B mod S) one sequence more.
  const int base = batch.batch / slices;
  const int extra = batch.batch % slices;
  const auto work = [&](std::size_t k) {
    const int index = static_cast<int>(k);
    const int first = index * base + std::min(index, extra);
    const int count = base + (index < extra ? 1 : 0);
    auto& part = w.parts[k];
    sequence_slice(batch, first, count, &part.batch);
    if (same_shape(part.grads, online)) {
      part.grads.set_zero();  // the memory of the last step (allocating it anew costs page faults)
    } else {
      part.grads =
          LstmQParameters<Scalar>::zeros(online.input_size(), online.hidden_size(), online.action_count());
    }
    part.result =
        loss_and_gradient(online, target, part.batch, options, normaliser, &part.grads, part.workspace);
  };
  if (threads <= 1) {
    for (std::size_t k = 0; k < w.parts.size(); ++k) work(k);
  } else {
    const int wanted = std::min(threads, slices);
    if (!w.pool || w.pool->threads() != wanted) w.pool = std::make_shared<WorkerPool>(wanted);
    w.pool->run(w.parts.size(), work);
  }
  // In slice order, whatever thread computed which.
  for (const auto& part : w.parts) {
    grads->add(part.grads);
    total.loss += part.result.loss;
    total.transitions += part.result.transitions;
  }
  return total;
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
  return huber_loss<Scalar>(online, w.online, t, options.huber_delta, t.transitions, nullptr);
}

template TdResult td_loss_and_gradient<float>(const LstmQParameters<float>&, const LstmQParameters<float>&,
                                              const SequenceBatch<float>&, const TdOptions&,
                                              LstmQParameters<float>*, TdWorkspace<float>*);
template TdResult td_loss_and_gradient<double>(const LstmQParameters<double>&, const LstmQParameters<double>&,
                                               const SequenceBatch<double>&, const TdOptions&,
                                               LstmQParameters<double>*, TdWorkspace<double>*);
template TdResult td_loss_and_gradient_sliced<float>(const LstmQParameters<float>&,
                                                     const LstmQParameters<float>&,
                                                     const SequenceBatch<float>&, const TdOptions&, int, int,
                                                     LstmQParameters<float>*, SlicedTdWorkspace<float>*);
template TdResult td_loss_and_gradient_sliced<double>(const LstmQParameters<double>&,
                                                      const LstmQParameters<double>&,
                                                      const SequenceBatch<double>&, const TdOptions&, int,
                                                      int, LstmQParameters<double>*,
                                                      SlicedTdWorkspace<double>*);
template void sequence_slice<float>(const SequenceBatch<float>&, int, int, SequenceBatch<float>*);
template void sequence_slice<double>(const SequenceBatch<double>&, int, int, SequenceBatch<double>*);
template double td_loss<float>(const LstmQParameters<float>&, const LstmQParameters<float>&,
                               const SequenceBatch<float>&, const TdOptions&, const LstmQParameters<float>*);
template double td_loss<double>(const LstmQParameters<double>&, const LstmQParameters<double>&,
                                const SequenceBatch<double>&, const TdOptions&,
                                const LstmQParameters<double>*);

}  // namespace cambench::drqn
