// The DRQN network's hand-written backpropagation against central finite differences in double, for
// every parameter, and the optimiser and target updates against their formulas.
// GCC 12 warns "may be used uninitialized" inside Eigen's AVX-512 packet code (Eigen/src/Core/arch/
// AVX512/PacketMath.h) instantiated by these float products; the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/drqn/lstm_q_network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cambench/base/random.h"
#include "cambench/drqn/td_learning.h"

namespace cambench::drqn {
namespace {

constexpr int kInput = 5;
constexpr int kHidden = 4;
constexpr int kActions = 7;

// A batch exercising everything the loss handles: burn-in with steps before the episode's start, a
// stored initial state, terminal transitions and padding.
SequenceBatch<double> random_batch(int batch, int steps, int burn_in, std::uint64_t seed) {
  Random r(seed);
  SequenceBatch<double> b;
  b.batch = batch;
  b.steps = steps;
  b.burn_in = burn_in;
  b.initial = LstmState<double>::zeros(kHidden, batch);
  for (Eigen::Index k = 0; k < b.initial.h.size(); ++k) {
    b.initial.h.data()[k] = 0.5 * r.normal();
    b.initial.c.data()[k] = r.normal();
  }
  b.burn_in_inputs = MatrixX<double>(kInput, burn_in * batch);
  for (Eigen::Index k = 0; k < b.burn_in_inputs.size(); ++k) b.burn_in_inputs.data()[k] = r.normal();
  for (int k = 0; k < burn_in * batch; ++k) b.burn_in_valid.push_back(k >= batch || k % 2 == 1 ? 1 : 0);
  b.inputs = MatrixX<double>(kInput, (steps + 1) * batch);
  for (Eigen::Index k = 0; k < b.inputs.size(); ++k) b.inputs.data()[k] = r.normal();
  for (int t = 0; t < steps; ++t) {
    for (int j = 0; j < batch; ++j) {
      b.actions.push_back(static_cast<int>(r.next_u64() % kActions));
      b.rewards.push_back(2.0 * r.normal());
      // Sequence 0 ends one step early (then padding), sequence 1 at its last step.
      const bool end0 = j == 0 && t == steps - 2;
      const bool end1 = j == 1 && t == steps - 1;
      b.terminal.push_back(end0 || end1 ? 1 : 0);
      b.valid.push_back(j == 0 && t == steps - 1 ? 0 : 1);
    }
  }
  return b;
}

LstmQParameters<double> random_parameters(std::uint64_t seed) {
  return LstmQParameters<double>::initial(kInput, kHidden, kActions, seed);
}

// Relative error; below 1e-6 (a loss of order 1) the difference itself must be under 1e-12.
double relative_error(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-6});
}

template <typename Loss>
void expect_gradient_matches(LstmQParameters<double> p, const LstmQParameters<double>& grads, Loss loss) {
  LstmQParameters<double> g = grads;
  auto pv = p.views();
  auto gv = g.views();
  int checked = 0;
  double worst = 0.0;
  for (std::size_t a = 0; a < pv.size(); ++a) {
    for (Eigen::Index k = 0; k < pv[a].rows * pv[a].cols; ++k) {
      const double saved = pv[a].data[k];
      // Five-point central difference: truncation O(h^4), so h can be large enough that rounding
      // stays far below the tolerance.
      const double h = 1e-3 * std::max(1.0, std::abs(saved));
      const auto at = [&](double x) {
        pv[a].data[k] = x;
        return loss(p);
      };
      const double numeric =
          (-at(saved + 2 * h) + 8 * at(saved + h) - 8 * at(saved - h) + at(saved - 2 * h)) / (12 * h);
      pv[a].data[k] = saved;
      const double err = relative_error(gv[a].data[k], numeric);
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-6) << pv[a].name << "[" << k << "]: analytic " << gv[a].data[k] << ", numeric "
                           << numeric;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(p.size()));
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

class TdGradientTest : public ::testing::TestWithParam<bool> {};

// The TD loss's gradient with `options` against finite differences of td_loss.
void expect_td_gradient_matches(const LstmQParameters<double>& online, const LstmQParameters<double>& target,
                                const SequenceBatch<double>& batch, const TdOptions& options) {
  LstmQParameters<double> grads = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
  const TdResult result = td_loss_and_gradient(online, target, batch, options, &grads);
  EXPECT_NEAR(result.loss, td_loss(online, target, batch, options), 1e-12);
  expect_gradient_matches(online, grads, [&](const LstmQParameters<double>& p) {
    return td_loss(p, target, batch, options, &online);
  });
}

TEST_P(TdGradientTest, EveryParameterMatchesFiniteDifferences) {
  const LstmQParameters<double> online = random_parameters(1);
  const LstmQParameters<double> target = random_parameters(2);
  const SequenceBatch<double> batch = random_batch(3, 6, 2, 3);
  TdOptions options;
  options.double_dqn = GetParam();
  options.huber_delta = 1.5;  // both branches of the Huber loss occur with these rewards
  LstmQParameters<double> grads = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
  EXPECT_EQ(td_loss_and_gradient(online, target, batch, options, &grads).transitions, 3 * 6 - 1);
  expect_td_gradient_matches(online, target, batch, options);
}

INSTANTIATE_TEST_SUITE_P(PlainAndDoubleDqn, TdGradientTest, ::testing::Bool());

double largest_difference(LstmQParameters<double> a, LstmQParameters<double> b) {
  double worst = 0.0;
  auto av = a.views();
  auto bv = b.views();
  for (std::size_t k = 0; k < av.size(); ++k) {
    const Eigen::Map<const MatrixX<double>> x(av[k].data, av[k].rows, av[k].cols);
    const Eigen::Map<const MatrixX<double>> y(bv[k].data, bv[k].rows, bv[k].cols);
    worst = std::max(worst, (x - y).norm() / std::max(1e-300, y.norm()));
  }
  return worst;
}

SequenceBatch<float> as_float(const SequenceBatch<double>& b) {
  SequenceBatch<float> f;
  f.batch = b.batch;
  f.steps = b.steps;
  f.burn_in = b.burn_in;
  f.initial = {b.initial.h.cast<float>(), b.initial.c.cast<float>()};
  f.burn_in_inputs = b.burn_in_inputs.cast<float>();
  f.burn_in_valid = b.burn_in_valid;
  f.inputs = b.inputs.cast<float>();
  f.actions = b.actions;
  f.rewards.assign(b.rewards.begin(), b.rewards.end());
  f.terminal = b.terminal;
  f.valid = b.valid;
  return f;
}

bool same_bits(LstmQParameters<double> a, LstmQParameters<double> b) {
  auto av = a.views();
  auto bv = b.views();
  for (std::size_t k = 0; k < av.size(); ++k) {
    const auto n = static_cast<std::size_t>(av[k].rows * av[k].cols);
    if (!std::equal(av[k].data, av[k].data + n, bv[k].data)) return false;
  }
  return true;
}

// A learning step cut into slices of sequences (for threads): the slices' gradients and losses add
// up to the whole batch's (to rounding), one slice is the whole batch bit for bit, and the thread
// count changes no bit. Sequence 4 is all padding, so that one slice of five has nothing to learn.
TEST_P(TdGradientTest, SlicedBatchesAddUpToTheWholeBatch) {
  const LstmQParameters<double> online = random_parameters(1);
  const LstmQParameters<double> target = random_parameters(2);
  SequenceBatch<double> batch = random_batch(5, 6, 2, 3);
  for (int t = 0; t < batch.steps; ++t) batch.valid[static_cast<std::size_t>(t * batch.batch + 4)] = 0;
  TdOptions options;
  options.double_dqn = GetParam();
  options.huber_delta = 1.5;
  LstmQParameters<double> whole = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
  const TdResult expected = td_loss_and_gradient(online, target, batch, options, &whole);
  ASSERT_EQ(expected.transitions, 5 * 6 - 1 - 6);
  for (int slices : {1, 2, 3, 5}) {
    LstmQParameters<double> one_thread = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
    SlicedTdWorkspace<double> workspace;
    const TdResult r =
        td_loss_and_gradient_sliced(online, target, batch, options, slices, 1, &one_thread, &workspace);
    EXPECT_EQ(r.transitions, expected.transitions) << slices;
    EXPECT_NEAR(r.loss, expected.loss, 1e-14) << slices;
    EXPECT_LT(largest_difference(one_thread, whole), 1e-14) << slices;
    if (slices == 1) {
      EXPECT_EQ(r.loss, expected.loss);
      EXPECT_TRUE(same_bits(one_thread, whole));
    }
    for (int threads : {2, 3, 8}) {
      LstmQParameters<double> threaded = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
      // The workspace of the one-thread step is reused: what it kept must change nothing.
      const TdResult t =
          td_loss_and_gradient_sliced(online, target, batch, options, slices, threads, &threaded, &workspace);
      EXPECT_EQ(t.loss, r.loss) << slices << " slices, " << threads << " threads";
      EXPECT_TRUE(same_bits(threaded, one_thread)) << slices << " slices, " << threads << " threads";
    }
  }
  // In float (what training uses) the slices differ from the whole batch by rounding alone.
  const SequenceBatch<float> batch_f = as_float(batch);
  const LstmQParameters<float> online_f = online.cast<float>(), target_f = target.cast<float>();
  LstmQParameters<float> whole_f = LstmQParameters<float>::zeros(kInput, kHidden, kActions);
  LstmQParameters<float> sliced_f = whole_f;
  td_loss_and_gradient(online_f, target_f, batch_f, options, &whole_f);
  td_loss_and_gradient_sliced(online_f, target_f, batch_f, options, 3, 2, &sliced_f);
  const double float_difference = largest_difference(sliced_f.cast<double>(), whole_f.cast<double>());
  EXPECT_LT(float_difference, 1e-5);
  EXPECT_LT(largest_difference(whole_f.cast<double>(), whole), 1e-5);  // float against double
  ::testing::Test::RecordProperty("float_slices_relative_difference",
                                  ::testing::PrintToString(float_difference));
  LstmQParameters<double> grads = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
  EXPECT_THROW(td_loss_and_gradient_sliced(online, target, batch, options, 0, 1, &grads),
               std::invalid_argument);
  EXPECT_THROW(td_loss_and_gradient_sliced(online, target, batch, options, 6, 1, &grads),
               std::invalid_argument);
}

// A slice is its sequences' columns of every step, and their entries, in order.
TEST(SequenceSliceTest, KeepsTheColumnsOfItsSequences) {
  const SequenceBatch<double> b = random_batch(5, 6, 2, 3);
  SequenceBatch<double> s;
  sequence_slice(b, 1, 3, &s);
  ASSERT_EQ(s.batch, 3);
  EXPECT_EQ(s.steps, b.steps);
  EXPECT_EQ(s.burn_in, b.burn_in);
  for (int t = 0; t <= b.steps; ++t) {
    for (int j = 0; j < 3; ++j) EXPECT_EQ(s.inputs.col(t * 3 + j), b.inputs.col(t * 5 + 1 + j));
  }
  for (int k = 0; k < b.burn_in; ++k) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(s.burn_in_inputs.col(k * 3 + j), b.burn_in_inputs.col(k * 5 + 1 + j));
      EXPECT_EQ(s.burn_in_valid[static_cast<std::size_t>(k * 3 + j)],
                b.burn_in_valid[static_cast<std::size_t>(k * 5 + 1 + j)]);
    }
  }
  for (int t = 0; t < b.steps; ++t) {
    for (int j = 0; j < 3; ++j) {
      const auto a = static_cast<std::size_t>(t * 3 + j);
      const auto o = static_cast<std::size_t>(t * 5 + 1 + j);
      EXPECT_EQ(s.actions[a], b.actions[o]);
      EXPECT_EQ(s.rewards[a], b.rewards[o]);
      EXPECT_EQ(s.terminal[a], b.terminal[o]);
      EXPECT_EQ(s.valid[a], b.valid[o]);
    }
  }
  EXPECT_EQ(s.initial.h, b.initial.h.middleCols(1, 3));
  EXPECT_EQ(s.initial.c, b.initial.c.middleCols(1, 3));
  EXPECT_THROW(sequence_slice(b, 3, 3, &s), std::invalid_argument);
  EXPECT_THROW(sequence_slice(b, -1, 2, &s), std::invalid_argument);
  EXPECT_THROW(sequence_slice(b, 0, 0, &s), std::invalid_argument);
}

// R2D2's value rescaling: h is odd, increasing and inverted by value_unrescale; on terminal
// transitions the rescaled loss is the plain loss on rewards h(r); the gradient matches finite
// differences with bootstrapped targets.
TEST_P(TdGradientTest, ValueRescalingTransformsTheTargets) {
  for (double x : {0.0, 1e-6, 0.5, 3.0, 1e3, 1e6, 1e9}) {
    EXPECT_NEAR(value_unrescale(value_rescale(x)), x, 1e-9 * std::max(1.0, x)) << x;
    EXPECT_EQ(value_rescale(-x), -value_rescale(x));
  }
  EXPECT_NEAR(value_rescale(3.0), 1.0 + 3e-3, 1e-15);  // sqrt(4) - 1 + 1e-3 * 3
  EXPECT_LT(value_rescale(1e3), value_rescale(1e3 + 1e-3));
  const LstmQParameters<double> online = random_parameters(1);
  const LstmQParameters<double> target = random_parameters(2);
  SequenceBatch<double> terminal = random_batch(3, 6, 2, 3);
  for (char& t : terminal.terminal) t = 1;
  SequenceBatch<double> transformed = terminal;
  for (double& r : transformed.rewards) r = value_rescale(r);
  TdOptions plain, rescaled;
  plain.double_dqn = rescaled.double_dqn = GetParam();
  rescaled.value_rescale = true;
  EXPECT_NEAR(td_loss(online, target, terminal, rescaled), td_loss(online, target, transformed, plain),
              1e-12);
  const SequenceBatch<double> batch = random_batch(3, 6, 2, 3);
  EXPECT_NE(td_loss(online, target, batch, rescaled), td_loss(online, target, batch, plain));
  expect_td_gradient_matches(online, target, batch, rescaled);
}

// An action set (DrqnOptions::actions): the target's max keeps to it. Listing every action is the
// same as no set; a subset changes the loss, and its gradient still matches finite differences.
TEST_P(TdGradientTest, TheTargetMaxKeepsToTheActionSet) {
  const LstmQParameters<double> online = random_parameters(1);
  const LstmQParameters<double> target = random_parameters(2);
  const SequenceBatch<double> batch = random_batch(3, 6, 2, 3);
  TdOptions all;
  all.double_dqn = GetParam();
  TdOptions listed = all;
  for (int a = 0; a < kActions; ++a) listed.actions.push_back(a);
  EXPECT_EQ(td_loss(online, target, batch, all), td_loss(online, target, batch, listed));
  TdOptions subset = all;
  subset.actions = {1, 2};
  EXPECT_NE(td_loss(online, target, batch, all), td_loss(online, target, batch, subset));
  // One allowed action: the target is r + gamma Q_target(next, that action), in both variants.
  TdOptions one = all, one_other = all;
  one.actions = {2};
  one_other.actions = {2};
  one_other.double_dqn = !all.double_dqn;
  EXPECT_EQ(td_loss(online, target, batch, one), td_loss(online, target, batch, one_other));
  expect_td_gradient_matches(online, target, batch, subset);
}

// q_max bounds the bootstrapped value: a bound above every Q-value is no bound (the same loss, bit
// for bit); one below every Q-value makes the targets r + gamma q_max, so that the target network no
// longer matters; in between, the gradient still matches finite differences (with value rescaling
// too, the bound in unrescaled units); terminal transitions are left alone.
TEST_P(TdGradientTest, QMaxBoundsTheBootstrappedValue) {
  const LstmQParameters<double> online = random_parameters(1);
  LstmQParameters<double> target = random_parameters(2);
  target.head_bias.array() += 0.3;  // so that some of its values are above 0 and the bound at 0 binds
  const LstmQParameters<double> other_target = random_parameters(5);
  const SequenceBatch<double> batch = random_batch(3, 6, 2, 3);
  for (bool rescale : {false, true}) {
    TdOptions none;
    none.double_dqn = GetParam();
    none.value_rescale = rescale;
    TdOptions high = none, low = none, zero = none;
    high.q_max = 1e6;
    low.q_max = -1e6;
    zero.q_max = 0.0;
    EXPECT_EQ(td_loss(online, target, batch, none), td_loss(online, target, batch, high));
    EXPECT_NE(td_loss(online, target, batch, none), td_loss(online, other_target, batch, none));
    EXPECT_NEAR(td_loss(online, target, batch, low), td_loss(online, other_target, batch, low), 1e-12);
    EXPECT_NE(td_loss(online, target, batch, zero), td_loss(online, target, batch, none)) << rescale;
    expect_td_gradient_matches(online, target, batch, zero);
    // A terminal transition bootstraps nothing, so no bound changes its target.
    SequenceBatch<double> terminal = batch;
    for (char& t : terminal.terminal) t = 1;
    EXPECT_EQ(td_loss(online, target, terminal, low), td_loss(online, target, terminal, none)) << rescale;
  }
}

// A loss on every Q-value (the dense head path) through a long sequence.
TEST(LstmGradientTest, DenseHeadThroughTime) {
  const LstmQParameters<double> p0 = random_parameters(4);
  const int steps = 9;
  const int batch = 2;
  Random r(5);
  MatrixX<double> inputs(kInput, steps * batch);
  for (Eigen::Index k = 0; k < inputs.size(); ++k) inputs.data()[k] = r.normal();
  MatrixX<double> weights(kActions, steps * batch);
  for (Eigen::Index k = 0; k < weights.size(); ++k) weights.data()[k] = r.normal();
  const auto loss = [&](const LstmQParameters<double>& p) {
    LstmTrace<double> trace;
    lstm_forward(p, inputs, steps, LstmState<double>::zeros(kHidden, batch), &trace);
    return (weights.array() * head_forward<double>(p, trace.outputs()).array()).sum();
  };
  LstmTrace<double> trace;
  lstm_forward(p0, inputs, steps, LstmState<double>::zeros(kHidden, batch), &trace);
  LstmQParameters<double> grads = LstmQParameters<double>::zeros(kInput, kHidden, kActions);
  const MatrixX<double> d_hidden = head_backward<double>(p0, trace.outputs(), weights, &grads);
  lstm_backward(p0, inputs, trace, d_hidden, &grads);
  expect_gradient_matches(p0, grads, loss);
}

TEST(LstmForwardTest, StepByStepEqualsTheSequenceAndFloatAgreesWithDouble) {
  const LstmQParameters<double> p = random_parameters(6);
  const LstmQParameters<float> pf = p.cast<float>();
  const int steps = 20;
  Random r(7);
  MatrixX<double> inputs(kInput, steps);
  for (Eigen::Index k = 0; k < inputs.size(); ++k) inputs.data()[k] = r.normal();
  LstmTrace<double> trace;
  lstm_forward(p, inputs, steps, LstmState<double>::zeros(kHidden, 1), &trace);
  LstmState<double> state = LstmState<double>::zeros(kHidden, 1);
  LstmState<float> state_f = LstmState<float>::zeros(kHidden, 1);
  for (int t = 0; t < steps; ++t) {
    lstm_step(p, MatrixX<double>(inputs.col(t)), &state);
    lstm_step(pf, MatrixX<float>(inputs.col(t).cast<float>()), &state_f);
    EXPECT_LE((state.h - trace.outputs().col(t)).norm(), 1e-15);
    EXPECT_LE((state.h - state_f.h.cast<double>()).norm(), 1e-6);
  }
  // Hidden outputs are bounded by |o tanh(c)| < 1.
  EXPECT_LT(trace.outputs().cwiseAbs().maxCoeff(), 1.0);
}

TEST(AdamTest, FirstStepsFollowTorchFormula) {
  LstmQParameters<double> p = random_parameters(8);
  const LstmQParameters<double> start = p;
  LstmQParameters<double> g = random_parameters(9);
  Adam<double>::Options o;
  o.learning_rate = 1e-3;
  Adam<double> adam(p, o);
  adam.step(g, &p);
  // Step 1: m_hat = g, v_hat = g^2, so each parameter moves by lr * g / (|g| + eps).
  const double expected =
      start.weight_hh(3, 2) - 1e-3 * g.weight_hh(3, 2) / (std::abs(g.weight_hh(3, 2)) + 1e-8);
  EXPECT_NEAR(p.weight_hh(3, 2), expected, 1e-15);
  // Step 2 with the same gradient: the moments stay g and g^2 after bias correction.
  const double before = p.head_bias[4];
  adam.step(g, &p);
  EXPECT_NEAR(p.head_bias[4], before - 1e-3 * g.head_bias[4] / (std::abs(g.head_bias[4]) + 1e-8), 1e-15);
  EXPECT_EQ(adam.steps(), 2);
}

TEST(TargetUpdateTest, SoftUpdateAndClipping) {
  const LstmQParameters<double> online = random_parameters(10);
  LstmQParameters<double> target = random_parameters(11);
  const double before = target.weight_ih(1, 1);
  soft_update(online, 0.1, &target);
  EXPECT_NEAR(target.weight_ih(1, 1), 0.1 * online.weight_ih(1, 1) + 0.9 * before, 1e-15);

  LstmQParameters<double> g = random_parameters(12);
  const double norm = clip_gradient_norm(0.5, &g);
  EXPECT_GT(norm, 0.5);
  EXPECT_NEAR(clip_gradient_norm(0.0, &g), 0.5, 1e-6);
}

}  // namespace
}  // namespace cambench::drqn
