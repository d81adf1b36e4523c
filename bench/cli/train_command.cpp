#include "train_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "cambench/drqn/drqn.h"
#include "cambench/drqn/model_file.h"
#include "cambench/env/environment.h"
#include "cambench/runner/training.h"
#include "cli_common.h"

namespace cambench::cli {
namespace {

struct TrainArgs {
  std::string policy = "drqn";
  std::string bank;
  std::string episodes = "200";
  std::string seed = "0";
  std::string seeds;
  std::string out;
  std::string checkpoint_every = "50";
  std::string sweep;
  std::string eval_bank;
  std::string eval_every = "0";
  std::string eval_seed = "0";
  EpisodeArgs episode;
};

int run_train(const TrainArgs& args, const std::string& command_line) {
  TrainOptions o;
  static_cast<JobOptions&>(o) = job_options(args.episode, command_line);
  o.policy = args.policy;
  o.bank_path = args.bank;
  const long long episodes = parse_whole_number(args.episodes, "--episodes");
  if (episodes < 1 || episodes > 10000000) throw UsageError("--episodes: must be in 1..10000000");
  o.episodes = static_cast<int>(episodes);
  o.seed = parse_seed(args.seed);
  if (!args.seeds.empty()) {
    const auto [first, last] = parse_seed_range(args.seeds, "--seeds");
    if (last - first >= 1000) throw UsageError("--seeds: at most 1000 training seeds");
    o.seed = first;
    o.seeds = static_cast<int>(last - first + 1);
  }
  o.model_path = args.out;
  o.eval_bank_path = args.eval_bank;
  const long long eval_every = parse_whole_number(args.eval_every, "--eval-every");
  if (eval_every < 0 || eval_every > 10000000) throw UsageError("--eval-every: must be in 0..10000000");
  o.eval_every = static_cast<int>(eval_every);
  o.eval_seed = parse_seed(args.eval_seed, "--eval-seed");
  const long long every = parse_whole_number(args.checkpoint_every, "--checkpoint-every");
  if (every < 0) throw UsageError("--checkpoint-every: must be >= 0");
  o.checkpoint_every = static_cast<int>(every);
  o.sweep = args.sweep;
  const TrainReport report = run_training(o);
  if (report.served) return kExitOk;  // a worker of an MPI job: rank 0 reports
  std::cerr << "cambench train: " << report.episodes << " episode(s), mean return of the last fifth "
            << format_double(report.final_return);
  if (o.seeds > 1) {
    std::cerr << " (mean of " << o.seeds << " seeds); models in seed-" << o.seed << " .. seed-"
              << o.seed + static_cast<std::uint64_t>(o.seeds - 1) << "/, seeds.csv";
  } else {
    std::cerr << "; model " << args.out;
  }
  if (report.best >= 0) {
    std::cerr << " (best of " << report.sweep.size()
              << " sweep points: " << report.sweep[static_cast<std::size_t>(report.best)].policy << ")";
  }
  std::cerr << "\n";
  return kExitOk;
}

// Feature rows (drqn::q_values_csv); a bad row or none is a usage error.
int run_q_values(const std::string& model_path, const std::string& input_path) {
  DrqnModel model = DrqnModel::load(model_path);
  const std::optional<std::string> rows = read_text_file(input_path);
  if (!rows) throw std::runtime_error(input_path + ": cannot be read");
  try {
    std::cout << drqn::q_values_csv(model, *rows, input_path);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_train_command(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train a DRQN on a bank: MODEL.json, training.csv beside it, checkpoints/ (and sweep.csv)");
  cmd->add_option("--policy", args->policy,
                  "drqn spec with training parameters, e.g. drqn(lr=1e-4,batch=50)");
  cmd->add_option("--bank", args->bank, "Scenario bank (JSON Lines); episodes cycle through it")->required();
  cmd->add_option("--episodes", args->episodes, "Training episodes (default 200, the paper's)");
  auto* seed = cmd->add_option("--seed", args->seed,
                               "Master seed: initial weights, noise, exploration, replay (default 0)");
  cmd->add_option("--seeds", args->seeds,
                  "Training seeds A:B: one model each in seed-S/ beside MODEL.json's name, seeds.csv")
      ->excludes(seed);
  cmd->add_option("--eval-bank", args->eval_bank,
                  "Validation bank: greedy evaluation while training (eval.csv, eval_actions.csv)");
  cmd->add_option("--eval-every", args->eval_every, "Evaluate every K episodes (and before the first)");
  cmd->add_option("--eval-seed", args->eval_seed, "The evaluation episodes' seed (default 0)");
  cmd->add_option("--out", args->out, "Model file to write (JSON, PyTorch state_dict layout)")->required();
  cmd->add_option("--checkpoint-every", args->checkpoint_every,
                  "Write checkpoints/episode-N.json every N episodes (default 50; 0: none)");
  cmd->add_option("--sweep", args->sweep,
                  "Grid search, e.g. \"lr=1e-4,1e-3;batch=50,100\": one training per point under sweep/, "
                  "sweep.csv, and the best point's model as --out");
  add_episode_options(cmd, &args->episode, "Sweep points trained at once (default 1)",
                      "Leave wall_s empty, so that the CSVs are byte-reproducible");
  return [args, command_line] { return run_train(*args, command_line); };
}

std::function<int()> add_q_values_command(CLI::App& app) {
  auto model = std::make_shared<std::string>();
  auto input = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "q-values",
      "A model's Q-values for rows of features (CSV), the recurrent state carried from row to row");
  cmd->add_option("--model", *model, "Model file written by cambench train")->required();
  cmd->add_option("--input", *input, "CSV of feature rows (a header line is allowed)")->required();
  return [model, input] { return run_q_values(*model, *input); };
}

}  // namespace cambench::cli
