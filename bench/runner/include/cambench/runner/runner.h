// The benchmark runner (`cambench run`, design §12): bank x policies x seeds on N worker threads, rows
// appended to episodes.csv in a fixed order as they finish, so that the files are the same for any
// thread count and an interrupted run resumes where its file ends.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cambench/env/environment.h"
#include "cambench/env/scenario.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/registry.h"
#include "cambench/runner/common.h"
#include "cambench/runner/episode_table.h"
#include "cambench/runner/statistics.h"

namespace cambench {

// JobOptions::timings: the decision latencies, the only columns that differ between runs.
struct RunOptions : JobOptions {
  std::string bank_path;  // recorded as written
  // When set, the bank's text (bank_path then only names it in messages and records): a bank made in
  // memory (Python's cambench.run) is hashed and parsed like a file.
  std::optional<std::string> bank_text;
  std::vector<std::string> policies;  // spec strings
  std::vector<std::string> plugins;   // shared libraries registering more policies (--plugin)
  std::uint64_t first_seed = 0;       // seeds first..last, both included
  std::uint64_t last_seed = 0;
  std::string out_dir;
  // One shard of the run (`--shard K/N`, for job arrays without MPI): the (scenario, seed) pairs
  // whose place in the run's order is K modulo N; merge_runs joins the N folders.
  int shard_index = 0;
  int shard_count = 1;
  BootstrapOptions bootstrap;
  // Where the policies' specs are looked up (plug-ins are loaded into it); null: the global registry.
  // Python's cambench.run passes one holding its Python policies as well.
  PolicyRegistry* registry = nullptr;
  // Asked on the calling thread after each row is written; false stops the run there (the rows so far
  // stay, and the same run resumes after them) and run_benchmark throws RunInterrupted. Python's
  // cambench.run checks for Ctrl-C here.
  std::function<bool()> keep_going;

  // What can be checked before reading anything: policies given, seeds in order, an output folder,
  // the shard in range, the job's and the bootstrap's options. The error names the option.
  bool IsValid(std::string* error) const;
};

// Thrown by run_benchmark when RunOptions::keep_going said stop.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The most episodes one run holds (its rows are kept in memory for the reports).
inline constexpr long kMaxRunEpisodes = 10'000'000;
// The most shards a run is cut into (RunOptions::shard_count).
inline constexpr int kMaxRunShards = 100'000;

struct RunReport {
  long episodes = 0;  // in the table
  long resumed = 0;   // found finished in the output folder
  long errors = 0;    // rows with status=error
  // This process was a worker of an MPI job (docs/cluster.md): it played episodes for rank 0, which
  // wrote every file; nothing above or below is filled here.
  bool served = false;
  std::string out_dir;                // the folder of the tables, as the run was given it
  std::vector<std::string> policies;  // canonical specs, in the table's order
  long scenarios = 0;
  long seeds = 0;
  int shard_index = 0, shard_count = 1;
  std::vector<long> errors_by_policy;  // beside `policies`

  // One line: the episodes, where they are, how many were found finished and how many failed.
  std::string BriefReport() const;
  // The brief line, then the run's shape, the failures of each policy and the files written.
  std::string FullReport() const;
};

// Throws UsageError for input that cannot run (exit 2), other exceptions for failures; nothing is
// written before every check has passed.
RunReport run_benchmark(const RunOptions& options);

// `cambench merge`: the folders of the N shards of one run (run with --shard K/N, every one finished)
// joined into `out_dir` with the episodes.csv, summary.csv and pairwise.csv of the same run unsharded,
// byte for byte. Throws UsageError for folders that are not the shards of one run (naming what
// differs), a missing, repeated or unfinished shard, or an `out_dir` that exists and is not empty.
struct MergeOptions : JobOptions {
  std::vector<std::string> shard_dirs;
  std::string out_dir;
  bool IsValid(std::string* error) const;  // shards and an output folder given
};
RunReport merge_runs(const MergeOptions& options);

// Called at each decision with what the policy saw and what it answered, before the step.
using DecisionObserver = std::function<void(const Observation&, const Action&, const Environment&)>;

// One episode: the policy played through the environment by play_episode with the runner's seeds for
// (scenario, seed), its predictions through `memo` when given (one per scenario and seed). Failures
// of the episode (propagation, the policy throwing) become an error row; the message says what
// happened.
EpisodeRow run_episode(Environment& environment, const PolicyRegistry& registry, const PolicyConfig& policy,
                       const Scenario& scenario, std::uint64_t seed, bool timings,
                       const DecisionObserver& observer = nullptr, PredictionMemo* memo = nullptr);

}  // namespace cambench
