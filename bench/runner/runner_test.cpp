// The runner in process: identical files for any thread count, resumption from a cut table, failing
// episodes as rows, and inputs that are refused before anything is written.
#include "cambench/runner/runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cambench/policies/builtins.h"
#include "cambench/runner/reproduce.h"
#include "cambench/scenarios/generator.h"
#include "cambench/scenarios/scenario.h"
#include "cambench/testing/test_support.h"
#include "progress.h"

namespace cambench {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) { return testing::read_file_bytes(p.string()); }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::path(testing::scratch_folder()) / ("cambench_runner_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir;
}

// A small generated bank (short windows, so that the suite stays fast).
const std::string& small_bank() {
  static const std::string path = [] {
    GeneratorOptions o;
    o.set("window_days", "0.1");
    o.set("n_debris", "2");
    const std::string p = (fs::path(testing::scratch_folder()) /
                           ("cambench_runner_test_bank_" + std::to_string(getpid()) + ".jsonl"))
                              .string();
    write_bank(p, generate_bank(o, 5, 4, 1));
    return p;
  }();
  return path;
}

RunOptions options(const fs::path& out, int threads) {
  RunOptions o;
  o.bank_path = small_bank();
  o.policies = {"noop", "noop(wait_days=0.05)", "test-burner"};
  o.first_seed = 0;
  o.last_seed = 1;
  o.threads = threads;
  o.out_dir = out.string();
  o.timings = false;
  o.progress = false;
  return o;
}

// A policy that burns 0.05 m/s along T at its first decision, and one that fails on one scenario.
class Burner final : public Policy {
 public:
  void reset(const EpisodeInfo& info) override {
    if (info.scenario_id == "gen-5-2") throw std::runtime_error("test-burner refuses gen-5-2");
    first_ = true;
  }
  Action act(const Observation&) override {
    Action a;
    a.wait_s = 0.02 * 86400.0;
    if (first_) a.dv_mps = Vec3(0.0, 0.05, 0.0);
    first_ = false;
    return a;
  }

 private:
  bool first_ = true;
};

void register_test_policy() {
  static const bool once = [] {
    global_policy_registry().add(
        {"test-burner", "test only", {}, [](const PolicyConfig&) -> std::unique_ptr<Policy> {
           return std::make_unique<Burner>();
         }});
    return true;
  }();
  (void)once;
}

const char* kFiles[] = {"episodes.csv", "summary.csv", "pairwise.csv"};

// The policies of a (scenario, seed) share predictions (PredictionMemo): each policy's rows are the
// bytes it gives when it runs alone.
// In a log, progress is heard from at least every period even while nothing finishes: a first
// episode of minutes (a 30-day window) used to leave stderr silent until it ended.
TEST(ProgressTest, ALogHearsFromALongFirstItem) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    Progress progress("work", 3, 0, true, out, std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    progress.update(1);
    progress.finish();
  }
  std::rewind(out);
  std::string text;
  for (int c = std::fgetc(out); c != EOF; c = std::fgetc(out)) text += static_cast<char>(c);
  std::fclose(out);
  std::size_t waiting = 0;
  for (std::size_t at = text.find("none finished yet"); at != std::string::npos;
       at = text.find("none finished yet", at + 1))
    ++waiting;
  EXPECT_GE(waiting, 3u) << text;
  EXPECT_EQ(text.rfind("work: 0/3 (0%), ", 0), 0u) << text;
  EXPECT_NE(text.find("work: 1/3 (33%), "), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(RunnerTest, SharedPredictionsChangeNoRow) {
  const std::vector<std::string> policies = {"threshold", "nlopt(budget=20)", "threshold(pc=1e-6)"};
  RunOptions together = options(fresh_dir("together"), 2);
  together.policies = policies;
  together.last_seed = 0;
  run_benchmark(together);
  std::istringstream rows(slurp(fs::path(together.out_dir) / "episodes.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(rows, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1 + 4 * policies.size());  // rows by scenario, then policy
  for (std::size_t p = 0; p < policies.size(); ++p) {
    const std::string& policy = policies[p];
    RunOptions alone = together;
    alone.out_dir = fresh_dir("alone").string();
    alone.policies = {policy};
    run_benchmark(alone);
    std::istringstream own(slurp(fs::path(alone.out_dir) / "episodes.csv"));
    std::string line, header;
    std::getline(own, header);
    EXPECT_EQ(header, lines.front());
    std::vector<std::string> expected, got;
    while (std::getline(own, line)) expected.push_back(line);
    for (std::size_t row = 1 + p; row < lines.size(); row += policies.size()) got.push_back(lines[row]);
    EXPECT_EQ(got, expected) << policy;
  }
}

TEST(RunnerTest, FilesAreTheSameForAnyThreadCount) {
  register_test_policy();
  const fs::path one = fresh_dir("one"), two = fresh_dir("two");
  const RunReport a = run_benchmark(options(one, 1));
  const RunReport b = run_benchmark(options(two, 2));
  EXPECT_EQ(a.episodes, 3 * 4 * 2);
  EXPECT_EQ(a.errors, 2);  // test-burner on gen-5-2, seeds 0 and 1
  EXPECT_EQ(b.errors, 2);
  for (const char* f : kFiles) EXPECT_EQ(slurp(one / f), slurp(two / f)) << f;
  EXPECT_EQ(slurp(one / ".cambench-run.json"), slurp(two / ".cambench-run.json"));
  const std::string episodes = slurp(one / "episodes.csv");
  EXPECT_NE(episodes.find("test-burner,gen-5-2,0,error,"), std::string::npos);
  EXPECT_NE(episodes.find("test-burner refuses gen-5-2"), std::string::npos);
  EXPECT_FALSE(fs::exists(one / "episodes.csv.partial"));
  // The burner's rows record its burn; noop's none.
  EXPECT_NE(episodes.find("test-burner,gen-5-0,0,ok,"), std::string::npos);
  EXPECT_NE(slurp(one / "provenance.json").find("\"registered_policies\""), std::string::npos);
}

// A table cut mid-line (as a kill leaves it) resumes to the same files as an uninterrupted run.
TEST(RunnerTest, ResumesFromACutTable) {
  register_test_policy();
  const fs::path whole = fresh_dir("whole"), cut = fresh_dir("cut");
  run_benchmark(options(whole, 2));
  fs::create_directories(cut);
  fs::copy_file(whole / ".cambench-run.json", cut / ".cambench-run.json");
  const std::string table = slurp(whole / "episodes.csv");
  std::size_t end = 0;
  for (int line = 0; line < 8; ++line) end = table.find('\n', end) + 1;  // header + 7 rows
  std::ofstream(cut / "episodes.csv.partial", std::ios::binary) << table.substr(0, end + 17);
  const RunReport r = run_benchmark(options(cut, 2));
  EXPECT_EQ(r.resumed, 7);
  for (const char* f : kFiles) EXPECT_EQ(slurp(whole / f), slurp(cut / f)) << f;
  // Running a finished run again changes nothing.
  EXPECT_EQ(run_benchmark(options(cut, 1)).resumed, 24);
  for (const char* f : kFiles) EXPECT_EQ(slurp(whole / f), slurp(cut / f)) << f;
}

// What a run reports: one line, or that line with the run's shape, each policy's failures and the
// files written.
TEST(RunnerTest, TheReportIsBriefOrFull) {
  register_test_policy();
  const fs::path dir = fresh_dir("report");
  const RunReport r = run_benchmark(options(dir, 2));
  EXPECT_EQ(r.BriefReport(), "24 episode(s) in " + dir.string() + "/episodes.csv, 2 failed (status=error)");
  const std::string full = r.FullReport();
  EXPECT_EQ(full.rfind(r.BriefReport() + "\n", 0), 0u) << full;
  EXPECT_NE(full.find("\n  3 policies x 4 scenarios x 2 seeds\n"), std::string::npos) << full;
  EXPECT_NE(full.find("\n  noop\n  noop(wait_days=0.05)\n  test-burner: 2 failed\n"), std::string::npos)
      << full;
  EXPECT_NE(full.find("\n  " + dir.string() + "/provenance.json\n"), std::string::npos) << full;
  // Found finished the second time.
  EXPECT_EQ(
      run_benchmark(options(dir, 1)).BriefReport(),
      "24 episode(s) in " + dir.string() + "/episodes.csv (24 found finished), 2 failed (status=error)");
}

TEST(RunnerTest, AnotherConfigurationInTheSameFolderIsRefused) {
  register_test_policy();
  const fs::path dir = fresh_dir("other");
  run_benchmark(options(dir, 1));
  const std::string before = slurp(dir / "episodes.csv");
  RunOptions o = options(dir, 1);
  o.last_seed = 2;
  try {
    run_benchmark(o);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("(seeds differ)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(dir / "episodes.csv"), before);
}

// A reproduction resumes in its folder, but not over banks another version (or plan) generated: its
// trainings and run belong to them. Refused before anything is written or trained.
TEST(RunnerTest, AReproductionRefusesAFolderWithOtherBanks) {
  const fs::path dir = fresh_dir("reproduce");
  fs::create_directories(dir / "banks");
  write_bank((dir / "banks" / "train.jsonl").string(), generate_bank(GeneratorOptions{}, 1, 2));
  const std::string before = slurp(dir / "banks" / "train.jsonl");
  ReproduceOptions o;
  o.quick = true;
  o.out_dir = dir.string();
  o.progress = false;
  o.analysis = false;
  try {
    run_reproduction(o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("banks/train.jsonl is not the bank this reproduction generates"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(slurp(dir / "banks" / "train.jsonl"), before);
  EXPECT_FALSE(fs::exists(dir / "drqn-1env"));
}

TEST(RunnerTest, BadInputWritesNothing) {
  register_test_policy();
  const fs::path dir = fresh_dir("bad");
  RunOptions o = options(dir, 1);
  o.environment = {{"nosie", "off"}};
  EXPECT_THROW(run_benchmark(o), UsageError);
  o.environment = {{"f_min", "2"}};
  EXPECT_THROW(run_benchmark(o), UsageError);
  o.environment = {};
  o.policies = {"noop", "nope"};
  EXPECT_THROW(run_benchmark(o), UsageError);
  o.policies = {"noop", " noop "};
  EXPECT_THROW(run_benchmark(o), UsageError);  // the same policy twice
  o.policies = {"noop"};
  o.preset = "gym";
  EXPECT_THROW(run_benchmark(o), UsageError);
  o.preset = "paper";
  const fs::path bank = fs::path(testing::scratch_folder()) /
                        ("cambench_runner_test_bad_" + std::to_string(getpid()) + ".jsonl");
  std::ofstream(bank) << slurp(small_bank()).substr(0, 200) << "\n";
  o.bank_path = bank.string();
  EXPECT_THROW(run_benchmark(o), BankError);
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace cambench
