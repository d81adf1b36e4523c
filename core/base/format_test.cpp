#include "cambench/base/format.h"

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

// Values echoed in error messages (a NUL used to cut the message, and a 10 MB value was
// echoed whole).
TEST(FormatTest, QuotedValuesAreEscapedAndBounded) {
  EXPECT_EQ(quoted_value("f_min"), "'f_min'");
  EXPECT_EQ(quoted_value(std::string("a\0b\nc\x7f", 6)), "'a\\x00b\\nc\\x7f'");
  EXPECT_EQ(quoted_value("caf\xc3\xa9"), "'caf\xc3\xa9'");  // UTF-8 is text
  const std::string huge(10'000'000, '9');
  EXPECT_EQ(quoted_value(huge), "'" + std::string(kQuotedMaxBytes, '9') + "...' (10000000 bytes)");
  EXPECT_EQ(printable_message("f.cdm:3: X: bad\nnext"), "f.cdm:3: X: bad\nnext");
  EXPECT_EQ(printable_message(std::string("a\0b", 3)), "a\\x00b");
  const std::string message = "f.jsonl:1: id: " + huge + " is bad";
  const std::string printed = printable_message(message);
  EXPECT_LT(printed.size(), 4100u);
  EXPECT_EQ(printed.rfind("f.jsonl:1: id: 999", 0), 0u);
  EXPECT_NE(printed.find("bytes left out"), std::string::npos);
  EXPECT_EQ(printed.substr(printed.size() - 7), " is bad");
}

}  // namespace
}  // namespace cambench
