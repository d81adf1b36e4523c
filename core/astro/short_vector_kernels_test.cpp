// The short-vector kernels must compute exactly what NVECTOR_SERIAL computes.
#include "short_vector_kernels.h"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cambench/testing/test_support.h"
#include "sundials_compat.h"

namespace cambench {
namespace {

class ShortVectorKernelsTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(detail::create_sundials_context(&ctx_), 0); }
  void TearDown() override {
    for (N_Vector v : vectors_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }
  N_Vector make(bool fast, testing::TestRandom& rng) {
    N_Vector v = N_VNew_Serial(kLength, ctx_);
    if (fast) detail::use_short_vector_kernels(v);
    for (int i = 0; i < kLength; ++i) NV_Ith_S(v, i) = rng.uniform(-1e7, 1e7);
    vectors_.push_back(v);
    return v;
  }
  static void expect_equal(N_Vector a, N_Vector b) {
    for (int i = 0; i < kLength; ++i) EXPECT_EQ(NV_Ith_S(a, i), NV_Ith_S(b, i)) << "entry " << i;
  }
  static constexpr int kLength = 42;
  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> vectors_;
};

TEST_F(ShortVectorKernelsTest, SameResultsAsSerial) {
  testing::TestRandom rng(1);
  N_Vector x = make(false, rng), y = make(false, rng);
  N_Vector w = make(false, rng);
  N_Vector ref = make(false, rng), fast = make(true, rng);
  N_Vector fx = N_VClone(fast), fy = N_VClone(fast), fw = N_VClone(fast);
  vectors_.insert(vectors_.end(), {fx, fy, fw});
  for (int i = 0; i < kLength; ++i) {
    NV_Ith_S(fx, i) = NV_Ith_S(x, i);
    NV_Ith_S(fy, i) = NV_Ith_S(y, i);
    NV_Ith_S(fw, i) = NV_Ith_S(w, i);
  }
  for (auto [a, b] : {std::pair{1.0, 1.0},
                      {1.0, -1.0},
                      {-1.0, 1.0},
                      {2.5, 1.0},
                      {1.0, -3.0},
                      {0.3, 0.7},
                      {0.3, 0.3},
                      {0.3, -0.3},
                      {-1.0, -1.0},
                      {-1.0, 2.0},
                      {2.0, -1.0}}) {
    N_VLinearSum(a, x, b, y, ref);
    N_VLinearSum(a, fx, b, fy, fast);
    expect_equal(ref, fast);
  }
  for (double c : {1.0, -1.0, 0.25}) {
    N_VScale(c, x, ref);
    N_VScale(c, fx, fast);
    expect_equal(ref, fast);
  }
  N_VProd(x, y, ref);
  N_VProd(fx, fy, fast);
  expect_equal(ref, fast);
  N_VAbs(x, ref);
  N_VAbs(fx, fast);
  expect_equal(ref, fast);
  N_VInv(x, ref);
  N_VInv(fx, fast);
  expect_equal(ref, fast);
  N_VAddConst(x, 3.5, ref);
  N_VAddConst(fx, 3.5, fast);
  expect_equal(ref, fast);
  N_VConst(-2.0, ref);
  N_VConst(-2.0, fast);
  expect_equal(ref, fast);
  EXPECT_EQ(N_VWrmsNorm(x, w), N_VWrmsNorm(fx, fw));
}

// CVODE's work vectors are clones: theirs start on a cache line (and so do clones of clones).
TEST_F(ShortVectorKernelsTest, ClonesAreCacheLineAligned) {
  testing::TestRandom rng(2);
  N_Vector v = make(true, rng);
  N_Vector a = N_VClone(v);
  vectors_.push_back(a);
  N_Vector b = N_VClone(a);
  vectors_.push_back(b);
  for (N_Vector c : {a, b}) {
    EXPECT_EQ(N_VGetLength(c), kLength);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(N_VGetArrayPointer(c)) % 64, 0u);
  }
}

TEST_F(ShortVectorKernelsTest, WorstBlockNormIsTheLargestObjectNorm) {
  testing::TestRandom rng(3);
  N_Vector x = make(true, rng), w = make(true, rng);
  detail::use_worst_block_norm(x);
  double worst = 0.0;
  for (int block = 0; block < kLength / 6; ++block) {
    double sum = 0.0;
    for (int i = 6 * block; i < 6 * block + 6; ++i) sum += std::pow(NV_Ith_S(x, i) * NV_Ith_S(w, i), 2);
    worst = std::max(worst, std::sqrt(sum / 6.0));
  }
  EXPECT_NEAR(N_VWrmsNorm(x, w), worst, 1e-15 * worst);
  EXPECT_GT(N_VWrmsNorm(x, w), N_VWrmsNorm(w, x));  // w keeps the whole-state norm
}

}  // namespace
}  // namespace cambench
