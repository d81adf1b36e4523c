// cambench pc: the Pc of an encounter plane and of CDMs, and bad input named.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

TEST(PcCommandTest, PcOfAnEncounterPlaneAndOfCdms) {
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

TEST(PcCommandTest, PcBadInputNamesTheProblem) {
  const std::string examples = std::string(CAMBENCH_DATA_DIR) + "/cdm/ccsds-examples/";
  const std::vector<BadInputCase> cases = {
      {"pc", 2, "give either --cdm FILE... or --encounter-plane"},
      {"pc --encounter-plane 0,10,25,50", 2, "--encounter-plane: expected 5 comma-separated numbers"},
      {"pc --encounter-plane 0,10,-25,50,5", 2, "sigmas must be positive"},
      {"pc --encounter-plane 0,10,25,50,5 --method foster", 2,
       "--method: unknown Pc method 'foster' (valid: circle,"},
      {"pc --encounter-plane 0,10,25,50,5 --samples many", 2, "--samples: 'many' is not an integer"},
      {"pc --cdm CDMEXAMPLE --hbr 0", 2, "--hbr: must be positive"},
      {"pc --cdm CDMEXAMPLE", 2, "no hard-body radius"},
  };
  for (const BadInputCase& c : cases) {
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

}  // namespace
}  // namespace cambench::cli_test
