// `cambench train`: trains a DRQN on a bank and writes the model file, training.csv beside it and
// periodic checkpoints; with a sweep, one training per grid point, sweep.csv, and the best point's
// model as the result.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cambench/runner/common.h"

namespace cambench {

// JobOptions::threads: sweep points and seeds trained at once (each is deterministic on its own); what
// the jobs running at once leave over goes to each one's learning step (drqn's `slices`); timings:
// training.csv's wall_s.
struct TrainOptions : JobOptions {
  std::string policy = "drqn";  // a drqn spec with training parameters
  std::string bank_path;
  int episodes = 200;
  std::uint64_t seed = 0;
  // Training seeds seed .. seed + seeds - 1, one model each in seed-S/ beside MODEL.json's name.
  int seeds = 1;
  std::string model_path;     // MODEL.json; training.csv, checkpoints/ and sweep/ go beside it
  int checkpoint_every = 50;  // episodes; 0: none
  // Grid search: "key=v1,v2;key2=w1,w2" over drqn parameters (every combination).
  std::string sweep;
  // Greedy evaluation while training: every `eval_every` episodes (and before the first) on each
  // scenario of this bank, with the run's seeds for `eval_seed`: eval.csv and eval_actions.csv beside
  // training.csv. Empty: none.
  std::string eval_bank_path;
  int eval_every = 0;
  std::uint64_t eval_seed = 0;

  // What can be checked before reading anything: episodes, seeds, a model path, evaluation given
  // whole, the job's options. The error names the option.
  bool IsValid(std::string* error) const;
};

struct SweepPoint {
  std::vector<std::pair<std::string, std::string>> values;  // the swept keys' values
  std::string policy;                                       // the full spec trained
  double final_return = 0.0;                                // mean return over the last fifth of the episodes
  double final_loss = 0.0;  // mean of the episodes' mean losses there (NaN without learning)
  double wall_s = 0.0;
};

struct TrainReport {
  int episodes = 0;
  double final_return = 0.0;
  std::vector<SweepPoint> sweep;  // empty without --sweep
  int best = -1;                  // index into sweep
  // This process was a worker of an MPI job (docs/cluster.md): it trained what rank 0 handed it, and
  // rank 0 wrote the reports; nothing above is filled.
  bool served = false;
};

// Throws UsageError for bad options (exit 2), std::runtime_error for failures.
TrainReport run_training(const TrainOptions& options);

// The grid of a --sweep text, in row-major order (the last key varies fastest); throws UsageError
// naming the malformed part.
using Grid = std::vector<std::vector<std::pair<std::string, std::string>>>;  // points of key=value pairs
Grid parse_sweep(const std::string& text);

}  // namespace cambench
