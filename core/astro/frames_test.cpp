#include "cambench/astro/frames.h"

#include <gtest/gtest.h>

#include "cambench/astro/kepler.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

TEST(FramesTest, RtnIsARightHandedOrthonormalBasis) {
  testing::TestRandom rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const CartesianState s = elements_to_state(testing::random_leo(rng, 0.2), 3.986004418e14);
    const Mat3 m = rtn_basis(s.position_m, s.velocity_mps);
    EXPECT_LT((m.transpose() * m - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(m.determinant(), 1.0, 1e-14);
    EXPECT_LT((m.col(0) - s.position_m.normalized()).norm(), 1e-15);
    EXPECT_LT((m.col(2) - s.position_m.cross(s.velocity_mps).normalized()).norm(), 1e-15);
    // Velocity has no normal component and a positive along-track one.
    const Vec3 v_rtn = inertial_to_rtn(s.velocity_mps, s);
    EXPECT_NEAR(v_rtn.z(), 0.0, 1e-9);
    EXPECT_GT(v_rtn.y(), 0.0);
    EXPECT_LT((rtn_to_inertial(v_rtn, s) - s.velocity_mps).norm(), 1e-10);
  }
}

TEST(FramesTest, CovarianceRotationKeepsTheTrace) {
  const CartesianState s{Vec3(7e6, 1e5, -2e5), Vec3(10.0, 7.5e3, 100.0)};
  Mat3 cov;
  cov << 100, 10, 5, 10, 2500, -30, 5, -30, 400;
  const Mat3 inertial = covariance_rtn_to_inertial(cov, s);
  EXPECT_NEAR(inertial.trace(), cov.trace(), 1e-9);
  EXPECT_LT((inertial - inertial.transpose()).norm(), 1e-9);
}

TEST(FramesTest, DegenerateFrameIsAnError) {
  EXPECT_THROW(rtn_basis(Vec3(7e6, 0, 0), Vec3(1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(rtn_basis(Vec3::Zero(), Vec3(0, 1, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace cambench
