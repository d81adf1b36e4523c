#include "cambench/runner/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cambench/base/random.h"

namespace cambench {
namespace {

TEST(StatisticsTest, MeansMediansQuantiles) {
  const std::vector<double> v{4, 1, 3, 2};
  EXPECT_EQ(mean(v), 2.5);
  EXPECT_EQ(median(v), 2.5);
  EXPECT_EQ(quantile(v, 0.25), 1.75);  // R: quantile(c(1,2,3,4), 0.25) = 1.75
  EXPECT_EQ(quantile(v, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(mean(std::vector<double>{})));
}

// scipy.stats.trim_mean(range(1, 11), 0.25) = 5.5 (two dropped at each end); 1..8 gives 4.5.
TEST(StatisticsTest, InterquartileMeanIsScipysTrimMean) {
  std::vector<double> ten, eight;
  for (int k = 1; k <= 10; ++k) ten.push_back(k);
  for (int k = 1; k <= 8; ++k) eight.push_back(k);
  EXPECT_EQ(interquartile_mean(ten), 5.5);
  EXPECT_EQ(interquartile_mean(eight), 4.5);
  EXPECT_EQ(interquartile_mean(std::vector<double>{7, -1e9, 3}), (7.0 - 1e9 + 3) / 3);  // n < 4: plain mean
  std::vector<double> outlier{1, 2, 3, 4, 5, 6, 7, 1e12};
  EXPECT_EQ(interquartile_mean(outlier), 4.5);
}

// Textbook Wilson score intervals (z = 1.96): 5/10 -> [0.2366, 0.7634], 0/10 -> [0, 0.2775].
TEST(StatisticsTest, WilsonInterval) {
  Interval i = wilson_interval(5, 10);
  EXPECT_NEAR(i.low, 0.236593090512564, 1e-12);
  EXPECT_NEAR(i.high, 0.7634069094874361, 1e-12);
  i = wilson_interval(0, 10);
  EXPECT_EQ(i.low, 0.0);
  EXPECT_NEAR(i.high, 0.2775327998628892, 1e-12);
  i = wilson_interval(4, 4);
  EXPECT_NEAR(i.low, 0.5101091635454027, 1e-12);
  EXPECT_EQ(i.high, 1.0);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).low));
}

TEST(StatisticsTest, ProbabilityOfImprovementCountsTiesAsHalf) {
  const std::vector<double> a{1, 2, 3, -1000.0000000001}, b{0, 2, 4, -1000};
  EXPECT_EQ(probability_of_improvement(a, b), (1 + 0.5 + 0 + 0.5) / 4);  // the last is round-off: a tie
  EXPECT_EQ(probability_of_improvement(a, b, 0.0), (1 + 0.5 + 0 + 0) / 4);
  EXPECT_THROW(probability_of_improvement(a, std::vector<double>{1}), std::invalid_argument);
}

// The cluster bootstrap of a mean: deterministic for its seed, degenerate for constant data, and
// about as wide as the normal theory says (+-1.96 sigma/sqrt(n)) for independent data.
TEST(StatisticsTest, BootstrapInterval) {
  Random rng(5);
  std::vector<double> data(400);
  for (double& x : data) x = rng.normal();
  const std::vector<int> sizes(100, 4);  // 100 scenarios x 4 seeds
  const auto statistic = [&](const std::vector<Pick>& picks) {
    double s = 0.0;
    for (const Pick& p : picks) s += data[static_cast<std::size_t>(p.group * 4 + p.member)];
    return s / static_cast<double>(picks.size());
  };
  const Interval a = bootstrap_interval(sizes, statistic);
  const Interval b = bootstrap_interval(sizes, statistic);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const double m = mean(data);
  EXPECT_LT(a.low, m);
  EXPECT_GT(a.high, m);
  EXPECT_NEAR(a.high - a.low, 2 * 1.96 / std::sqrt(400.0), 0.25 * 2 * 1.96 / std::sqrt(400.0));
  const Interval constant = bootstrap_interval(sizes, [](const std::vector<Pick>&) { return -3.0; });
  EXPECT_EQ(constant.low, -3.0);
  EXPECT_EQ(constant.high, -3.0);
}

}  // namespace
}  // namespace cambench
