// `cambench reproduce` (design §14): the paper's experiments end to end in one folder — banks, the
// DRQN trained on 1 and on many environments, a hyperparameter grid, every policy on a held-out
// bank, the encounter geometry of one maneuver, then the analysis scripts' figures and tables — and
// the DRQN study's headline experiments (docs/drqn.md): single environments drawn from the training
// bank, several training seeds of the paper's and of the declared configuration, and all of them
// beside the controls on the first held-out scenarios. Inside
// the folder every path (banks, models in the policy specs, the run) is relative to it, so that two
// reproductions in different folders write the same CSVs; the working directory is left alone.
#pragma once

#include <cstdint>
#include <string>

#include "cambench/runner/runner.h"

namespace cambench {

struct ReproduceOptions {
  bool quick = false;  // minutes instead of the full sizes (ReproducePlan::quick)
  std::string out_dir;
  std::uint64_t seed = 2023;  // master seed of the banks, trainings and episodes
  int threads = 2;
  bool progress = true;
  bool analysis = true;  // run analysis/ (figures, tables) at the end
  std::string python = "/usr/bin/python3";
  std::string analysis_dir;  // the scripts' folder (the source tree's analysis/)
  std::string command_line;
  BuildInfo build;

  bool IsValid(std::string* error) const;  // an output folder, threads in 1..kMaxJobThreads
};

// The sizes of a reproduction.
struct ReproducePlan {
  int training_scenarios = 200;  // the "200 environments" bank (randomised generator)
  int heldout_scenarios = 1000;  // randomised, another seed
  int seeds = 3;                 // evaluation seeds 0..seeds-1
  int episodes = 200;            // per training (the paper's)
  int sweep_episodes = 100;      // per grid point
  std::string sweep = "tau=0.01,0.1,1;lr=1e-4,1e-3";
  // The study (docs/drqn.md): models per many-environment configuration (training seeds seed ..
  // seed + training_seeds - 1), single environments drawn from the training bank (its first ones),
  // and the held-out scenarios (the first ones, evaluation seed 0) all its models and the controls
  // play.
  int training_seeds = 5;
  int drawn_environments = 3;
  int study_scenarios = 300;
  // The configuration scripts/drqn_ablation.sh declared, chosen on its validation bank alone.
  std::string declared = "drqn(q_max=0,q_init=-1)";
  static ReproducePlan full();
  static ReproducePlan quick();
};

// One scenario's most dangerous true encounter under noop ("before") and the same debris' closest
// approach in the policy's episode ("after"), with the policy's first burn: JSON with both encounter
// planes (miss and the combined covariance the reward's Pc uses) in the "before" plane's axes.
// `burned`: the policy burned and the encounter exists. Relative files in the spec are in `base_dir`.
std::string encounter_geometry_json(const Scenario& scenario, const std::string& policy_spec,
                                    std::uint64_t seed, const EnvironmentOptions& environment, bool* burned,
                                    const std::string& base_dir = {});

// Throws UsageError for bad options, std::runtime_error for failures (a step's output names it).
void run_reproduction(const ReproduceOptions& options);

}  // namespace cambench
