// cambench propagate: the trajectory CSV, SGP4 element sets, and bad input named.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "cambench/astro/constants.h"
#include "cambench/astro/kepler.h"
#include "cambench/astro/sgp4.h"
#include "cambench/astro/time.h"
#include "cambench/astro/tle.h"
#include "cambench/base/format.h"
#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

TEST(PropagateCommandTest, PropagateWritesTheTrajectory) {
  const Result r =
      run("propagate --state 7000000,0,0,0,7546.049108166,0 --duration 3000 --step 1000 "
          "--force-model two-body");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, &header);
  EXPECT_EQ(header, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps");
  ASSERT_EQ(rows.size(), 4u);
  const double mu = cambench::constants_by_name("egm96").mu_m3ps2;
  const cambench::CartesianState s0{cambench::Vec3(7e6, 0, 0), cambench::Vec3(0, 7546.049108166, 0)};
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 7u);
    const cambench::CartesianState expected = cambench::kepler_propagate(s0, mu, row[0]);
    EXPECT_NEAR(row[1], expected.position_m.x(), 0.05);
    EXPECT_NEAR(row[2], expected.position_m.y(), 0.05);
    EXPECT_NEAR(row[5], expected.velocity_mps.y(), 1e-4);
  }
  EXPECT_EQ(rows.back()[0], 3000.0);
}

TEST(PropagateCommandTest, PropagateBackwardsAndPartialLastStep) {
  const Result r = run("propagate --state 7000000,0,0,0,7546,0 --duration -250 --step 100 --force-model j2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, &header);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1][0], -100.0);
  EXPECT_EQ(rows[3][0], -250.0);
}

TEST(PropagateCommandTest, PropagateWithSgp4FromAFileOrTwoLines) {
  const std::string iridium = std::string(CAMBENCH_DATA_DIR) + "/tle/iridium-33-debris.txt";
  const std::vector<cambench::TwoLineElementSet> sets = cambench::read_tle_file(iridium);
  const cambench::TwoLineElementSet& tle = sets.at(10);
  const Result r = run("propagate --tle " + iridium + " --catalog " + std::to_string(tle.catalog_number) +
                       " --duration 5400 --step 1800");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, &header);
  EXPECT_EQ(header, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps");
  ASSERT_EQ(rows.size(), 4u);
  const cambench::Sgp4 sgp4(tle);
  for (const auto& row : rows) {
    const cambench::CartesianState expected = sgp4.state_at_minutes(row[0] / 60.0);
    EXPECT_NEAR(row[1], expected.position_m.x(), 1e-6);
    EXPECT_NEAR(row[6], expected.velocity_mps.z(), 1e-9);
  }
  // The same object from its two lines, starting 600 s after the epoch: the time column counts from
  // the epoch.
  const Result lines = run("propagate --line1 '" + tle.line1 + "' --line2 '" + tle.line2 +
                           "' --start 600 --duration 1200 --step 1200");
  ASSERT_EQ(lines.exit_code, 0) << lines.err;
  const auto shifted = parse_csv(lines.out, &header);
  ASSERT_EQ(shifted.size(), 2u);
  EXPECT_EQ(shifted[0][0], 600.0);
  EXPECT_EQ(shifted[1][0], 1800.0);
  EXPECT_EQ(shifted[1][1], rows[1][1]);
  // From a UTC time: the column counts from it.
  const Result utc =
      run("propagate --tle " + iridium + " --catalog " + std::to_string(tle.catalog_number) + " --start " +
          cambench::format_mjd2000_as_utc(tle.epoch_mjd2000 + 1.0 / 48.0) + " --duration 0");
  ASSERT_EQ(utc.exit_code, 0) << utc.err;
  const auto at_utc = parse_csv(utc.out, &header);
  ASSERT_EQ(at_utc.size(), 1u);
  EXPECT_EQ(at_utc[0][0], 0.0);
  EXPECT_NEAR(at_utc[0][1], rows[1][1], 1e-3);
}

TEST(PropagateCommandTest, PropagateWithSgp4RefusesBadElementSets) {
  // Vallado's object 28872 decays in its 52nd minute after the epoch: a failure (1), no partial CSV.
  const std::string decaying1 = "1 28872U 05037B   05333.02012661  .25992681  00000-0  24476-3 0  1534";
  const std::string decaying2 = "2 28872  96.4736 157.9986 0303955 244.0492 110.6523 16.46015938 10708";
  const Result decay =
      run("propagate --line1 '" + decaying1 + "' --line2 '" + decaying2 + "' --duration 3600");
  EXPECT_EQ(decay.exit_code, 1);
  EXPECT_NE(decay.err.find("SGP4: object 28872 at 52 min from its epoch (2005-11-29T01:20:58.939"),
            std::string::npos)
      << decay.err;
  EXPECT_NE(decay.err.find("has decayed"), std::string::npos) << decay.err;
  EXPECT_EQ(decay.out, "");

  const std::string truncated = cambench::testing::scratch_folder() + "cambench_truncated.tle";
  std::ofstream(truncated) << "DEB\n" << decaying1 << "\n" << decaying2.substr(0, 40) << "\n";
  const Result bad = run("propagate --tle " + truncated + " --duration 60");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find(truncated + ":3:41: line 2 length: the line has 40 characters"), std::string::npos)
      << bad.err;

  const std::string iridium = std::string(CAMBENCH_DATA_DIR) + "/tle/iridium-33-debris.txt";
  const std::vector<BadInputCase> cases = {
      {"--tle " + iridium + " --duration 60", 2, "holds 332 element sets: choose one with --catalog NUMBER"},
      {"--tle " + iridium + " --catalog 5 --duration 60", 2, "--catalog: object 5 is not in"},
      {"--tle " + iridium + " --catalog I0001 --duration 60", 2, "'I0001' is not an Alpha-5 number"},
      {"--tle " + iridium + " --catalog 24946 --duration 60 --force-model j2", 2,
       "--tle excludes --force-model"},
      {"--tle " + iridium + " --catalog 24946 --duration 60 --sgp4-mode x", 2,
       "'x' is not a mode (valid: i, a)"},
      {"--tle " + iridium + " --catalog 24946 --duration 60 --start 2021-13-01T00:00:00", 2, "--start:"},
      {"--tle " + iridium + " --catalog 24946 --duration 4e9 --step 1e3", 2, "more than 100 years"},
      {"--line1 '" + decaying1 + "' --duration 60", 2, "--line1 and --line2 go together"},
      {"--state 7000000,0,0,0,7546,0 --tle " + iridium + " --duration 60", 2, "exclude each other"},
      {"--state 7000000,0,0,0,7546,0 --start 60 --duration 60", 2, "--start applies to --tle"},
  };
  for (const BadInputCase& c : cases) {
    const Result r = run("propagate " + c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
}

TEST(PropagateCommandTest, BadInputNamesTheProblem) {
  const std::vector<BadInputCase> cases = {
      {"propagate --state 7000000,0,0,0,7546 --duration 10", 2,
       "--state: expected 6 comma-separated numbers"},
      {"propagate --state 7000000,0,abc,0,7546,0 --duration 10", 2,
       "--state field 3 (z): 'abc' is not a number"},
      {"propagate --state 7000000,0,0,nan,7546,0 --duration 10", 2, "field 4 (vx): 'nan' is not finite"},
      {"propagate --state 7000000,0,0,0,7546,0 --duration inf", 2, "--duration: 'inf' is not finite"},
      {"propagate --state 6000000,0,0,0,7546,0 --duration 10", 2, "is not above the Earth's surface"},
      {"propagate --state 7000000,0,0,0,7546,0 --duration 10 --force-model j7", 2,
       "unknown force model term 'j7'"},
      {"propagate --state 7000000,0,0,0,7546,0 --duration 10 --constants moon", 2,
       "unknown constants set 'moon'"},
      {"propagate --state 7000000,0,0,0,7546,0 --duration 10 --step 0", 2, "--step: must be positive"},
      {"propagate --state 7000000,0,0,0,7546,0 --duration 10 --rtol 1", 2, "rtol must be in"},
      {"propagate --state 7000000,0,0,0,7546,0 --duration 10 --mu -1", 2, "--mu: must be positive"},
      {"propagate --duration 10", 2, "--state is required"},
      // Falls into the Earth: a failure (1), and no partial CSV on stdout.
      {"propagate --state 7000000,0,0,0,3000,0 --duration 86400", 1, "fell below the Earth's surface"},
  };
  for (const BadInputCase& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\nstderr: " << r.err;
    if (c.exit_code == 1) {
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
  }
}

}  // namespace
}  // namespace cambench::cli_test
