// cambench run: its tables, bad input refused before anything is written, resuming, shards and
// merge, and one run per folder.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "cambench/base/format.h"
#include "cambench/runner/episode_table.h"
#include "cli_test_support.h"

namespace cambench::cli_test {
namespace {

// `table` with the field `column` of line `line` (1: the header) set to `value`.
std::string with_field(const std::string& table, int line, const std::string& column,
                       const std::string& value) {
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < table.size();) {
    const std::size_t end = table.find('\n', at);
    lines.push_back(table.substr(at, end - at));
    at = end + 1;
  }
  const std::vector<std::string> names = split_csv_line(lines[0]);
  std::vector<std::string> fields = split_csv_line(lines[static_cast<std::size_t>(line - 1)]);
  fields[static_cast<std::size_t>(std::find(names.begin(), names.end(), column) - names.begin())] = value;
  std::string edited;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) edited += ',';
    edited += csv_field(fields[k]);
  }
  lines[static_cast<std::size_t>(line - 1)] = edited;
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// design §9 / reference README: preset space-navigator, noop on collision.env gives total Pc 0.14997
// and total reward -13489.53.
TEST(RunCommandTest, RunNoopOnSpaceNavigatorsCollisionScenario) {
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

// Every reader stops at once on a device or a binary file, naming it, where it used to read without
// end (propagate --tle /dev/zero grew past 1 GB in 10 s; drqn(model=/dev/zero) to 4.4 GB).
TEST(RunCommandTest, EndlessInputsAreRefusedAtOnce) {
  const std::string out = temp_path("endless");
  const std::string good = temp_path("endless_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 1 --seed 1 --out " + good).exit_code, 0);
  const std::string noaa_19 =
      "--protected " + std::string(CAMBENCH_DATA_DIR) + "/tle/active-2023-185.txt --catalog 33591";
  for (const std::string device : {"/dev/zero", "/dev/urandom"}) {
    for (const std::string& command :
         {"propagate --tle " + device + " --duration 86400", "screen " + noaa_19 + " --against " + device,
          "import --format tle " + noaa_19 + " " + device + " --out " + out + ".jsonl",
          "run --bank " + device + " --policy noop --out " + out,
          "run --bank " + good + " --policy 'drqn(model=" + device + ")' --out " + out}) {
      const Result r = run(command);
      EXPECT_NE(r.exit_code, 0) << command;
      EXPECT_NE(r.err.find(device + ":"), std::string::npos) << command << ": " << r.err;
      const bool named = r.err.find("a NUL byte: not a text file") != std::string::npos ||
                         r.err.find("not a regular file") != std::string::npos;
      EXPECT_TRUE(named) << command << ": " << r.err;
      EXPECT_FALSE(std::filesystem::exists(out)) << command;
      EXPECT_FALSE(std::filesystem::exists(out + ".jsonl")) << command;
    }
  }
}

TEST(RunCommandTest, RunRefusesBadInputAndWritesNothing) {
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
  // What cannot fit in memory is refused before it starts.
  r = run("run --bank " + good + " --policy noop --seeds 0:99999999999 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("more than 10000000 episodes"), std::string::npos) << r.err;
  r = run("generate --count 99999999999 --seed 1 --out " + out + ".jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--count: must be in 1..1000000"), std::string::npos) << r.err;
  r = run("pc --cdm /dev/zero");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/dev/zero:1:1: a NUL byte: not a text file"), std::string::npos) << r.err;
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
  // Values a policy refuses are found before the run, not as a folder of status=error rows.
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

// A run killed with SIGKILL mid-way resumes with the same command and ends with the same files as an
// uninterrupted run, for one or two threads.
TEST(RunCommandTest, RunResumesAfterSigkill) {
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
TEST(RunCommandTest, AFinishedTableCutShortIsCompleted) {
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
TEST(RunCommandTest, ShardsMergeIntoTheWholeRun) {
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
  // A shard's row edited by hand is refused naming file, line and column.
  std::filesystem::rename(s2 + "/episodes.csv.partial", s2 + "/episodes.csv");
  const std::string table = slurp(s1 + "/episodes.csv");
  std::ofstream(s1 + "/episodes.csv", std::ios::trunc) << with_field(table, 2, "pc_total", "7.5");
  r = run("merge " + s0 + " " + s1 + " " + s2 + " --out " + fresh);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(s1 + "/episodes.csv:2: pc_total: 7.5 is outside [0, 1]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(fresh));
}

// A table to resume is taken as results: a row edited by hand, or timed in a --no-timings run, is
// refused with its line and column instead of entering the summaries.
TEST(RunCommandTest, ATamperedTableIsNotResumed) {
  const std::string bank = temp_path("tampered_bank") + ".jsonl";
  ASSERT_EQ(run("generate --count 3 --seed 4 --param window_days=0.2 --out " + bank).exit_code, 0);
  const std::string args =
      "run --bank " + bank + " --policy noop --policy threshold --no-timings --quiet --out ";
  const std::string dir = temp_path("tampered");
  ASSERT_EQ(run(args + dir).exit_code, 0);
  const std::string table = slurp(dir + "/episodes.csv");
  for (const auto& [column, value, message] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"pc_total", "-0.1", "pc_total: -0.1 is outside [0, 1]"},
           {"dv_mps", "-3", "dv_mps: -3 is negative"},
           {"n_burns", "-1", "n_burns: -1 is negative"},
           {"return", "1", "return: 1 is not the sum of the reward columns"},
           {"decision_us_mean", "12",
            "decision_us_mean: a timing in a run without timings (--no-timings)"}}) {
    std::ofstream(dir + "/episodes.csv", std::ios::trunc) << with_field(table, 3, column, value);
    const Result r = run(args + dir);
    EXPECT_NE(r.exit_code, 0) << column;
    EXPECT_NE(r.err.find(dir + "/episodes.csv:3: " + message), std::string::npos) << column << ": " << r.err;
  }
}

// Two runs (or trainings) on one folder at once would interleave their rows: the second is refused,
// the first finishes whole, and the folder then resumes as finished.
TEST(RunCommandTest, AFolderInUseIsRefused) {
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

}  // namespace
}  // namespace cambench::cli_test
