// cambench screen: the conjunctions of one element set against catalogs, and bad input refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cambench/astro/screening.h"
#include "cambench/astro/time.h"
#include "cambench/astro/tle.h"
#include "cambench/base/format.h"
#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

TEST(ScreenCommandTest, ScreenWritesTheConjunctionsOfTheCore) {
  const std::string tle = std::string(CAMBENCH_DATA_DIR) + "/tle/";
  const std::string out = cambench::testing::scratch_folder() + "cambench_screen.csv";
  const std::string args = "screen --protected " + tle + "fengyun-1c-debris.txt --catalog 25730 --against " +
                           tle + "fengyun-1c-debris.txt --duration 10800 --threshold-m 100000";
  const Result r = run(args + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2686 candidates: 1 the protected object itself"), std::string::npos) << r.err;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "protected,secondary,secondary_name,secondary_file,tca_utc,tca_mjd2000,miss_m,relative_speed_mps,"
            "radial_m,in_track_m,cross_track_m");
  // The same as the library's screening (ScreeningTest checks that one against a brute-force scan).
  const std::vector<cambench::TwoLineElementSet> cloud =
      cambench::read_tle_file(tle + "fengyun-1c-debris.txt");
  const cambench::TwoLineElementSet* parent = nullptr;
  for (const auto& t : cloud) parent = t.catalog_number == 25730 ? &t : parent;
  cambench::ScreeningOptions options;
  options.start_mjd2000 = parent->epoch_mjd2000;
  options.duration_s = 10800.0;
  options.threshold_m = 100e3;
  const cambench::ScreeningResult expected = cambench::screen_conjunctions(*parent, cloud, options);
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    ASSERT_LT(rows, expected.conjunctions.size());
    const cambench::ScreenedConjunction& c = expected.conjunctions[rows];
    EXPECT_EQ(line.rfind("25730," + std::to_string(c.catalog_number) + ",FENGYUN 1C DEB,", 0), 0u) << line;
    const std::string miss = cambench::format_double(c.miss_m);
    EXPECT_NE(line.find(miss), std::string::npos) << line;
  }
  EXPECT_EQ(rows, expected.conjunctions.size());
  // Two threads, the same bytes.
  const Result two = run(args + " --threads 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  std::ifstream again(out);
  EXPECT_EQ(two.out, std::string(std::istreambuf_iterator<char>(again), {}));
}

// A hand-edited line with its checksum (column 69) made again by the reader's own rule.
std::string with_checksum(std::string line) {
  line.back() = static_cast<char>('0' + cambench::tle_checksum(line));
  return line;
}

// An element set repeated under another number (an analyst duplicate) is reported, though dr.dv is
// zero all window: at the window's start, 0 m away, 0 m/s; import leaves it out, having no encounter.
TEST(ScreenCommandTest, ATwinIsReportedAndNotImported) {
  const std::string fengyun = std::string(CAMBENCH_DATA_DIR) + "/tle/fengyun-1c-debris.txt";
  const std::string twin = cambench::testing::scratch_folder() + "cambench_twin.tle";
  std::ofstream(twin)
      << "FENGYUN 1C TWIN\n"
      << with_checksum("1 99999U 99025A   21275.03812868  .00000659  00000-0  35477-3 0  9994") << "\n"
      << with_checksum("2 99999  99.0481 299.5720 0015544 109.4998 304.7581 14.16376603154110") << "\n";
  const std::string protected_object = "--protected " + fengyun + " --catalog 25730";
  const Result r = run("screen " + protected_object + " --against " + twin + " --duration 3600");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\n25730,99999,FENGYUN 1C TWIN,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(",0,0,0,0,0\n"), std::string::npos) << r.out;  // miss, speed, RTN offsets
  EXPECT_NE(r.err.find("1 of them move together with the protected object"), std::string::npos) << r.err;
  const std::string bank = cambench::testing::scratch_folder() + "cambench_twin.jsonl";
  const Result i = run("import --format tle " + protected_object + " " + twin + " --out " + bank);
  EXPECT_EQ(i.exit_code, 2) << i.err;
  EXPECT_NE(i.err.find("1 co-moving pair(s) left out: no encounter to avoid"), std::string::npos) << i.err;
  EXPECT_FALSE(std::filesystem::exists(bank));
}

// An Alpha-5 object is written in the CSVs as its number (A0001 as 100001): --catalog takes it back
// in either form.
TEST(ScreenCommandTest, AnAlpha5NumberSelectsItsSetInEitherForm) {
  const std::string file = cambench::testing::scratch_folder() + "cambench_alpha5.tle";
  std::ofstream(file)
      << with_checksum("1 A0001U 99025A   21275.03812868  .00000659  00000-0  35477-3 0  9994") << "\n"
      << with_checksum("2 A0001  99.0481 299.5720 0015544 109.4998 304.7581 14.16376603154110") << "\n";
  const std::string args = "propagate --tle " + file + " --duration 60 --catalog ";
  const Result letter = run(args + "A0001"), number = run(args + "100001");
  ASSERT_EQ(letter.exit_code, 0) << letter.err;
  ASSERT_EQ(number.exit_code, 0) << number.err;
  EXPECT_EQ(letter.out, number.out);
  const Result beyond = run(args + "340000");
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("'340000' is beyond the Alpha-5 numbers"), std::string::npos) << beyond.err;
}

TEST(ScreenCommandTest, ScreenRefusesBadInputAndWritesNothing) {
  const std::string tle = std::string(CAMBENCH_DATA_DIR) + "/tle/";
  const std::string out = cambench::testing::scratch_folder() + "cambench_screen_bad.csv";
  const std::string base = "screen --protected " + tle + "iridium-33-debris.txt --catalog 24946 --against " +
                           tle + "iridium-33-debris.txt --out " + out;
  const std::string bad_tle = cambench::testing::scratch_folder() + "cambench_screen_bad.tle";
  {
    std::vector<cambench::TwoLineElementSet> sets = cambench::read_tle_file(tle + "iridium-33-debris.txt");
    std::string line2 = sets[3].line2;
    line2[60] = line2[60] == '1' ? '2' : '1';  // a corrupted digit: the checksum no longer agrees
    std::ofstream(bad_tle) << sets[2].name << "\n"
                           << sets[2].line1 << "\n"
                           << sets[2].line2 << "\nDEB\n"
                           << sets[3].line1 << "\n"
                           << line2 << "\n";
  }
  const std::vector<BadInputCase> cases = {
      {base + " --duration 0", 2, "--duration: must be in (0, 2592000] s"},
      {base + " --duration 1e8", 2, "--duration: must be in (0, 2592000] s"},
      {base + " --threshold-m -5", 2, "--threshold-m: must be in (0, 1e7] m"},
      {base + " --threshold-m nan", 2, "--threshold-m: 'nan' is not finite"},
      {base + " --threads 0", 2, "--threads: must be in 1..256"},
      {base + " --start yesterday", 2, "--start:"},
      {base + " --start 2400-01-01T00:00:00", 2, "--start: must be within a century of 2000"},
      {base + " --sgp4-mode z", 2, "'z' is not a mode"},
      {"screen --against " + tle + "iridium-33-debris.txt --out " + out, 2,
       "--protected FILE (or --line1 and --line2) is required"},
      {"screen --protected " + tle + "iridium-33-debris.txt --catalog 24946 --against " + bad_tle +
           " --out " + out,
       1, bad_tle + ":6:69: line 2 checksum"},
      {"screen --protected " + tle +
           "iridium-33-debris.txt --catalog 24946 --against /nonexistent.tle --out " + out,
       1, "/nonexistent.tle: cannot be read"},
  };
  for (const BadInputCase& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace cambench::cli_test
