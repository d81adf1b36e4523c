#include "cambench/conjunction/covariance.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cambench {
namespace {

TEST(CovarianceTest, EntriesNoCovarianceCanHoldAreNamed) {
  Mat3 c = Vec3(4.0, 9.0, 1.0).asDiagonal();
  EXPECT_FALSE(covariance_entry_problem(c));
  c(1, 0) = c(0, 1) = 6.0 * (1.0 + 1e-7);  // a correlation of 1 + 1e-7: rounding, accepted
  EXPECT_FALSE(covariance_entry_problem(c));
  c(1, 0) = c(0, 1) = 7.8;  // 1.3
  auto p = covariance_entry_problem(c);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->row, 1);
  EXPECT_EQ(p->col, 0);
  EXPECT_NE(p->what.find("correlation of 1.3"), std::string::npos) << p->what;
  c(1, 0) = c(0, 1) = 0.0;
  c(2, 2) = -1.0;
  p = covariance_entry_problem(c);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->row, 2);
  EXPECT_EQ(p->what, "a variance cannot be negative (-1)");
  c(2, 2) = 0.0;
  c(2, 0) = c(0, 2) = 1e-3;  // beside a zero variance
  EXPECT_TRUE(covariance_entry_problem(c));
  c(2, 0) = c(0, 2) = NAN;
  EXPECT_EQ(covariance_entry_problem(c)->what, "not finite");
  // Products of huge variances do not overflow into a false refusal.
  Mat3 huge = Vec3(1e308, 1e308, 1.0).asDiagonal();
  huge(1, 0) = huge(0, 1) = 0.5e308;
  EXPECT_FALSE(covariance_entry_problem(huge));
}

TEST(CovarianceTest, EigenvaluesAndClipping) {
  const EigenvalueRange r = eigenvalue_range(Mat3(Vec3(1e308, 2.0, -1e300).asDiagonal()));
  EXPECT_DOUBLE_EQ(r.largest, 1e308);
  EXPECT_DOUBLE_EQ(r.smallest, -1e300);
  EXPECT_TRUE(r.negative_beyond_round_off());
  EXPECT_TRUE(r.remediable());  // -1e-8 of the largest
  EXPECT_FALSE((EigenvalueRange{-1e-12, 1.0}).negative_beyond_round_off());
  EXPECT_FALSE((EigenvalueRange{-1e-5, 1.0}).remediable());
  EXPECT_FALSE((EigenvalueRange{0.0, 0.0}).remediable());
  // Clipping keeps the eigenvectors: a rotated diag(4, 1, -1e-9) becomes the rotated diag(4, 1, 0).
  const Mat3 rotation = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const Mat3 raw = rotation * Vec3(4.0, 1.0, -1e-9).asDiagonal() * rotation.transpose();
  const ClippedCovariance clipped = clip_eigenvalues(raw, 0.0);
  EXPECT_TRUE(clipped.clipped);
  EXPECT_NEAR(clipped.before.smallest, -1e-9, 1e-15);
  const Mat3 expected = rotation * Vec3(4.0, 1.0, 0.0).asDiagonal() * rotation.transpose();
  EXPECT_LT((clipped.covariance - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_FALSE(clip_eigenvalues(expected + 1e-3 * Mat3::Identity(), 0.0).clipped);
  // The 6x6 of the CCSDS example CDMs: a velocity correlation of -1.44, found by the 6x6 check.
  Mat6 six = Mat6::Identity();
  six(3, 1) = six(1, 3) = -1.44;
  EXPECT_EQ(covariance_entry_problem(six)->row, 3);
  EXPECT_FALSE(covariance_entry_problem(Mat3(six.topLeftCorner<3, 3>())));
  EXPECT_TRUE(eigenvalue_range(six).negative_beyond_round_off());
}

}  // namespace
}  // namespace cambench
