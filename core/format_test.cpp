#include "cambench/core/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

TEST(FormatTest, ShortestTextThatReadsBack) {
  EXPECT_EQ(format_double(7e6), "7000000");
  EXPECT_EQ(format_double(0.0), "0");
  EXPECT_EQ(format_double(-0.5), "-0.5");
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(1e-10), "1e-10");
  EXPECT_EQ(format_double(3.986004418e14), "398600441800000");
  EXPECT_EQ(format_double(2.5e20), "2.5e+20");
  EXPECT_EQ(format_double(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_double(std::nan("")), "nan");
  testing::TestRandom rng(2);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(rng.uniform(-1.0, 1.0), static_cast<int>(rng.uniform(-80, 80)));
    EXPECT_EQ(std::stod(format_double(x)), x) << format_double(x);
  }
}

}  // namespace
}  // namespace cambench
