// The cambench executable as a whole: version, help, the policy listing, output that cannot be written.
#include <gtest/gtest.h>

#include <string>

#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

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

}  // namespace
}  // namespace cambench::cli_test
