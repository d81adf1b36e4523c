#include "quadrature.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cambench::detail {
namespace {

// The rule's constants are right when it is exact to its degree: Kronrod-15 to 22.
TEST(QuadratureTest, RulesAreExactToTheirDegree) {
  for (int k = 0; k <= 22; ++k) {
    const auto f = [k](double x) { return std::pow(x, k); };
    const double exact = (std::pow(2.0, k + 1) - std::pow(-1.0, k + 1)) / (k + 1);  // on [-1, 2]
    EXPECT_NEAR(gauss_kronrod_15(f, -1.0, 2.0).value, exact, 1e-13 * std::abs(exact) + 1e-15)
        << "degree " << k;
  }
  // Degree 23 is beyond Kronrod-15: the rule is no longer exact (so the test above can fail).
  const auto f23 = [](double x) { return std::pow(x, 24); };
  EXPECT_GT(std::abs(gauss_kronrod_15(f23, 0.0, 1.0).value - 1.0 / 25.0), 1e-16);
}

TEST(QuadratureTest, AdaptiveFindsANarrowPeakAtABreakPoint) {
  const double width = 1e-7;
  const auto peak = [width](double x) { return std::exp(-0.5 * (x - 0.3) * (x - 0.3) / (width * width)); };
  // Break points must give every band of the feature an interval: nodes never sit on an interval's
  // ends, so a band that no node reaches is lost (beyond 15 widths lies 1e-50 of the mass).
  std::vector<double> breaks;
  for (double k : {-15.0, -10.0, -6.0, -3.0, -1.0, 0.0, 1.0, 3.0, 6.0, 10.0, 15.0})
    breaks.push_back(0.3 + k * width);
  const QuadratureResult r = integrate_adaptive(peak, -1.0, 1.0, breaks, 1e-13);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.value, width * std::sqrt(2.0 * M_PI), 1e-10 * width * std::sqrt(2.0 * M_PI));
}

TEST(QuadratureTest, AdaptiveHandlesAnEndPointSingularity) {
  const QuadratureResult r =
      integrate_adaptive([](double x) { return 1.0 / std::sqrt(x); }, 0.0, 1.0, {}, 1e-10);
  EXPECT_NEAR(r.value, 2.0, 1e-9);
}

}  // namespace
}  // namespace cambench::detail
