#include "cambench/astro/tle.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace cambench {
namespace {

namespace fs = std::filesystem;

// Vallado's first verification object, a real element set with valid checksums.
const std::string kLine1 = "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";
const std::string kLine2 = "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667";

// The line with `replacement` written from column `column` (1-based) and its checksum made right.
std::string edited(std::string line, std::size_t column, const std::string& replacement) {
  line.replace(column - 1, replacement.size(), replacement);
  line[68] = static_cast<char>('0' + tle_checksum(line));
  return line;
}

std::string error_of(const std::string& line1, const std::string& line2) {
  try {
    (void)parse_tle(line1, line2, {"sats.tle", 7});
  } catch (const TleError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TleTest, ParsesEveryField) {
  const TwoLineElementSet tle = parse_tle(kLine1, kLine2);
  EXPECT_EQ(tle.catalog_number, 5);
  EXPECT_EQ(tle.classification, 'U');
  EXPECT_EQ(tle.international_designator, "58002B");
  EXPECT_EQ(tle.epoch_year, 2000);
  EXPECT_DOUBLE_EQ(tle.epoch_day_of_year, 179.78495062);
  EXPECT_DOUBLE_EQ(tle.mean_motion_dot_rev_per_day2, 0.00000023);
  EXPECT_DOUBLE_EQ(tle.mean_motion_ddot_rev_per_day3, 0.0);
  EXPECT_DOUBLE_EQ(tle.bstar_per_earth_radius, 0.28098e-4);
  EXPECT_EQ(tle.ephemeris_type, 0);
  EXPECT_EQ(tle.element_set_number, 475);
  EXPECT_DOUBLE_EQ(tle.inclination_deg, 34.2682);
  EXPECT_DOUBLE_EQ(tle.raan_deg, 348.7242);
  EXPECT_DOUBLE_EQ(tle.eccentricity, 0.1859667);
  EXPECT_DOUBLE_EQ(tle.argument_of_perigee_deg, 331.7664);
  EXPECT_DOUBLE_EQ(tle.mean_anomaly_deg, 19.3264);
  EXPECT_DOUBLE_EQ(tle.mean_motion_rev_per_day, 10.82419157);
  EXPECT_EQ(tle.revolution_number, 41366);
  // 2000 is a leap year: day 179.78... is June 27, 178.78... days after January 1.
  EXPECT_NEAR(tle.epoch_mjd2000, 178.78495062, 1e-12);
  EXPECT_EQ(tle.line1, kLine1);
}

TEST(TleTest, NegativeExponentialsAndCrlf) {
  const std::string l1 = edited(kLine1, 34, "-.00000084 -12345-3 -11606-4");
  const TwoLineElementSet tle = parse_tle(l1 + "\r", kLine2 + "\r");
  EXPECT_DOUBLE_EQ(tle.mean_motion_dot_rev_per_day2, -0.00000084);
  EXPECT_DOUBLE_EQ(tle.mean_motion_ddot_rev_per_day3, -0.12345e-3);
  EXPECT_DOUBLE_EQ(tle.bstar_per_earth_radius, -0.11606e-4);
}

TEST(TleTest, AlphaFiveCatalogNumbers) {
  EXPECT_EQ(parse_catalog_number("A0000"), 100000);
  EXPECT_EQ(parse_catalog_number("H9999"), 179999);
  EXPECT_EQ(parse_catalog_number("J0000"), 180000);  // I is skipped
  EXPECT_EQ(parse_catalog_number("P0001"), 230001);  // O is skipped
  EXPECT_EQ(parse_catalog_number("Z9999"), 339999);
  EXPECT_EQ(parse_catalog_number("25544"), 25544);
  EXPECT_EQ(parse_catalog_number("  544"), 544);
  EXPECT_THROW(parse_catalog_number("I0001"), std::invalid_argument);
  EXPECT_THROW(parse_catalog_number("O0001"), std::invalid_argument);
  EXPECT_THROW(parse_catalog_number("a0001"), std::invalid_argument);
  const TwoLineElementSet tle = parse_tle(edited(kLine1, 3, "B1234"), edited(kLine2, 3, "B1234"));
  EXPECT_EQ(tle.catalog_number, 111234);
}

TEST(TleTest, BadLinesAreNamedByFileLineColumnAndField) {
  struct Case {
    std::string line1, line2, message;
  };
  std::string wrong_checksum = kLine1;
  wrong_checksum[68] = '4';
  const Case cases[] = {
      {wrong_checksum, kLine2, "sats.tle:7:69: line 1 checksum: written 4, the line's digits give 3"},
      {kLine1.substr(0, 60), kLine2,
       "sats.tle:7:61: line 1 length: the line has 60 characters, a TLE line has 69"},
      {kLine1, kLine2 + " 5", "sats.tle:8:70: line 2 length: the line has 71 characters"},
      {kLine1, kLine1, "sats.tle:8:1: line 2 line number: expected '2 ', found '1 '"},
      {kLine1, edited(kLine2, 53, " 0.00000000"),
       "sats.tle:8:53: line 2 mean motion: 0.00000000 rev/day: must be positive"},
      {kLine1, edited(kLine2, 27, "18596x7"),
       "sats.tle:8:27: line 2 eccentricity: '18596x7' is not seven digits"},
      {kLine1, edited(kLine2, 27, "-859667"), "sats.tle:8:27: line 2 eccentricity"},
      {kLine1, edited(kLine2, 9, "194.2682"),
       "sats.tle:8:9: line 2 inclination: 194.268 is outside [0, 180] degrees"},
      {kLine1, edited(kLine2, 3, "00006"),
       "sats.tle:8:3: line 2 catalog number: '00006' differs from line 1's '00005'"},
      {edited(kLine1, 21, "367.78495062"), kLine2,
       "sats.tle:7:21: line 1 epoch day: 367.785 is not a day of 2000"},
      {edited(kLine1, 54, " 28098*4"), kLine2, "sats.tle:7:54: line 1 B*: ' 28098*4' is not of the form"},
      {edited(kLine1, 34, " .000x0023"), kLine2,
       "sats.tle:7:34: line 1 mean motion derivative: ' .000x0023' is not a number"},
      {edited(kLine1, 3, "I0005"), kLine2,
       "sats.tle:7:3: line 1 catalog number: 'I0005' is not an Alpha-5 number"},
      {edited(kLine1, 8, "X"), kLine2, "sats.tle:7:8: line 1 classification: 'X' is not U, C or S"},
      {edited(kLine1, 9, "x"), kLine2, "sats.tle:7:9: line 1 separator: expected a blank, found 'x'"},
      {edited(kLine1, 40, "\t"), kLine2, "sats.tle:7:40: line 1 character: not printable ASCII"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(error_of(c.line1, c.line2).find(c.message), std::string::npos)
        << "expected: " << c.message << "\n     got: " << error_of(c.line1, c.line2);
  }
}

TEST(TleTest, FilesOfTwoAndThreeLineRecords) {
  const std::string text = "ISS (ZARYA)\n" + kLine1 + "\n" + kLine2 + "\n\n# a comment\n0 OTHER\r\n" +
                           kLine1 + "\r\n" + kLine2 + "\r\n" + kLine1 + "\n" + kLine2;
  const std::vector<TwoLineElementSet> sets = parse_tle_text(text, "f.txt");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0].name, "ISS (ZARYA)");
  EXPECT_EQ(sets[1].name, "OTHER");
  EXPECT_EQ(sets[2].name, "");
  EXPECT_TRUE(parse_tle_text("", "f.txt").empty());
}

TEST(TleTest, TruncatedFilesAreNamed) {
  const auto error_in = [](const std::string& text) {
    try {
      (void)parse_tle_text(text, "f.txt");
    } catch (const TleError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_in("NAME\n" + kLine1 + "\n").find("f.txt:3:1: line 2: missing after the line 1 of line 2"),
            std::string::npos)
      << error_in("NAME\n" + kLine1 + "\n");
  EXPECT_NE(error_in("NAME\n").find("f.txt:1:1: line 1: the file ends after the title 'NAME'"),
            std::string::npos);
  EXPECT_NE(error_in(kLine2 + "\n").find("f.txt:1:1: line 1: missing before this line 2"), std::string::npos);
  EXPECT_NE(error_in("A\nB\n").find("f.txt:2:1: line 1: expected after the title line 1 ('A'), found 'B'"),
            std::string::npos);
  EXPECT_NE(error_in("\xEF\xBB\xBF" + kLine1).find("byte-order mark"), std::string::npos);
  EXPECT_THROW(read_tle_file("/nonexistent/x.tle"), TleError);
}

TEST(TleTest, TheRealSnapshotsParseWithValidChecksums) {
  const fs::path folder = fs::path(CAMBENCH_DATA_DIR) / "tle";
  const std::pair<const char*, std::size_t> files[] = {{"fengyun-1c-debris.txt", 2686},
                                                       {"cosmos-2251-debris.txt", 1048},
                                                       {"iridium-33-debris.txt", 332},
                                                       {"active-2023-185.txt", 8109}};
  for (const auto& [name, count] : files) {
    const std::vector<TwoLineElementSet> sets = read_tle_file(folder / name);
    EXPECT_EQ(sets.size(), count) << name;
    for (const TwoLineElementSet& tle : sets) ASSERT_FALSE(tle.name.empty()) << name;
  }
}

}  // namespace
}  // namespace cambench
