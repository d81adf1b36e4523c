// GCC 12 warns "may be used uninitialized" inside Eigen's AVX-512 packet code (Eigen/src/Core/arch/
// AVX512/PacketMath.h) instantiated by these float products; the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/drqn/lstm_q_network.h"

#include <cmath>

#include "cambench/base/random.h"

namespace cambench::drqn {

namespace {

template <typename Derived>
auto sigmoid(const Eigen::ArrayBase<Derived>& x) {
  return x.logistic();
}

// Gate activations in place on a 4H x N block: i, f, o sigmoid, g tanh.
template <typename Block>
void activate_gates(Block&& g, Eigen::Index hidden) {
  g.topRows(2 * hidden).array() = sigmoid(g.topRows(2 * hidden).array());
  g.middleRows(2 * hidden, hidden).array() = g.middleRows(2 * hidden, hidden).array().tanh();
  g.bottomRows(hidden).array() = sigmoid(g.bottomRows(hidden).array());
}

}  // namespace

template <typename Scalar>
LstmQParameters<Scalar> LstmQParameters<Scalar>::zeros(int input_size, int hidden_size, int action_count) {
  const Eigen::Index g = 4 * static_cast<Eigen::Index>(hidden_size);
  return {MatrixX<Scalar>::Zero(g, input_size),
          MatrixX<Scalar>::Zero(g, hidden_size),
          VectorX<Scalar>::Zero(g),
          VectorX<Scalar>::Zero(g),
          MatrixX<Scalar>::Zero(action_count, hidden_size),
          VectorX<Scalar>::Zero(action_count)};
}

template <typename Scalar>
LstmQParameters<Scalar> LstmQParameters<Scalar>::initial(int input_size, int hidden_size, int action_count,
                                                         std::uint64_t seed) {
  LstmQParameters p = zeros(input_size, hidden_size, action_count);
  Random random(seed);
  const double bound = 1.0 / std::sqrt(static_cast<double>(hidden_size));
  for (View v : p.views()) {
    for (Eigen::Index k = 0; k < v.rows * v.cols; ++k) {
      v.data[k] = static_cast<Scalar>(bound * (2.0 * random.uniform() - 1.0));
    }
  }
  return p;
}

template <typename Scalar>
std::size_t LstmQParameters<Scalar>::size() const {
  return static_cast<std::size_t>(weight_ih.size() + weight_hh.size() + bias_ih.size() + bias_hh.size() +
                                  head_weight.size() + head_bias.size());
}

template <typename Scalar>
std::vector<typename LstmQParameters<Scalar>::View> LstmQParameters<Scalar>::views() {
  return {{"lstm.weight_ih_l0", weight_ih.data(), weight_ih.rows(), weight_ih.cols(), true},
          {"lstm.weight_hh_l0", weight_hh.data(), weight_hh.rows(), weight_hh.cols(), true},
          {"lstm.bias_ih_l0", bias_ih.data(), bias_ih.rows(), 1, false},
          {"lstm.bias_hh_l0", bias_hh.data(), bias_hh.rows(), 1, false},
          {"head.weight", head_weight.data(), head_weight.rows(), head_weight.cols(), true},
          {"head.bias", head_bias.data(), head_bias.rows(), 1, false}};
}

template <typename Scalar>
std::vector<const Scalar*> LstmQParameters<Scalar>::data() const {
  return {weight_ih.data(), weight_hh.data(),   bias_ih.data(),
          bias_hh.data(),   head_weight.data(), head_bias.data()};
}

template <typename Scalar>
void LstmQParameters<Scalar>::set_zero() {
  weight_ih.setZero();
  weight_hh.setZero();
  bias_ih.setZero();
  bias_hh.setZero();
  head_weight.setZero();
  head_bias.setZero();
}

template <typename Scalar>
void LstmQParameters<Scalar>::add(const LstmQParameters& other) {
  weight_ih += other.weight_ih;
  weight_hh += other.weight_hh;
  bias_ih += other.bias_ih;
  bias_hh += other.bias_hh;
  head_weight += other.head_weight;
  head_bias += other.head_bias;
}

template <typename Scalar>
void lstm_forward(const LstmQParameters<Scalar>& p, const MatrixX<Scalar>& inputs, int steps,
                  const LstmState<Scalar>& initial, LstmTrace<Scalar>* trace) {
  const Eigen::Index hidden = p.hidden_size();
  const Eigen::Index batch = initial.h.cols();
  const Eigen::Index n = static_cast<Eigen::Index>(steps) * batch;
  trace->steps = steps;
  trace->batch = static_cast<int>(batch);
  // The input part of every step at once (one large product), then the recurrence step by step.
  trace->gates.noalias() = p.weight_ih * inputs;
  trace->gates.colwise() += p.bias_ih + p.bias_hh;
  trace->h.resize(hidden, n + batch);
  trace->c.resize(hidden, n + batch);
  trace->tanh_c.resize(hidden, n);
  trace->h.leftCols(batch) = initial.h;
  trace->c.leftCols(batch) = initial.c;
  for (Eigen::Index t = 0; t < steps; ++t) {
    const Eigen::Index col = t * batch;
    auto g = trace->gates.middleCols(col, batch);
    g.noalias() += p.weight_hh * trace->h.middleCols(col, batch);
    activate_gates(g, hidden);
    auto c_next = trace->c.middleCols(col + batch, batch);
    c_next.array() = g.middleRows(hidden, hidden).array() * trace->c.middleCols(col, batch).array() +
                     g.topRows(hidden).array() * g.middleRows(2 * hidden, hidden).array();
    auto tc = trace->tanh_c.middleCols(col, batch);
    tc.array() = c_next.array().tanh();
    trace->h.middleCols(col + batch, batch).array() = g.bottomRows(hidden).array() * tc.array();
  }
}

template <typename Scalar>
void lstm_step(const LstmQParameters<Scalar>& p, const MatrixX<Scalar>& input, LstmState<Scalar>* state) {
  const Eigen::Index hidden = p.hidden_size();
  MatrixX<Scalar> g = p.weight_ih * input;
  g.noalias() += p.weight_hh * state->h;
  g.colwise() += p.bias_ih + p.bias_hh;
  activate_gates(g, hidden);
  state->c.array() = g.middleRows(hidden, hidden).array() * state->c.array() +
                     g.topRows(hidden).array() * g.middleRows(2 * hidden, hidden).array();
  state->h.array() = g.bottomRows(hidden).array() * state->c.array().tanh();
}

template <typename Scalar>
void head_forward(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden,
                  MatrixX<Scalar>* q) {
  q->noalias() = p.head_weight * hidden;
  q->colwise() += p.head_bias;
}

template <typename Scalar>
void lstm_backward(const LstmQParameters<Scalar>& p, const MatrixX<Scalar>& inputs,
                   const LstmTrace<Scalar>& trace, const MatrixX<Scalar>& d_outputs,
                   LstmQParameters<Scalar>* grads) {
  const Eigen::Index hidden = p.hidden_size();
  const Eigen::Index batch = trace.batch;
  const Eigen::Index n = static_cast<Eigen::Index>(trace.steps) * batch;
  MatrixX<Scalar>& d_gates = trace.d_gates;
  d_gates.resize(4 * hidden, n);
  MatrixX<Scalar> dh_next = MatrixX<Scalar>::Zero(hidden, batch);
  MatrixX<Scalar> dc_next = MatrixX<Scalar>::Zero(hidden, batch);
  MatrixX<Scalar> dh(hidden, batch);
  MatrixX<Scalar> dc(hidden, batch);
  for (Eigen::Index t = trace.steps - 1; t >= 0; --t) {
    const Eigen::Index col = t * batch;
    const auto g = trace.gates.middleCols(col, batch);
    const auto i = g.topRows(hidden).array();
    const auto f = g.middleRows(hidden, hidden).array();
    const auto gg = g.middleRows(2 * hidden, hidden).array();
    const auto o = g.bottomRows(hidden).array();
    const auto tc = trace.tanh_c.middleCols(col, batch).array();
    const auto c_prev = trace.c.middleCols(col, batch).array();
    dh = d_outputs.middleCols(col, batch) + dh_next;
    dc.array() = dh.array() * o * (Scalar(1) - tc * tc) + dc_next.array();
    auto dg = d_gates.middleCols(col, batch);
    dg.topRows(hidden).array() = dc.array() * gg * i * (Scalar(1) - i);
    dg.middleRows(hidden, hidden).array() = dc.array() * c_prev * f * (Scalar(1) - f);
    dg.middleRows(2 * hidden, hidden).array() = dc.array() * i * (Scalar(1) - gg * gg);
    dg.bottomRows(hidden).array() = dh.array() * tc * o * (Scalar(1) - o);
    dc_next.array() = dc.array() * f;
    if (t > 0) dh_next.noalias() = p.weight_hh.transpose() * dg;
  }
  grads->weight_ih.noalias() += d_gates * inputs.transpose();
  grads->weight_hh.noalias() += d_gates * trace.h.leftCols(n).transpose();
  const VectorX<Scalar> d_bias = d_gates.rowwise().sum();
  grads->bias_ih += d_bias;
  grads->bias_hh += d_bias;
}

template <typename Scalar>
MatrixX<Scalar> head_backward(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden,
                              const MatrixX<Scalar>& d_q, LstmQParameters<Scalar>* grads) {
  grads->head_weight.noalias() += d_q * hidden.transpose();
  grads->head_bias += d_q.rowwise().sum();
  return p.head_weight.transpose() * d_q;
}

template <typename Scalar>
void head_backward_selected(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden,
                            const std::vector<int>& action, const VectorX<Scalar>& d_q,
                            LstmQParameters<Scalar>* grads, MatrixX<Scalar>* d_hidden) {
  for (Eigen::Index k = 0; k < hidden.cols(); ++k) {
    const int a = action[static_cast<std::size_t>(k)];
    if (a < 0) {
      d_hidden->col(k).setZero();
      continue;
    }
    grads->head_weight.row(a) += d_q[k] * hidden.col(k).transpose();
    grads->head_bias[a] += d_q[k];
    d_hidden->col(k) = d_q[k] * p.head_weight.row(a).transpose();
  }
}

template <typename Scalar>
Adam<Scalar>::Adam(const LstmQParameters<Scalar>& like, Options options)
    : options_(options),
      m_(LstmQParameters<Scalar>::zeros(like.input_size(), like.hidden_size(), like.action_count())),
      v_(m_) {}

template <typename Scalar>
void Adam<Scalar>::step(const LstmQParameters<Scalar>& grads, LstmQParameters<Scalar>* params) {
  ++steps_;
  const double bias1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double bias2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  const auto step_size = static_cast<Scalar>(options_.learning_rate / bias1);
  const auto sqrt_bias2 = static_cast<Scalar>(std::sqrt(bias2));
  const auto b1 = static_cast<Scalar>(options_.beta1);
  const auto b2 = static_cast<Scalar>(options_.beta2);
  const auto eps = static_cast<Scalar>(options_.epsilon);
  const std::vector<const Scalar*> g = grads.data();
  std::vector<typename LstmQParameters<Scalar>::View> p = params->views();
  std::vector<typename LstmQParameters<Scalar>::View> m = m_.views();
  std::vector<typename LstmQParameters<Scalar>::View> v = v_.views();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Eigen::Index n = p[k].rows * p[k].cols;
    using Array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;
    Eigen::Map<const Array> gk(g[k], n);
    Eigen::Map<Array> mk(m[k].data, n);
    Eigen::Map<Array> vk(v[k].data, n);
    Eigen::Map<Array> pk(p[k].data, n);
    mk = b1 * mk + (Scalar(1) - b1) * gk;
    vk = b2 * vk + (Scalar(1) - b2) * gk * gk;
    pk -= step_size * mk / (vk.sqrt() / sqrt_bias2 + eps);
  }
}

template <typename Scalar>
void soft_update(const LstmQParameters<Scalar>& online, double tau, LstmQParameters<Scalar>* target) {
  const auto a = static_cast<Scalar>(tau);
  const auto b = static_cast<Scalar>(1.0 - tau);
  target->weight_ih = a * online.weight_ih + b * target->weight_ih;
  target->weight_hh = a * online.weight_hh + b * target->weight_hh;
  target->bias_ih = a * online.bias_ih + b * target->bias_ih;
  target->bias_hh = a * online.bias_hh + b * target->bias_hh;
  target->head_weight = a * online.head_weight + b * target->head_weight;
  target->head_bias = a * online.head_bias + b * target->head_bias;
}

template <typename Scalar>
double clip_gradient_norm(double max_norm, LstmQParameters<Scalar>* grads) {
  double sum = 0.0;
  for (auto v : grads->views()) {
    sum += Eigen::Map<const VectorX<Scalar>>(v.data, v.rows * v.cols).template cast<double>().squaredNorm();
  }
  const double norm = std::sqrt(sum);
  if (max_norm > 0.0 && norm > max_norm) {
    // torch: clip_coef = max_norm / (total_norm + 1e-6)
    const auto scale = static_cast<Scalar>(max_norm / (norm + 1e-6));
    for (auto v : grads->views()) Eigen::Map<VectorX<Scalar>>(v.data, v.rows * v.cols) *= scale;
  }
  return norm;
}

#define CAMBENCH_DRQN_INSTANTIATE(S)                                                                       \
  template struct LstmQParameters<S>;                                                                      \
  template void lstm_forward<S>(const LstmQParameters<S>&, const MatrixX<S>&, int, const LstmState<S>&,    \
                                LstmTrace<S>*);                                                            \
  template void lstm_step<S>(const LstmQParameters<S>&, const MatrixX<S>&, LstmState<S>*);                 \
  template void head_forward<S>(const LstmQParameters<S>&, const ConstMatrixRef<S>&, MatrixX<S>*);         \
  template void lstm_backward<S>(const LstmQParameters<S>&, const MatrixX<S>&, const LstmTrace<S>&,        \
                                 const MatrixX<S>&, LstmQParameters<S>*);                                  \
  template MatrixX<S> head_backward<S>(const LstmQParameters<S>&, const ConstMatrixRef<S>&,                \
                                       const MatrixX<S>&, LstmQParameters<S>*);                            \
  template void head_backward_selected<S>(const LstmQParameters<S>&, const ConstMatrixRef<S>&,             \
                                          const std::vector<int>&, const VectorX<S>&, LstmQParameters<S>*, \
                                          MatrixX<S>*);                                                    \
  template class Adam<S>;                                                                                  \
  template void soft_update<S>(const LstmQParameters<S>&, double, LstmQParameters<S>*);                    \
  template double clip_gradient_norm<S>(double, LstmQParameters<S>*);

CAMBENCH_DRQN_INSTANTIATE(float)
CAMBENCH_DRQN_INSTANTIATE(double)

#undef CAMBENCH_DRQN_INSTANTIATE

}  // namespace cambench::drqn
