// The DRQN's network (design §15): one LSTM layer and a linear head to one Q-value per action, laid out
// as PyTorch's torch.nn.LSTM + torch.nn.Linear (gate order i, f, g, o) so that weights move between
// the two unchanged. Forward and backpropagation through time are written out on Eigen for a batch
// of sequences at once; float for training and acting, double for the gradient tests.
//
// Batches are column blocks: the column of sequence b at step t is t * batch + b.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace cambench::drqn {

template <typename Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

// Weights, or gradients, or Adam moments: anything shaped like the network.
template <typename Scalar>
struct LstmQParameters {
  MatrixX<Scalar> weight_ih;    // 4H x I  (lstm.weight_ih_l0)
  MatrixX<Scalar> weight_hh;    // 4H x H  (lstm.weight_hh_l0)
  VectorX<Scalar> bias_ih;      // 4H      (lstm.bias_ih_l0)
  VectorX<Scalar> bias_hh;      // 4H      (lstm.bias_hh_l0)
  MatrixX<Scalar> head_weight;  // A x H   (head.weight)
  VectorX<Scalar> head_bias;    // A       (head.bias)

  static LstmQParameters zeros(int input_size, int hidden_size, int action_count);
  // PyTorch's default initialisation, U(-1/sqrt(H), 1/sqrt(H)) for every array (for the head that
  // is what kaiming_uniform(a = sqrt 5) gives with fan-in H), from a seeded portable stream.
  static LstmQParameters initial(int input_size, int hidden_size, int action_count, std::uint64_t seed);

  int input_size() const { return static_cast<int>(weight_ih.cols()); }
  int hidden_size() const { return static_cast<int>(weight_hh.cols()); }
  int action_count() const { return static_cast<int>(head_weight.rows()); }
  std::size_t size() const;  // number of scalars

  // The six arrays in state_dict order with their PyTorch names, for generic loops (Adam, soft
  // updates, files). Each entry views the array's storage (column-major).
  struct View {
    const char* name;
    Scalar* data;
    Eigen::Index rows;
    Eigen::Index cols;
    bool matrix;  // 2-D in PyTorch (the weights); the biases are 1-D
  };
  std::vector<View> views();
  std::vector<const Scalar*> data() const;

  template <typename Other>
  LstmQParameters<Other> cast() const {
    return {weight_ih.template cast<Other>(),   weight_hh.template cast<Other>(),
            bias_ih.template cast<Other>(),     bias_hh.template cast<Other>(),
            head_weight.template cast<Other>(), head_bias.template cast<Other>()};
  }
  void set_zero();
  void add(const LstmQParameters& other);  // element by element; the shapes must be the same
};

// The recurrent state of a batch: H x B each.
template <typename Scalar>
struct LstmState {
  MatrixX<Scalar> h;
  MatrixX<Scalar> c;
  static LstmState zeros(int hidden_size, int batch) {
    return {MatrixX<Scalar>::Zero(hidden_size, batch), MatrixX<Scalar>::Zero(hidden_size, batch)};
  }
};

// What the forward pass keeps for backpropagation.
template <typename Scalar>
struct LstmTrace {
  int steps = 0;
  int batch = 0;
  MatrixX<Scalar> gates;            // 4H x (T B), after their activations (i, f, o sigmoid; g tanh)
  MatrixX<Scalar> h;                // H x ((T + 1) B): the initial state's block first
  MatrixX<Scalar> c;                // H x ((T + 1) B)
  MatrixX<Scalar> tanh_c;           // H x (T B)
  mutable MatrixX<Scalar> d_gates;  // lstm_backward's scratch, kept to reuse its memory
  // The hidden outputs of steps 0..T-1 (a view of h without its first block).
  auto outputs() const { return h.rightCols(static_cast<Eigen::Index>(steps) * batch); }
};

// Runs the LSTM over `inputs` (I x (T B)) from `initial`; fills `trace` for backward().
template <typename Scalar>
void lstm_forward(const LstmQParameters<Scalar>& p, const MatrixX<Scalar>& inputs, int steps,
                  const LstmState<Scalar>& initial, LstmTrace<Scalar>* trace);

// Advances `state` by one step per column of `input` (I x B) without keeping a trace (acting,
// burn-in): the same arithmetic as lstm_forward.
template <typename Scalar>
void lstm_step(const LstmQParameters<Scalar>& p, const MatrixX<Scalar>& input, LstmState<Scalar>* state);

template <typename Scalar>
using ConstMatrixRef = Eigen::Ref<const MatrixX<Scalar>>;

// Q-values of hidden outputs (H x N) into `q` (A x N; its memory reused when the size is the same).
template <typename Scalar>
void head_forward(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden, MatrixX<Scalar>* q);
template <typename Scalar>
MatrixX<Scalar> head_forward(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden) {
  MatrixX<Scalar> q;
  head_forward(p, hidden, &q);
  return q;
}

// Backpropagation through time. `d_outputs` is dLoss/dh_t for every step (H x (T B)); adds the
// gradients of the LSTM's four arrays to `grads` (the head's are the caller's: see head_backward).
template <typename Scalar>
void lstm_backward(const LstmQParameters<Scalar>& p, const MatrixX<Scalar>& inputs,
                   const LstmTrace<Scalar>& trace, const MatrixX<Scalar>& d_outputs,
                   LstmQParameters<Scalar>* grads);

// The head's backward pass for a loss on all Q-values (dLoss/dQ, A x N): adds to grads' head arrays
// and returns dLoss/dhidden (H x N).
template <typename Scalar>
MatrixX<Scalar> head_backward(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden,
                              const MatrixX<Scalar>& d_q, LstmQParameters<Scalar>* grads);

// The same for a loss on one Q-value per column (the taken action's): d_q[n] = dLoss/dQ(action[n], n),
// action < 0 for a column without loss. Touches only the rows of the actions taken; writes
// dLoss/dhidden into the first N columns of `d_hidden` (H x >= N).
template <typename Scalar>
void head_backward_selected(const LstmQParameters<Scalar>& p, const ConstMatrixRef<Scalar>& hidden,
                            const std::vector<int>& action, const VectorX<Scalar>& d_q,
                            LstmQParameters<Scalar>* grads, MatrixX<Scalar>* d_hidden);

// Adam as torch.optim.Adam (no weight decay, no amsgrad): bias-corrected moments.
template <typename Scalar>
class Adam {
 public:
  struct Options {
    double learning_rate = 1e-4;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double epsilon = 1e-8;
  };
  Adam(const LstmQParameters<Scalar>& like, Options options);
  void step(const LstmQParameters<Scalar>& grads, LstmQParameters<Scalar>* params);
  long long steps() const { return steps_; }

 private:
  Options options_;
  LstmQParameters<Scalar> m_;
  LstmQParameters<Scalar> v_;
  long long steps_ = 0;
};

// target <- tau * online + (1 - tau) * target.
template <typename Scalar>
void soft_update(const LstmQParameters<Scalar>& online, double tau, LstmQParameters<Scalar>* target);

// Euclidean norm over every array; scales the gradients down to max_norm when above it (as
// torch.nn.utils.clip_grad_norm_). Returns the norm before clipping.
template <typename Scalar>
double clip_gradient_norm(double max_norm, LstmQParameters<Scalar>* grads);

}  // namespace cambench::drqn
