// The cambench executable end to end: exit codes, messages and CSV output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cambench/core/constants.h"
#include "cambench/core/format.h"
#include "cambench/core/kepler.h"
#include "cambench/core/screening.h"
#include "cambench/core/sgp4.h"
#include "cambench/core/time.h"
#include "cambench/core/tle.h"
#include "cambench/testing/test_support.h"

namespace {

struct Result {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

Result run(const std::string& args) {
  // One file per process and call: ctest runs these tests in parallel processes.
  static int calls = 0;
  const std::string err_file = cambench::testing::scratch_folder() + "cambench_cli_test_stderr_" +
                               std::to_string(getpid()) + "_" + std::to_string(calls++) + ".txt";
  const std::string command = std::string(CAMBENCH_EXE) + " " + args + " 2>" + err_file;
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = fopen(err_file.c_str(), "r")) {
    while ((n = fread(buffer.data(), 1, buffer.size(), f)) > 0) r.err.append(buffer.data(), n);
    fclose(f);
  }
  std::remove(err_file.c_str());
  return r;
}

std::vector<std::vector<double>> parse_csv(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

TEST(CliTest, VersionAndHelp) {
  const Result version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("cambench 0."), std::string::npos);
  EXPECT_TRUE(version.out.find(", MPI)") != std::string::npos ||
              version.out.find(", no MPI)") != std::string::npos)
      << version.out;
  const Result help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("propagate"), std::string::npos);
  const Result sub_help = run("propagate --help");
  EXPECT_EQ(sub_help.exit_code, 0);
  EXPECT_NE(sub_help.out.find("--force-model"), std::string::npos);
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("no-such-command").exit_code, 2);
}

TEST(CliTest, PropagateWritesTheTrajectory) {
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

TEST(CliTest, PropagateBackwardsAndPartialLastStep) {
  const Result r = run("propagate --state 7000000,0,0,0,7546,0 --duration -250 --step 100 --force-model j2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, &header);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1][0], -100.0);
  EXPECT_EQ(rows[3][0], -250.0);
}

struct BadInputCase {
  std::string args;
  int exit_code;
  std::string message;
};

TEST(CliTest, PropagateWithSgp4FromAFileOrTwoLines) {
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

TEST(CliTest, PropagateWithSgp4RefusesBadElementSets) {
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

TEST(CliTest, ScreenWritesTheConjunctionsOfTheCore) {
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

TEST(CliTest, ScreenRefusesBadInputAndWritesNothing) {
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

TEST(CliTest, ImportTleBuildsABankFromAScreening) {
  const std::string tle = std::string(CAMBENCH_DATA_DIR) + "/tle/";
  const std::string bank = cambench::testing::scratch_folder() + "cambench_import_tle.jsonl";
  const std::string screening = "--protected " + tle +
                                "fengyun-1c-debris.txt --catalog 25730 --duration 21600 " +
                                "--threshold-m 30000";
  const Result r = run("import --format tle " + screening + " --lead-days 0.5 --hbr 20 --out " + bank + " " +
                       tle + "fengyun-1c-debris.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Result s = run("screen " + screening + " --against " + tle + "fengyun-1c-debris.txt");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const std::size_t conjunctions = static_cast<std::size_t>(std::count(s.out.begin(), s.out.end(), '\n')) - 1;
  ASSERT_GT(conjunctions, 0u);
  EXPECT_NE(r.err.find("wrote " + std::to_string(conjunctions) + " scenario(s)"), std::string::npos) << r.err;
  std::ifstream in(bank);
  std::string first;
  std::getline(in, first);
  EXPECT_NE(first.find("\"kind\":\"tle\""), std::string::npos);
  EXPECT_NE(first.find("\"hbr_m\":20.0"), std::string::npos);
  EXPECT_NE(first.find("\"end_s\":86400.0"), std::string::npos);
  // The bank runs.
  const std::string out = cambench::testing::scratch_folder() + "cambench_import_tle_run";
  const Result played = run("run --bank " + bank + " --policy noop --out " + out + " --quiet");
  EXPECT_EQ(played.exit_code, 0) << played.err;
  const Result motion = run("import --format tle " + screening + " --debris-motion kepler --out " + bank +
                            ".m " + tle + "fengyun-1c-debris.txt");
  EXPECT_EQ(motion.exit_code, 2);
  EXPECT_NE(motion.err.find("--debris-motion: 'kepler' is not force-model or sgp4"), std::string::npos)
      << motion.err;
  // Nothing within the threshold: nothing written.
  const Result none =
      run("import --format tle --protected " + tle + "fengyun-1c-debris.txt --catalog 25730 " +
          "--duration 600 --threshold-m 1 --out " + bank + ".none " + tle + "iridium-33-debris.txt");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no conjunction within --threshold-m"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(bank + ".none"));
}

struct BadInput {
  const char* args;
  int exit_code;
  const char* message;
};

TEST(CliTest, BadInputNamesTheProblem) {
  const std::vector<BadInput> cases = {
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
  for (const BadInput& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\nstderr: " << r.err;
    if (c.exit_code == 1) {
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
  }
}

TEST(CliTest, PcOfAnEncounterPlaneAndOfCdms) {
  const Result plane =
      run("pc --encounter-plane 0,10,25,50,5 --method circle --method square-circumscribing");
  ASSERT_EQ(plane.exit_code, 0) << plane.err;
  std::istringstream lines(plane.out);
  std::string header, circle, square;
  std::getline(lines, header);
  std::getline(lines, circle);
  std::getline(lines, square);
  EXPECT_EQ(header, "source,method,hbr_m,miss_m,pc,status");
  EXPECT_EQ(circle.rfind("encounter-plane,circle,5,10,0.0097415", 0), 0u) << circle;  // Chan01: 9.741512e-3
  EXPECT_NE(square.find(",ok"), std::string::npos);

  const std::string cara = std::string(CAMBENCH_DATA_DIR) +
                           "/cdm/cara/000025994_conj_000037558_20210324_151047_20210323_154356.cdm";
  const Result cdm = run("pc --cdm " + cara);
  ASSERT_EQ(cdm.exit_code, 0) << cdm.err;
  EXPECT_NE(cdm.out.find(",circle,15,"), std::string::npos) << cdm.out;
  EXPECT_NE(cdm.out.find(",0.0211727822"), std::string::npos) << cdm.out;  // CARA: 2.1172782261e-2
  const Result overridden = run("pc --cdm " + cara + " --hbr 20 --method chen-bai");
  EXPECT_EQ(overridden.exit_code, 0);
  EXPECT_NE(overridden.out.find(",chen-bai,20,"), std::string::npos) << overridden.out;
}

TEST(CliTest, GenerateIsDeterministicAndChecksItsParameters) {
  const std::string a = cambench::testing::scratch_folder() + "cambench_gen_a.jsonl",
                    b = cambench::testing::scratch_folder() + "cambench_gen_b.jsonl";
  ASSERT_EQ(run("generate --count 6 --seed 9 --param n_debris=2 --out " + a).exit_code, 0);
  ASSERT_EQ(run("generate --count 6 --seed 9 --param n_debris=2 --threads 2 --out " + b).exit_code, 0);
  std::ifstream fa(a), fb(b);
  const std::string ta((std::istreambuf_iterator<char>(fa)), {}),
      tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 6);
  const Result bad = run("generate --count 2 --seed 1 --param colour=red --out " + a);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown generator parameter 'colour' (valid: n_debris"), std::string::npos)
      << bad.err;
  EXPECT_EQ(run("generate --count 0 --seed 1 --out " + a).exit_code, 2);
  EXPECT_EQ(run("generate --count 2 --seed 1 --param window_days=-1 --out " + a).exit_code, 2);
  // A scenario that cannot be made (a fixed speed ratio cannot clear this floor for about half of
  // the protected orbits): exit 1 naming it, and no bank.
  const std::string never = a + ".never";
  const Result unmade = run(
      "generate --count 40 --seed 2 --param vel_ratio_sigma=0 --param perigee_floor_m=7.5e6 --out " + never);
  EXPECT_EQ(unmade.exit_code, 1);
  EXPECT_NE(unmade.err.find("generator: scenario 1 DEBRIS2: no orbit above the perigee floor in 1000 draws"),
            std::string::npos)
      << unmade.err;
  EXPECT_FALSE(std::ifstream(never).good());
}

TEST(CliTest, ImportSpaceNavigatorFiles) {
  const std::string dir = std::string(CAMBENCH_DATA_DIR) + "/space-navigator/";
  const std::string out = cambench::testing::scratch_folder() + "cambench_import_test.jsonl";
  std::remove(out.c_str());
  const Result r =
      run("import --format space-navigator " + dir + "collision.env " + dir + "collision_0.env --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out);
  std::string first, second, third;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_FALSE(std::getline(in, third));
  EXPECT_NE(first.find("\"id\":\"collision\""), std::string::npos) << first.substr(0, 80);
  EXPECT_NE(second.find("\"id\":\"collision_0\""), std::string::npos);
  // A malformed file: failure naming it, and no bank written.
  const std::string bad = cambench::testing::scratch_folder() + "cambench_bad.env";
  {
    std::ofstream b(bad);
    b << "6599.95, 6600.05\nosc\nPROTECTED\n6600\n7800000, 0.001, nan, 0, 0, 0\n1, 0.1, 100, 100\n10\n";
  }
  const std::string out2 = cambench::testing::scratch_folder() + "cambench_import_bad.jsonl";
  std::remove(out2.c_str());
  const Result f = run("import --format space-navigator " + bad + " --out " + out2);
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.err.find("cambench_bad.env:5: i: 'nan' is not a finite number"), std::string::npos) << f.err;
  EXPECT_FALSE(std::ifstream(out2).good());
  const Result u = run("import --format sgp4 " + bad + " --out " + out2);
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("'sgp4' is not an import format (valid: cdm, space-navigator, tle)"),
            std::string::npos)
      << u.err;
  const Result misplaced = run("import --format space-navigator " + bad + " --catalog 5 --out " + out2);
  EXPECT_EQ(misplaced.exit_code, 2);
  EXPECT_NE(misplaced.err.find("--catalog applies to --format tle"), std::string::npos) << misplaced.err;
  // CDMs: a scenario per message; one without any HBR fails unless --hbr is given.
  const std::string cdm_dir = std::string(CAMBENCH_DATA_DIR) + "/cdm/";
  const std::string out3 = cambench::testing::scratch_folder() + "cambench_import_cdm.jsonl";
  const Result c =
      run("import --format cdm " + cdm_dir +
          "cara/000025994_conj_000037558_20210324_151047_20210323_154356.cdm --lead-days 0.5 --out " + out3);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  std::ifstream cdm_bank(out3);
  std::string cdm_line;
  std::getline(cdm_bank, cdm_line);
  EXPECT_NE(cdm_line.find("\"kind\":\"cdm\""), std::string::npos);
  EXPECT_NE(cdm_line.find("\"hbr_m\":15.0"), std::string::npos);
  EXPECT_NE(cdm_line.find("\"end_s\":86400.0"), std::string::npos);
  const Result no_hbr =
      run("import --format cdm " + cdm_dir + "ccsds-examples/CDMExample1.txt --out " + out3);
  EXPECT_EQ(no_hbr.exit_code, 2);  // as in `pc` (issue 19)
  EXPECT_NE(no_hbr.err.find("no hard-body radius (no HBR key, no COMMENT HBR line): give --hbr"),
            std::string::npos)
      << no_hbr.err;
  // A covariance that is no covariance is refused by name; one Pc remediates is written and said.
  const Result npd =
      run("import --format cdm --hbr 10 " + cdm_dir + "ccsds-examples/CDMExample1.txt --out " + out3);
  EXPECT_EQ(npd.exit_code, 0) << npd.err;
  EXPECT_NE(npd.err.find("CDMExample1.txt: OBJECT1: the 6x6 RTN covariance is not positive semi-definite "
                         "(CRDOT_T gives a correlation of -1.4356"),
            std::string::npos)
      << npd.err;
  EXPECT_NE(npd.err.find("; written as given"), std::string::npos) << npd.err;
  {
    std::string text = cambench::testing::read_file_bytes(cdm_dir + "ccsds-examples/CDMExample1.txt");
    const std::size_t at = text.find("= 4.142E+01");
    ASSERT_NE(at, std::string::npos);
    text[at + 1] = '-';  // "=-4.142E+01"
    std::ofstream(out3 + ".cdm", std::ios::binary) << text;
  }
  std::remove(out3.c_str());
  std::string import_negative = "import --format cdm --hbr 10 ", pc_negative = "pc --hbr 10 --cdm ";
  import_negative += out3 + ".cdm --out " + out3;
  pc_negative += out3 + ".cdm";
  for (const std::string& command : {import_negative, pc_negative}) {
    const Result negative = run(command);
    EXPECT_EQ(negative.exit_code, 1) << command;
    EXPECT_NE(negative.err.find(".cdm:22: OBJECT1 CR_R: a variance cannot be negative"), std::string::npos)
        << negative.err;
    EXPECT_TRUE(negative.out.empty());
  }
  EXPECT_FALSE(std::ifstream(out3).good());
  // A bank `run` would refuse is not written: the same id from two files (issue 19).
  std::remove(out3.c_str());
  const Result twice =
      run("import --format space-navigator " + dir + "collision.env " + dir + "collision.env --out " + out3);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("scenario id 'collision' comes from two files"), std::string::npos) << twice.err;
  EXPECT_FALSE(std::ifstream(out3).good());
  // A UTF-8 byte-order mark is refused alike by the three readers.
  const std::string bom = cambench::testing::scratch_folder() + "cambench_bom";
  for (const auto& [source, command] : std::vector<std::pair<std::string, std::string>>{
           {dir + "collision.env", "import --format space-navigator " + bom + " --out " + out3},
           {cdm_dir + "ccsds-examples/AlfanoTestCase01.cdm", "pc --cdm " + bom},
           {out, "run --policy noop --out " + out3 + "-run --bank " + bom}}) {
    {
      std::ofstream f(bom, std::ios::binary);
      f << "\xEF\xBB\xBF" << std::ifstream(source, std::ios::binary).rdbuf();
    }
    const Result b = run(command);
    EXPECT_NE(b.exit_code, 0) << command;
    EXPECT_NE(b.err.find(bom + ":1: the file starts with a UTF-8 byte-order mark"), std::string::npos)
        << b.err;
  }
  EXPECT_EQ(run("import --format cdm " + cdm_dir + "ccsds-examples/CDMExample1.txt --hbr 5 --out " + out3)
                .exit_code,
            0);
}

TEST(CliTest, PcBadInputNamesTheProblem) {
  const std::string examples = std::string(CAMBENCH_DATA_DIR) + "/cdm/ccsds-examples/";
  const std::vector<BadInput> cases = {
      {"pc", 2, "give either --cdm FILE... or --encounter-plane"},
      {"pc --encounter-plane 0,10,25,50", 2, "--encounter-plane: expected 5 comma-separated numbers"},
      {"pc --encounter-plane 0,10,-25,50,5", 2, "sigmas must be positive"},
      {"pc --encounter-plane 0,10,25,50,5 --method foster", 2,
       "--method: unknown Pc method 'foster' (valid: circle,"},
      {"pc --encounter-plane 0,10,25,50,5 --samples many", 2, "--samples: 'many' is not an integer"},
      {"pc --cdm CDMEXAMPLE --hbr 0", 2, "--hbr: must be positive"},
      {"pc --cdm CDMEXAMPLE", 2, "no hard-body radius"},
  };
  for (BadInput c : cases) {
    std::string args = c.args;
    const auto at = args.find("CDMEXAMPLE");
    if (at != std::string::npos) args.replace(at, 10, examples + "CDMExample1.txt");
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, c.exit_code) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << args << "\nstderr: " << r.err;
  }
  // Every malformed example: a failure (exit 1) naming the file.
  for (const char* bad :
       {"CDM-missing-TCA.txt", "CDM-wrong-key-word.txt", "CDM-missing-object2-state-vector.txt",
        "CDM-covariance-wrong-entry-format.txt", "CDMExample1InvalidTca.txt"}) {
    const Result r = run("pc --hbr 10 --cdm " + examples + bad);
    EXPECT_EQ(r.exit_code, 1) << bad;
    EXPECT_NE(r.err.find(std::string(bad) + ":"), std::string::npos) << r.err;
  }
  // A malformed CDM among good ones: a failure naming file, line and key, and no partial table.
  const Result r =
      run("pc --hbr 10 --cdm " + examples + "CDMExample1.txt --cdm " + examples + "CDM-wrong-key-word.txt");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("CDM-wrong-key-word.txt:6: WRONG_KEYWORD: unknown keyword"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

std::string slurp(const std::string& path) { return cambench::testing::read_file_bytes(path); }

// The path temp_path(name) gives, without clearing it.
std::string temp_path_kept(const std::string& name) {
  return cambench::testing::scratch_folder() + "cambench_cli_" + name + "_" + std::to_string(getpid());
}

// A fresh folder name in the test's scratch folder, unique to this process.
std::string temp_path(const std::string& name) {
  const std::string p = temp_path_kept(name);
  std::filesystem::remove_all(p);
  return p;
}

// The value of `column` in the first data row of a CSV file.
std::string first_row_field(const std::string& csv, const std::string& column) {
  std::istringstream in(csv);
  std::string header, row, name, value;
  std::getline(in, header);
  std::getline(in, row);
  std::istringstream h(header), r(row);
  while (std::getline(h, name, ',') && std::getline(r, value, ',')) {
    if (name == column) return value;
  }
  return "";
}

// design §9 / reference README: preset space-navigator, noop on collision.env gives total Pc 0.14997
// and total reward -13489.53.
TEST(CliTest, RunNoopOnSpaceNavigatorsCollisionScenario) {
  const std::string bank = temp_path("collision") + ".jsonl", out = temp_path("collision_run");
  ASSERT_EQ(run("import --format space-navigator " + std::string(CAMBENCH_DATA_DIR) +
                "/space-navigator/collision.env --out " + bank)
                .exit_code,
            0);
  const Result r = run("run --bank " + bank + " --policy noop --preset space-navigator --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string episodes = slurp(out + "/episodes.csv");
  EXPECT_NEAR(std::stod(first_row_field(episodes, "pc_total")), 0.14997, 0.14997e-3);
  EXPECT_NEAR(std::stod(first_row_field(episodes, "return")), -13489.53, 13489.53e-3);
  EXPECT_EQ(first_row_field(episodes, "n_conjunctions"), "3");
  EXPECT_EQ(first_row_field(episodes, "collision"), "1");
  for (const char* f : {"summary.csv", "pairwise.csv", "provenance.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
}

TEST(CliTest, RunRefusesBadInputAndWritesNothing) {
  const std::string out = temp_path("bad_run");
  const std::string bank = std::string(CAMBENCH_DATA_DIR) + "/space-navigator/collision.env";
  Result r = run("run --bank " + bank + " --policy noop --out " + out);
  EXPECT_EQ(r.exit_code, 1);  // not a bank: the reader names file, line and field
  EXPECT_NE(r.err.find("collision.env:1:"), std::string::npos) << r.err;
  const std::string good = temp_path("bad_run_bank") + ".jsonl";
  ASSERT_EQ(run("import --format space-navigator " + bank + " --out " + good).exit_code, 0);
  r = run("run --bank " + good + " --policy noop --env nosie=off --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown environment key 'nosie' (valid: dv_frame, pc_method"), std::string::npos)
      << r.err;
  r = run("run --bank " + good + " --policy noop --env noise --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--env: 'noise' is not key=value"), std::string::npos) << r.err;
  r = run("run --bank " + good + " --policy noop --env f_min=x --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("f_min"), std::string::npos) << r.err;
  // A key given twice is refused instead of the last one winning.
  // What cannot fit in memory is refused before it starts (issue 19).
  r = run("run --bank " + good + " --policy noop --seeds 0:99999999999 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("more than 10000000 episodes"), std::string::npos) << r.err;
  r = run("generate --count 99999999999 --seed 1 --out " + out + ".jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--count: must be in 1..1000000"), std::string::npos) << r.err;
  r = run("pc --cdm /dev/zero");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/dev/zero: larger than 16777216 bytes"), std::string::npos) << r.err;
  for (const char* env : {"end_margin_s=1e30", "rtol=1e-20", "base_step_s=1e-6"}) {
    r = run("run --bank " + good + " --policy noop --env " + env + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << env;
    EXPECT_NE(r.err.find("must be in"), std::string::npos) << env << ": " << r.err;
  }
  r = run("run --bank " + good + " --policy noop --env f_min=1 --env f_min=2 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--env: 'f_min' is given twice ('1' and '2'): give each key once"), std::string::npos)
      << r.err;
  r = run("generate --count 1 --seed 1 --param n_debris=2 --param n_debris=3 --out " + out + ".jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--param: 'n_debris' is given twice"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + ".jsonl"));
  r = run("run --bank " + good + " --policy 'noop(wait=1)' --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown parameter 'wait' (valid: wait_days)"), std::string::npos) << r.err;
  r = run("run --bank " + good + " --policy noop --seeds 3:1 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  // Values a policy refuses are found before the run, not as a folder of status=error rows (issue 19).
  for (const char* spec :
       {"threshold(pc=-1)", "threshold(dv=-0.1)", "threshold(direction=X)", "nlopt(algorithm=NOPE)",
        "cem(samples=0)", "noop(wait_days=1e-9)", "threshold(wait_days=1e-12)", "nlopt(wait_days=1e-9)"}) {
    r = run("run --bank " + good + " --policy noop --policy '" + spec + "' --out " + out);
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_NE(r.err.find("cambench run: --policy: "), std::string::npos) << spec << ": " << r.err;
  }
  // A file that cannot be read is a failure (exit 1) naming it, as an unreadable bank is.
  r = run("run --bank " + good + " --policy 'drqn(model=/nonexistent/model.json)' --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent/model.json: cannot be read"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Output that cannot be written is an error with a message, whatever the command.
TEST(CliTest, UnwritableOutputFails) {
  // policies used to exit 0, pc and propagate 1 without a word.
  for (const std::string command : {"policies", "pc --encounter-plane 100,50,1,1,10",
                                    "propagate --state 7000000,0,0,0,7546,0 --duration 600"}) {
    const Result r = run(command + " > /dev/full");
    EXPECT_EQ(r.exit_code, 1) << command;
    EXPECT_NE(r.err.find("error: standard output could not be written"), std::string::npos)
        << command << r.err;
  }
  EXPECT_EQ(run("policies > /dev/null").exit_code, 0);
}

TEST(CliTest, PoliciesListsTheRegistry) {
  const Result r = run("policies");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("policy,parameter,type,default,doc\n", 0), 0u);
  EXPECT_NE(r.out.find("\nnoop,wait_days,number,0.01,"), std::string::npos) << r.out;
}

// A run killed with SIGKILL mid-way resumes with the same command and ends with the same files as an
// uninterrupted run, for one or two threads.
TEST(CliTest, RunResumesAfterSigkill) {
  const std::string bank = temp_path("kill_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 40 --seed 3 --out " + bank).exit_code, 0);
  const std::string args = "run --bank " + bank +
                           " --policy noop --policy 'noop(wait_days=0.1)' --seeds 0:1 "
                           "--no-timings --quiet --out ";
  const std::string whole = temp_path("kill_whole"), killed = temp_path("kill_resumed");
  ASSERT_EQ(run(args + whole + " --threads 1").exit_code, 0);
  // Start a run, kill it as soon as its table holds a few rows, then run the same command again.
  const std::string partial = killed + "/episodes.csv.partial";
  const std::string script_path = temp_path("kill_script") + ".sh";
  std::ofstream(script_path) << CAMBENCH_EXE << " " << args << killed << " --threads 2 &\n"
                             << "pid=$!\n"
                             << "for i in $(seq 1 4000); do\n"
                             << "  if [ -f " << partial << " ] && [ $(wc -l < " << partial
                             << ") -ge 6 ]; then break; fi\n"
                             << "  sleep 0.002\n"
                             << "done\n"
                             << "kill -9 $pid\nwait $pid\nexit 0\n";
  ASSERT_EQ(std::system(("bash " + script_path + " 2>/dev/null").c_str()), 0);
  ASSERT_TRUE(std::filesystem::exists(partial)) << "the run ended before it could be killed";
  const Result resumed = run(args + killed + " --threads 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("found finished"), std::string::npos) << resumed.err;
  for (const char* f : {"episodes.csv", "summary.csv", "pairwise.csv"})
    EXPECT_EQ(slurp(whole + "/" + f), slurp(killed + "/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(partial));
}

// A finished run whose episodes.csv lost rows afterwards (cut cleanly after a row, or inside one) is
// completed by the next run, not taken as finished with fewer episodes: the files of the whole run.
TEST(CliTest, AFinishedTableCutShortIsCompleted) {
  const std::string bank = temp_path("cut_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 30 --seed 4 --out " + bank).exit_code, 0);
  const std::string args = "run --bank " + bank +
                           " --policy noop --policy 'noop(wait_days=0.1)' --seeds 0:1 " +
                           "--no-timings --quiet --threads 2 --out ";
  const std::string whole = temp_path("cut_whole");
  ASSERT_EQ(run(args + whole).exit_code, 0);
  const std::string text = slurp(whole + "/episodes.csv");
  std::size_t after_40_rows = 0;
  for (int k = 0; k < 41; ++k) after_40_rows = text.find('\n', after_40_rows) + 1;
  for (const std::size_t cut : {after_40_rows, text.size() / 2, std::size_t{0}}) {
    const std::string dir = temp_path("cut_" + std::to_string(cut));
    ASSERT_EQ(run(args + dir).exit_code, 0);
    std::ofstream(dir + "/episodes.csv", std::ios::trunc) << text.substr(0, cut);
    const Result again = run(args + dir);
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.err.find("cut short after the run finished"), std::string::npos) << again.err;
    for (const char* f : {"episodes.csv", "summary.csv", "pairwise.csv"})
      EXPECT_EQ(slurp(whole + "/" + f), slurp(dir + "/" + f)) << f << ", cut at byte " << cut;
    EXPECT_FALSE(std::filesystem::exists(dir + "/episodes.csv.partial"));
  }
}

// A run in shards (job arrays without MPI) merges into the bytes of the whole run; merge refuses
// shards of another run, a missing or repeated shard, an unfinished one and a whole run.
TEST(CliTest, ShardsMergeIntoTheWholeRun) {
  const std::string bank = temp_path("shard_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 7 --seed 4 --param window_days=0.2 --out " + bank).exit_code, 0);
  const std::string args = "run --bank " + bank + " --policy noop --policy threshold --seeds 0:1 " +
                           "--no-timings --quiet --threads 2 --out ";
  const std::string whole = temp_path("shard_whole");
  ASSERT_EQ(run(args + whole).exit_code, 0);
  std::string shards;
  for (int k = 0; k < 3; ++k) {
    const std::string dir = temp_path("shard_" + std::to_string(k));
    const Result r = run(args + dir + " --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    shards += " " + dir;
  }
  // 14 (scenario, seed) pairs: shards of 5, 5 and 4, two policies each.
  const std::string last = slurp(temp_path_kept("shard_2") + "/episodes.csv");
  EXPECT_EQ(std::count(last.begin(), last.end(), '\n'), 1 + 8);
  const std::string merged = temp_path("shard_merged");
  const Result m = run("merge" + shards + " --out " + merged);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.err.find("28 episode(s) from 3 shard(s)"), std::string::npos) << m.err;
  for (const char* f : {"episodes.csv", "summary.csv", "pairwise.csv"})
    EXPECT_EQ(slurp(whole + "/" + f), slurp(merged + "/" + f)) << f;
  // The merged folder is the whole run's: running it again finds every row.
  const Result again = run(args + merged);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  const std::string s0 = temp_path_kept("shard_0"), s1 = temp_path_kept("shard_1"),
                    s2 = temp_path_kept("shard_2");
  const std::string fresh = temp_path("shard_refused");
  Result r = run("merge " + s0 + " " + s1 + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard(s) 2 of 3 are missing"), std::string::npos) << r.err;
  r = run("merge " + s0 + " " + s0 + " " + s1 + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("are both shard 0/3"), std::string::npos) << r.err;
  r = run("merge " + s0 + " " + s1 + " " + whole + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a whole run, not a shard"), std::string::npos) << r.err;
  const std::string other = temp_path("shard_other");
  ASSERT_EQ(
      run("run --bank " + bank + " --policy noop --policy threshold --seeds 0:2 --no-timings --quiet --out " +
          other + " --shard 2/3")
          .exit_code,
      0);
  r = run("merge " + s0 + " " + s1 + " " + other + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a shard of another run than"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(seeds differ)"), std::string::npos) << r.err;
  // A shard's table copied over another's: its pairs would appear twice.
  const std::string copied = temp_path("shard_copied");
  std::filesystem::copy(s1, copied);
  std::filesystem::copy_file(s0 + "/episodes.csv", copied + "/episodes.csv",
                             std::filesystem::copy_options::overwrite_existing);
  r = run("merge " + s0 + " " + copied + " " + s2 + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is in another shard too"), std::string::npos) << r.err;
  std::filesystem::rename(s2 + "/episodes.csv", s2 + "/episodes.csv.partial");
  r = run("merge " + s0 + " " + s1 + " " + s2 + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("the shard is not finished"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(fresh));
  r = run("merge " + s0 + " " + s1 + " " + s2 + " --out " + merged);  // not empty
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists and is not empty"), std::string::npos) << r.err;
  r = run(args + temp_path("shard_bad") + " --shard 3/3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard: K/N with 0 <= K < N"), std::string::npos) << r.err;
  r = run(args + temp_path("shard_bad") + " --shard 0/15");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("15 shards for 14 (scenario, seed) pairs"), std::string::npos) << r.err;
}

// While `first` runs (started in the background, and seen busy once `busy_file` exists), `second` on
// the same folder; returns the second's exit code and stderr, after both ended (the first with 0).
Result while_running(const std::string& first, const std::string& busy_file, const std::string& second) {
  const std::string err = temp_path("lock_err") + ".txt", script_path = temp_path("lock_script") + ".sh";
  std::ofstream(script_path) << CAMBENCH_EXE << " " << first << " 2>/dev/null &\n"
                             << "pid=$!\n"
                             << "for i in $(seq 1 4000); do [ -f " << busy_file
                             << " ] && break; sleep 0.002; done\n"
                             << CAMBENCH_EXE << " " << second << " 2>" << err << "\n"
                             << "code=$?\n"
                             << "wait $pid || exit 99\n"
                             << "exit $code\n";
  const int status = std::system(("bash " + script_path).c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  return r;
}

// Two runs (or trainings) on one folder at once would interleave their rows: the second is refused,
// the first finishes whole, and the folder then resumes as finished.
TEST(CliTest, AFolderInUseIsRefused) {
  const std::string bank = temp_path("lock_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 200 --seed 3 --out " + bank).exit_code, 0);
  const std::string out = temp_path("lock_run");
  const std::string args = "run --bank " + bank +
                           " --policy noop --policy 'noop(wait_days=0.1)' --seeds 0:1 " +
                           "--no-timings --quiet --threads 1 --out " + out;
  const Result second = while_running(args, out + "/episodes.csv.partial", args);
  ASSERT_EQ(second.exit_code, 1) << second.err;
  EXPECT_NE(second.err.find(out + " is in use by another cambench run"), std::string::npos) << second.err;
  const std::string episodes = slurp(out + "/episodes.csv");
  EXPECT_EQ(std::count(episodes.begin(), episodes.end(), '\n'), 1 + 200 * 2 * 2);
  const Result again = run(args);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("found finished"), std::string::npos) << again.err;

  const std::string model = temp_path("lock_train") + "/model.json";
  const std::string train = "train --policy 'drqn(hidden=8,batch=4,unroll=4)' --bank " + bank +
                            " --episodes 60 --checkpoint-every 0 --no-timings --quiet --out " + model;
  const Result trained = while_running(train, temp_path("lock_train") + "/training.csv.partial", train);
  ASSERT_EQ(trained.exit_code, 1) << trained.err;
  EXPECT_NE(trained.err.find("is in use by another cambench run"), std::string::npos) << trained.err;
  EXPECT_TRUE(std::filesystem::exists(model));
}

// The text of a model file from "state_dict" to the next field ("training", sorted after it): the
// weights, without the provenance that names the date.
std::string weights_of(const std::string& model) {
  const auto a = model.find("\"state_dict\"");
  const auto b = model.find("\"training\"");
  return a == std::string::npos || b == std::string::npos ? std::string() : model.substr(a, b - a);
}

// cambench train: a model, training.csv beside it and checkpoints, the same files for the same seed;
// the model runs as drqn(model=...) in cambench run and answers cambench q-values.
TEST(CliTest, TrainRunAndQValues) {
  const std::string bank = temp_path("train_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 3 --seed 5 --param window_days=0.2 --out " + bank).exit_code, 0);
  const std::string spec = "'drqn(hidden=16,batch=4,unroll=4,learning_starts=1,train_every=1)'";
  const std::string a = temp_path("train_a"), b = temp_path("train_b");
  for (const std::string& dir : {a, b}) {
    const Result r =
        run("train --policy " + spec + " --bank " + bank +
            " --episodes 6 --seed 1 --checkpoint-every 3 --no-timings --quiet --out " + dir + "/model.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string training = slurp(a + "/training.csv");
  EXPECT_EQ(training.rfind(
                "episode,scenario_id,return,mean_loss,epsilon,steps,learning_steps,q_taken,discounted_return,"
                "burns,dv_mps,wall_s\n",
                0),
            0u);
  EXPECT_EQ(std::count(training.begin(), training.end(), '\n'), 7);
  EXPECT_EQ(training, slurp(b + "/training.csv"));
  const std::string model = slurp(a + "/model.json");
  EXPECT_NE(model.find("\"lstm.weight_ih_l0\": [["), std::string::npos);
  EXPECT_NE(model.find("\"initial_state\": \"zero\""), std::string::npos);
  EXPECT_FALSE(weights_of(model).empty());
  EXPECT_EQ(weights_of(model), weights_of(slurp(b + "/model.json")));
  EXPECT_TRUE(std::filesystem::exists(a + "/checkpoints/episode-000003.json"));
  EXPECT_FALSE(std::filesystem::exists(a + "/training.csv.partial"));

  const std::string out = temp_path("train_run");
  Result r = run("run --bank " + bank + " --policy 'drqn(model=" + a +
                 "/model.json)' --policy noop --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(out + "/provenance.json").find("greedy: epsilon 0"), std::string::npos);
  EXPECT_EQ(first_row_field(slurp(out + "/episodes.csv"), "status"), "ok");
  // A model trained on other features is refused before the run (issue 19).
  r = run("run --bank " + bank + " --policy 'drqn(model=" + a + "/model.json)' --env feature_slots=2 --out " +
          out + "-other");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("was trained on other features"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "-other"));

  const std::string features = temp_path("features") + ".csv";
  {
    std::ofstream f(features);
    for (int row = 0; row < 2; ++row) {
      for (int k = 0; k < 43; ++k) f << (k ? "," : "") << 0.01 * (k + row);
      f << "\n";
    }
  }
  r = run("q-values --model " + a + "/model.json --input " + features);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
  EXPECT_EQ(r.out.rfind("row,greedy_action,q0,q1,", 0), 0u);
  EXPECT_NE(r.out.find(",q624\n"), std::string::npos);
  {  // a first line with a number among bad fields is no header; an input without rows is an error
    const std::string odd = temp_path("features_odd") + ".csv";
    std::ofstream(odd) << "0.5,x\n";
    r = run("q-values --model " + a + "/model.json --input " + odd);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(":1: field 2"), std::string::npos) << r.err;
    std::ofstream(odd) << "names,only\n\n";
    r = run("q-values --model " + a + "/model.json --input " + odd);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("no feature rows"), std::string::npos) << r.err;
  }
  std::ofstream(features, std::ios::app) << "1,2,3\n";
  r = run("q-values --model " + a + "/model.json --input " + features);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(features + ":3: 3 fields, the model takes 43 features"), std::string::npos) << r.err;
}

// Several training seeds (one folder each, seeds.csv) and greedy evaluation while training: seed S of a
// multi-seed training is the training with --seed S, and evaluating changes nothing of the training.
TEST(CliTest, TrainOverSeedsWithEvaluation) {
  const std::string bank = temp_path("seeds_bank") + ".jsonl";
  const std::string validation = temp_path("seeds_validation") + ".jsonl";
  ASSERT_EQ(run("generate --count 2 --seed 5 --param window_days=0.2 --out " + bank).exit_code, 0);
  ASSERT_EQ(run("generate --count 2 --seed 6 --param window_days=0.2 --out " + validation).exit_code, 0);
  const std::string spec = "'drqn(hidden=8,batch=4,unroll=4,learning_starts=1,train_every=1)'";
  const std::string common = "train --policy " + spec + " --bank " + bank +
                             " --episodes 4 --checkpoint-every 0 --no-timings --quiet ";
  const std::string multi = temp_path("seeds_multi"), single = temp_path("seeds_single");
  Result r = run(common + "--seeds 3:4 --eval-bank " + validation + " --eval-every 2 --out " + multi +
                 "/model.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("models in seed-3 .. seed-4/"), std::string::npos) << r.err;
  r = run(common + "--seed 4 --out " + single + "/model.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(multi + "/seed-4/training.csv"), slurp(single + "/training.csv"));
  EXPECT_EQ(weights_of(slurp(multi + "/seed-4/model.json")), weights_of(slurp(single + "/model.json")));
  EXPECT_FALSE(std::filesystem::exists(multi + "/model.json"));
  const std::string seeds = slurp(multi + "/seeds.csv");
  EXPECT_EQ(seeds.rfind("point,seed,model,final_return,final_loss,wall_s\n0,3,seed-3/model.json,", 0), 0u)
      << seeds;
  EXPECT_EQ(std::count(seeds.begin(), seeds.end(), '\n'), 3);
  // Evaluations before training and after episodes 2 and 4, on the 2 validation scenarios.
  const std::string eval = slurp(multi + "/seed-3/eval.csv");
  EXPECT_EQ(
      eval.rfind(
          "episode,return_mean,collision_rate,thresholds_met_rate,no_burn_rate,dv_mean_mps,da_mean_m\n0,", 0),
      0u)
      << eval;
  EXPECT_EQ(std::count(eval.begin(), eval.end(), '\n'), 4);
  EXPECT_NE(eval.find("\n4,"), std::string::npos);
  const std::string actions = slurp(multi + "/seed-3/eval_actions.csv");
  EXPECT_EQ(actions.rfind("episode,action,dv_r_mps,dv_t_mps,dv_n_mps,wait_days,decisions\n0,", 0), 0u)
      << actions;
  EXPECT_FALSE(std::filesystem::exists(multi + "/seed-3/eval.csv.partial"));
  // Both models in one run: one configuration row over them.
  const std::string run_dir = temp_path("seeds_run");
  r = run("run --bank " + validation + " --policy 'drqn(model=" + multi +
          "/seed-3/model.json)' --policy 'drqn(model=" + multi + "/seed-4/model.json)' --quiet --out " +
          run_dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string configurations = slurp(run_dir + "/configurations.csv");
  EXPECT_NE(configurations.find("/seed-*/model.json),2,4,"), std::string::npos) << configurations;
  // Bad combinations are usage errors.
  EXPECT_EQ(run(common + "--seeds 4:3 --out " + multi + "/m.json").exit_code, 2);
  EXPECT_EQ(run(common + "--seed 1 --seeds 1:2 --out " + multi + "/m.json").exit_code, 2);
  EXPECT_EQ(run(common + "--eval-bank " + validation + " --out " + multi + "/m.json").exit_code, 2);
  EXPECT_EQ(run(common + "--eval-every 2 --out " + multi + "/m.json").exit_code, 2);
  // A validation bank that cannot be read fails before any folder is made.
  const std::string fresh = temp_path("seeds_fresh");
  EXPECT_EQ(run(common + "--eval-bank " + fresh + "-none.jsonl --eval-every 1 --out " + fresh + "/m.json")
                .exit_code,
            1);
  EXPECT_FALSE(std::filesystem::exists(fresh));
}

TEST(CliTest, TrainRefusesBadInputAndSweeps) {
  const std::string bank = temp_path("sweep_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 2 --seed 6 --param window_days=0.1 --out " + bank).exit_code, 0);
  const std::string out = temp_path("sweep");
  const std::string common = " --bank " + bank + " --episodes 3 --quiet --out " + out + "/model.json";
  Result r = run("train --policy noop" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only drqn(...) is trained"), std::string::npos) << r.err;
  r = run("train --policy 'drqn(model=x.json)'" + common);
  EXPECT_EQ(r.exit_code, 2);
  r = run("train --policy 'drqn(lr=-1)'" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lr must be positive"), std::string::npos) << r.err;
  r = run("train --policy drqn --seed -1" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--seed: must not be negative"), std::string::npos) << r.err;
  r = run("train --policy drqn --threads 0" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--threads: must be in 1..256"), std::string::npos) << r.err;
  r = run("train --policy drqn --sweep lr" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--sweep: 'lr' is not key=value1,value2"), std::string::npos) << r.err;
  r = run("train --policy drqn --sweep 'hiden=8,16'" + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown parameter 'hiden'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  r = run(
      "train --policy 'drqn(hidden=8,batch=2,unroll=2,learning_starts=1)' --sweep 'lr=1e-3,1e-2;tau=0.1,1' "
      "--threads 2 --no-timings" +
      common);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string sweep = slurp(out + "/sweep.csv");
  EXPECT_EQ(sweep.rfind("point,lr,tau,policy,final_return,final_loss,wall_s\n0,1e-3,0.1,", 0), 0u) << sweep;
  EXPECT_EQ(std::count(sweep.begin(), sweep.end(), '\n'), 5);
  EXPECT_TRUE(std::filesystem::exists(out + "/sweep/3/model.json"));
  EXPECT_TRUE(std::filesystem::exists(out + "/model.json"));
  EXPECT_TRUE(std::filesystem::exists(out + "/training.csv"));
}

}  // namespace
