// cambench generate: the same bank for the same seed, and parameters checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

TEST(GenerateCommandTest, GenerateIsDeterministicAndChecksItsParameters) {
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

}  // namespace
}  // namespace cambench::cli_test
