// cambench import: banks from a TLE screening and from Space Navigator's files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cambench/astro/screening.h"
#include "cambench/astro/tle.h"
#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

TEST(ImportCommandTest, ImportTleBuildsABankFromAScreening) {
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
  EXPECT_NE(motion.err.find("import: debris_motion: 'kepler' is not force-model or sgp4"), std::string::npos)
      << motion.err;
  // Nothing within the threshold: nothing written.
  const Result none =
      run("import --format tle --protected " + tle + "fengyun-1c-debris.txt --catalog 25730 " +
          "--duration 600 --threshold-m 1 --out " + bank + ".none " + tle + "iridium-33-debris.txt");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no conjunction within --threshold-m"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(bank + ".none"));
}

TEST(ImportCommandTest, ImportSpaceNavigatorFiles) {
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
  EXPECT_EQ(no_hbr.exit_code, 2);  // as in `pc`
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
  // A bank `run` would refuse is not written: the same id from two files.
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

}  // namespace
}  // namespace cambench::cli_test
