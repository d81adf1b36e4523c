#include "cambench/astro/time.h"

#include <gtest/gtest.h>

namespace cambench {
namespace {

TEST(TimeTest, Mjd2000Epochs) {
  EXPECT_DOUBLE_EQ(parse_utc_to_mjd2000("2000-01-01T00:00:00.000"), 0.0);
  EXPECT_DOUBLE_EQ(parse_utc_to_mjd2000("2000-01-01T12:00:00Z"), 0.5);
  // Space Navigator's scenario epoch 6600 is 2018-01-26 (6600 days after 2000-01-01).
  EXPECT_DOUBLE_EQ(parse_utc_to_mjd2000("2018-01-26T00:00:00"), 6600.0);
  EXPECT_DOUBLE_EQ(parse_utc_to_mjd2000("2018-026T00:00:00"), 6600.0);  // day of year
  EXPECT_NEAR(parse_utc_to_mjd2000("2010-03-13T22:37:52.618"),
              3724.0 + (22 * 3600 + 37 * 60 + 52.618) / 86400.0, 1e-11);
  EXPECT_DOUBLE_EQ(parse_utc_to_mjd2000("1999-12-31T00:00:00"), -1.0);
  EXPECT_DOUBLE_EQ(parse_utc_to_mjd2000("2024-02-29T00:00:00") - parse_utc_to_mjd2000("2024-02-28T00:00:00"),
                   1.0);
}

TEST(TimeTest, RoundTripsThroughText) {
  for (double mjd : {0.0, 3724.942969, 6600.5, -365.25, 8766.123456789}) {
    EXPECT_NEAR(parse_utc_to_mjd2000(format_mjd2000_as_utc(mjd)), mjd, 1e-10) << format_mjd2000_as_utc(mjd);
  }
  EXPECT_EQ(format_mjd2000_as_utc(3724.5), "2010-03-13T12:00:00.000000");
}

TEST(TimeTest, ImpossibleDatesAreNamed) {
  try {
    parse_utc_to_mjd2000("2010-04-31T22:37:52.618");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("day 31 does not exist in 2010-04"), std::string::npos) << e.what();
  }
  for (const char* bad :
       {"2010-13-01T00:00:00", "2023-02-29T00:00:00", "2010-03-13 22:37:52", "2010-03-13T25:00:00",
        "2010-03-13T22:37", "2010-03-13T22:37:52.", "201O-03-13T22:37:52", "2021-366T00:00:00"}) {
    EXPECT_THROW(parse_utc_to_mjd2000(bad), std::invalid_argument) << bad;
  }
  EXPECT_NO_THROW(parse_utc_to_mjd2000("2020-366T00:00:00"));
}

}  // namespace
}  // namespace cambench
