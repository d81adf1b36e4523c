#include "cambench/base/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace cambench {
namespace {

// FNV-1a 64 reference values (the algorithm's published test vectors: "" and "a").
TEST(RandomTest, Fnv1a64MatchesItsReferenceValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(hex64(0xaf63dc4c8601ec8cULL), "af63dc4c8601ec8c");
  EXPECT_EQ(hex64(1), "0000000000000001");
}

TEST(RandomTest, SplitMix64MatchesItsPublishedSequence) {
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
}

TEST(RandomTest, DerivedSeedsAreDistinctAndStable) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t index = 0; index < 1000; ++index) {
    for (std::uint64_t purpose = 0; purpose < 4; ++purpose) seeds.insert(derive_seed(42, index, purpose));
  }
  EXPECT_EQ(seeds.size(), 4000u);
  EXPECT_EQ(derive_seed(42, 7, 1), derive_seed(42, 7, 1));
  EXPECT_NE(derive_seed(42, 7, 1), derive_seed(43, 7, 1));
  // Neighbouring streams are uncorrelated: the first uniforms of streams k and k + 1.
  double sum_xy = 0, sum_x = 0, sum_y = 0, sum_x2 = 0, sum_y2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double x = Random(derive_seed(1, k, 0)).uniform(), y = Random(derive_seed(1, k + 1, 0)).uniform();
    sum_x += x, sum_y += y, sum_xy += x * y, sum_x2 += x * x, sum_y2 += y * y;
  }
  const double cov = sum_xy / n - sum_x / n * sum_y / n;
  const double corr =
      cov / std::sqrt((sum_x2 / n - sum_x * sum_x / n / n) * (sum_y2 / n - sum_y * sum_y / n / n));
  EXPECT_LT(std::abs(corr), 5.0 / std::sqrt(n));  // 5 standard errors
}

TEST(RandomTest, SameSeedSameStreamDifferentSeedDifferent) {
  Random a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

// Moments of 1e6 draws within 5 standard errors (false-alarm rate ~6e-7 per check).
TEST(RandomTest, UniformAndNormalMoments) {
  Random rng(2024);
  const int n = 1'000'000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = rng.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(su2 / n, 1.0 / 3.0, 5 * std::sqrt(4.0 / 45.0 / n));
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sn2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sn4 / n, 3.0, 5 * std::sqrt(96.0 / n));
}

}  // namespace
}  // namespace cambench
