#include "cambench/runner/reproduce.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cambench/base/files.h"
#include "cambench/conjunction/collision_probability.h"
#include "cambench/policies/builtins.h"
#include "cambench/runner/cluster.h"
#include "cambench/runner/training.h"
#include "cambench/scenarios/generator.h"
#include "cambench/scenarios/scenario.h"
#include "provenance.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

ReproducePlan ReproducePlan::full() { return {}; }

ReproducePlan ReproducePlan::quick() {
  ReproducePlan p;
  p.training_scenarios = 20;
  p.heldout_scenarios = 40;
  p.seeds = 2;
  p.episodes = 100;
  p.sweep_episodes = 20;
  p.sweep = "tau=0.1,1;lr=1e-4,1e-3";
  p.training_seeds = 2;
  p.drawn_environments = 1;
  p.study_scenarios = 40;
  return p;
}

namespace {

Json plane_json(const ScoredConjunction& c, const Mat3& axes) {
  const Vec3 r = c.debris_at_tca.position_m - c.protected_at_tca.position_m;
  const Eigen::Matrix<double, 2, 3> a = axes.topRows<2>();
  const Eigen::Vector2d miss = a * r;
  const Eigen::Matrix2d cov = a * c.covariance_m2 * a.transpose();
  return {{"tca_s", c.tca_s},       {"miss_m", c.miss_m},    {"pc", c.pc},
          {"x_m", miss.x()},        {"y_m", miss.y()},       {"cov_xx_m2", cov(0, 0)},
          {"cov_xy_m2", cov(0, 1)}, {"cov_yy_m2", cov(1, 1)}};
}

// run() where `here`, then every process of the job agrees that it went well: a failure anywhere is
// rethrown everywhere (its own where it happened), so that none goes on alone.
void agreed(const std::string& what, bool here, const std::function<void()>& run) {
  std::exception_ptr failure;
  try {
    if (here) run();
  } catch (...) {
    failure = std::current_exception();
  }
  if (!all_processes_agree(!failure)) {
    if (failure) std::rethrow_exception(failure);
    throw std::runtime_error("reproduce: " + what + " failed in another process of the job");
  }
}

void step_line(bool progress, int step, int steps, const std::string& what) {
  if (progress) std::cerr << "cambench reproduce: [" << step << "/" << steps << "] " << what << "\n";
}

// A script of analysis/, run with the folder as its argument; its failure is ours.
void run_script(const ReproduceOptions& o, const fs::path& analysis_dir, const std::string& script,
                const fs::path& dir) {
  const fs::path path = analysis_dir / script;
  if (!fs::exists(path)) throw std::runtime_error(path.string() + ": the analysis script is missing");
  const auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string command = quote(o.python) + " " + quote(path.string()) + " " + quote(dir.string());
  const int status = std::system(command.c_str());
  if (status != 0)
    throw std::runtime_error(script + " failed (" + command + ", status " + std::to_string(status) + ")");
}

}  // namespace

std::string encounter_geometry_json(const Scenario& scenario, const std::string& policy_spec,
                                    std::uint64_t seed, const EnvironmentOptions& environment, bool* burned,
                                    const std::string& base_dir) {
  const PolicyRegistry& registry = global_policy_registry();
  Environment env(environment);
  *burned = false;
  Json j;
  j["schema"] = "cambench.encounter/1";
  j["scenario_id"] = scenario.id;
  j["seed"] = seed;
  // Before: noop's most dangerous true encounter (the highest Pc, then the smallest miss).
  const EpisodeRow noop = run_episode(env, registry, registry.configure("noop"), scenario, seed, false);
  if (!noop.ok) throw std::runtime_error("encounter geometry: " + scenario.id + ": " + noop.message);
  std::optional<ScoredConjunction> before;
  for (const ScoredConjunction& c : env.outcome().conjunctions) {
    if (!before || c.pc > before->pc || (c.pc == before->pc && c.miss_m < before->miss_m)) before = c;
  }
  // After: the policy's episode, its first burn, and the same debris' closest approach nearest in time.
  const PolicyConfig config = registry.configure(policy_spec, base_dir);
  j["policy"] = config.spec().to_string();
  Json burn;
  const DecisionObserver observer = [&](const Observation& obs, const Action& action, const Environment&) {
    if (!burn.is_null() || action.dv_mps.norm() == 0.0) return;
    burn = {{"decision", obs.decision},
            {"time_s", obs.time_s},
            {"dv_mps", {action.dv_mps.x(), action.dv_mps.y(), action.dv_mps.z()}},
            {"dv_frame", environment.dv_frame == EnvironmentOptions::DvFrame::kRtn ? "rtn" : "inertial"}};
  };
  const EpisodeRow row = run_episode(env, registry, config, scenario, seed, false, observer);
  if (!row.ok) throw std::runtime_error("encounter geometry: " + scenario.id + ": " + row.message);
  std::optional<ScoredConjunction> after;
  if (before) {
    for (const ScoredConjunction& c : env.outcome().closest_approaches) {
      if (c.debris == before->debris &&
          (!after || std::abs(c.tca_s - before->tca_s) < std::abs(after->tca_s - before->tca_s)))
        after = c;
    }
  }
  *burned = before && after && !burn.is_null();
  j["burned"] = *burned;
  j["outcome"] = {{"noop_pc_total", noop.pc_total},
                  {"pc_total", row.pc_total},
                  {"dv_mps", row.dv_mps},
                  {"n_burns", row.n_burns},
                  {"collision", row.collision}};
  if (*burned) {
    const Encounter enc = encounter_from_states(before->protected_at_tca, Mat3::Zero(), before->debris_at_tca,
                                                before->covariance_m2, before->hbr_m);
    j["burn"] = burn;
    j["debris"] = before->debris;
    j["hbr_m"] = before->hbr_m;
    j["axes"] = "x: noop's miss (normal to the relative velocity), z: the relative velocity, y = z x x";
    j["before"] = plane_json(*before, enc.axes);
    j["after"] = plane_json(*after, enc.axes);
  }
  return j.dump(2) + "\n";
}

namespace {

// A reproduction's folder, its plan, and the record of its steps (reproduce.json).
struct Reproduction {
  const ReproduceOptions& o;
  ReproducePlan plan;
  fs::path root;          // everything is written under it; the specs and tables name paths relative to it
  fs::path analysis_dir;  // the analysis scripts
  int steps = 0;
  Json record_steps = Json::array();
  std::string many;  // the many-environment DRQN's folder (the paper's configuration)

  // Runs step `what` (numbered, timed, recorded). In an MPI job every process runs the steps in
  // turn: a `spread` one (its runs and trainings) on all of them, any other on rank 0 alone (it
  // writes files); each ends with all of them agreeing that it went well, so that no process starts
  // a step on files that another is still writing, and a failure anywhere stops them all.
  void step(const std::string& what, const std::function<void()>& run, bool spread = false) {
    const auto start = std::chrono::steady_clock::now();
    step_line(o.progress && process_rank() == 0, static_cast<int>(record_steps.size()) + 1, steps, what);
    agreed("step '" + what + "'", spread || process_rank() == 0, run);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    record_steps.push_back({{"step", what}, {"wall_s", std::round(10.0 * wall_s) / 10.0}});
  }
  // What its trainings and its run share: the paper's preset, paths under the folder, no timings.
  JobOptions job() const {
    JobOptions j;
    j.preset = "paper";
    j.base_dir = root.string();
    j.threads = o.threads;
    j.timings = false;
    j.progress = o.progress && process_rank() == 0;
    j.command_line = o.command_line;
    j.build = o.build;
    return j;
  }
  std::string declared() const { return many + "-declared"; }
  // A configuration's model of training seed `k` (0-based) in `folder`: under seed-S/ with several.
  std::string model(const std::string& folder, int k) const {
    if (plan.training_seeds == 1) return folder + "/model.json";
    return folder + "/seed-" + std::to_string(o.seed + static_cast<std::uint64_t>(k)) + "/model.json";
  }
  static std::string drqn(const std::string& model) { return "drqn(model=" + model + ")"; }
  // The k-th (0-based) environment drawn from the training bank: its name, which its bank
  // (banks/NAME.jsonl), model folder (drqn-1env-NAME/) and noop run (study/NAME-noop/) carry.
  static std::string drawn(int k) { return "drawn-" + std::to_string(k + 1); }
  // The paper's comparison on the whole held-out bank: the planners, the controls and both DRQNs
  // (the many-environment one's first training seed).
  std::vector<std::string> policies() const {
    return {"noop",
            "threshold",
            "nlopt",
            "cem",
            "random",
            "blind",
            drqn("drqn-1env/model.json"),
            drqn(model(many, 0))};
  }
  // The study's run on the first held-out scenarios: the controls, every single-environment DRQN and
  // every training seed of both many-environment configurations (configurations.csv joins them).
  std::vector<std::string> study_policies() const {
    std::vector<std::string> p = {"noop", "threshold", "random", "blind", drqn("drqn-1env/model.json")};
    for (int k = 0; k < plan.drawn_environments; ++k)
      p.push_back(drqn("drqn-1env-" + drawn(k) + "/model.json"));
    for (const std::string& folder : {many, declared()}) {
      for (int k = 0; k < plan.training_seeds; ++k) p.push_back(drqn(model(folder, k)));
    }
    return p;
  }
};

// 1. Banks: the randomised generator (threats and harmless passes, design §14) for training and
// evaluation, one planted-hit scenario for the single-environment training, the training bank's
// first scenarios one per bank (single environments from the same distribution as the many), and the
// held-out bank's first scenarios for the study's run. A folder that holds
// other banks (a reproduction by another version or plan) holds trainings and a run made on them:
// resuming there would mix the two, so it is refused.
void write_banks(const Reproduction& r) {
  fs::create_directories(r.root / "banks");
  const auto write_new_bank = [&](const std::string& name, const std::vector<Scenario>& bank) {
    const fs::path path = r.root / "banks" / name;
    const std::string text = bank_text(bank);
    const std::optional<std::string> before = read_text_file(path);
    if (before && *before != text) {
      throw std::runtime_error(path.string() +
                               " is not the bank this reproduction generates (made by another version of "
                               "cambench, or with other options?): reproduce into a new --out folder");
    }
    write_file_atomically(path, text);
  };
  GeneratorOptions mixed;
  mixed.randomised = 1;
  const std::vector<Scenario> training =
      generate_bank(mixed, r.o.seed + 1, r.plan.training_scenarios, r.o.threads);
  const std::vector<Scenario> heldout =
      generate_bank(mixed, r.o.seed + 2, r.plan.heldout_scenarios, r.o.threads);
  write_new_bank("train.jsonl", training);
  write_new_bank("heldout.jsonl", heldout);
  write_new_bank("one.jsonl", generate_bank(GeneratorOptions{}, r.o.seed + 3, 1, 1));
  for (int k = 0; k < r.plan.drawn_environments; ++k)
    write_new_bank(Reproduction::drawn(k) + ".jsonl", {training[static_cast<std::size_t>(k)]});
  const auto study_end =
      heldout.begin() + std::min<std::ptrdiff_t>(r.plan.study_scenarios, std::ssize(heldout));
  write_new_bank("study.jsonl", std::vector<Scenario>(heldout.begin(), study_end));
}

// 2-5. A training (`seeds` training seeds from the master seed), kept when a previous (interrupted)
// reproduction finished it: the model file is written last, after training.csv, and seeds.csv after
// every seed's model.
void train(const Reproduction& r, const std::string& policy, const std::string& bank,
           const std::string& model, int episodes, const std::string& sweep, int seeds = 1) {
  const fs::path dir = (r.root / model).parent_path();
  const bool finished = seeds > 1 ? fs::exists(dir / "seeds.csv")
                                  : fs::exists(r.root / model) && fs::exists(dir / "training.csv") &&
                                        (sweep.empty() || fs::exists(dir / "sweep.csv"));
  if (finished) {
    step_line(r.o.progress, static_cast<int>(r.record_steps.size()) + 1, r.steps,
              model + ": finished before, kept");
    return;
  }
  TrainOptions to;
  static_cast<JobOptions&>(to) = r.job();
  to.policy = policy;
  to.bank_path = bank;
  to.episodes = episodes;
  to.seed = r.o.seed;
  to.seeds = seeds;
  to.model_path = model;
  to.checkpoint_every = sweep.empty() ? std::max(1, episodes / 4) : 0;
  to.sweep = sweep;
  run_training(to);
}

// 6. A benchmark of `policies` on `bank`, evaluation seeds 0 .. seeds - 1 (the held-out bank: every
// policy of the paper's comparison).
void benchmark(const Reproduction& r, const std::string& bank, const std::vector<std::string>& policies,
               int seeds, const std::string& out_dir) {
  RunOptions run;
  static_cast<JobOptions&>(run) = r.job();
  run.bank_path = bank;
  run.policies = policies;
  run.first_seed = 0;
  run.last_seed = static_cast<std::uint64_t>(seeds - 1);
  run.out_dir = out_dir;
  run_benchmark(run);
}

// 7. The study's run: every DRQN model beside the controls on the first held-out scenarios (seed 0),
// and noop on each drawn training environment (is it a threat?).
void study(const Reproduction& r) {
  benchmark(r, "banks/study.jsonl", r.study_policies(), 1, "study");
  for (int k = 0; k < r.plan.drawn_environments; ++k)
    benchmark(r, "banks/" + r.drawn(k) + ".jsonl", {"noop"}, 1, "study/" + r.drawn(k) + "-noop");
}

// 8. The encounter of the first held-out scenario where the many-environment DRQN burned against a
// real threat (noop above the Pc threshold), seed 0.
void write_geometry(const Reproduction& r) {
  const std::string drqn = r.policies().back();
  std::map<std::string, EpisodeRow> noop_rows;
  std::map<std::string, EpisodeRow> drqn_rows;
  std::istringstream table(read_file(r.root / "run" / "episodes.csv"));
  std::string line;
  std::getline(table, line);
  while (std::getline(table, line)) {
    EpisodeRow row = parse_episode_line(line);
    if (row.seed != 0) continue;
    if (row.policy == "noop") noop_rows[row.scenario_id] = row;
    if (row.policy == drqn) drqn_rows[row.scenario_id] = row;
  }
  const EnvironmentOptions paper = environment_options("paper", {});
  const double pc_threshold = paper.thresholds[RewardComponent::kPc];
  std::string geometry = "{\"schema\": \"cambench.encounter/1\", \"burned\": false}\n";
  for (const Scenario& s : read_bank((r.root / "banks" / "heldout.jsonl").string())) {
    const auto a = noop_rows.find(s.id);
    const auto b = drqn_rows.find(s.id);
    if (a == noop_rows.end() || b == drqn_rows.end() || !(a->second.pc_total > pc_threshold) ||
        b->second.n_burns == 0)
      continue;
    bool burned = false;
    const std::string text = encounter_geometry_json(s, drqn, 0, paper, &burned, r.root.string());
    if (burned) {
      geometry = text;
      break;
    }
  }
  write_file_atomically(r.root / "geometry.json", geometry);
}

void write_record(const Reproduction& r, double wall_s) {
  Json record = provenance_record("cambench.reproduce/1", r.o.build, r.o.command_line);
  record["quick"] = r.o.quick;
  record["seed"] = r.o.seed;
  record["plan"] = {{"training_scenarios", r.plan.training_scenarios},
                    {"heldout_scenarios", r.plan.heldout_scenarios},
                    {"seeds", r.plan.seeds},
                    {"episodes", r.plan.episodes},
                    {"sweep_episodes", r.plan.sweep_episodes},
                    {"sweep", r.plan.sweep},
                    {"policies", r.policies()},
                    {"training_seeds", r.plan.training_seeds},
                    {"drawn_environments", r.plan.drawn_environments},
                    {"study_scenarios", r.plan.study_scenarios},
                    {"declared", r.plan.declared},
                    {"study_policies", r.study_policies()}};
  record["threads"] = r.o.threads;
  record["steps"] = r.record_steps;
  record["wall_s"] = std::round(10.0 * wall_s) / 10.0;
  stamp_provenance(&record);
  write_file_atomically(r.root / "reproduce.json", record.dump(2) + "\n");
}

}  // namespace

bool ReproduceOptions::IsValid(std::string* error) const {
  JobOptions job;
  job.threads = threads;
  if (!out_dir.empty()) return job.IsValid(error);
  if (error) *error = "--out: a folder is needed";
  return false;
}

void run_reproduction(const ReproduceOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw UsageError(why);
  const ReproducePlan plan = o.quick ? ReproducePlan::quick() : ReproducePlan::full();
  Reproduction r{o,
                 plan,
                 fs::absolute(o.out_dir),
                 o.analysis_dir.empty() ? fs::path() : fs::absolute(o.analysis_dir),
                 o.analysis ? 10 : 9,
                 Json::array(),
                 "drqn-" + std::to_string(plan.training_scenarios) + "env"};
  std::optional<FolderLock> lock;  // its steps claim their own folders below it
  agreed("claiming " + r.root.string(), process_rank() == 0, [&] { lock.emplace(r.root); });
  const auto started = std::chrono::steady_clock::now();
  r.step("banks", [&] { write_banks(r); });
  const std::string n_env = std::to_string(plan.training_scenarios) + " environments";
  r.step(
      "drqn on 1 environment (a planted hit)",
      [&] { train(r, "drqn", "banks/one.jsonl", "drqn-1env/model.json", plan.episodes, ""); }, true);
  r.step(
      "drqn on each of " + std::to_string(plan.drawn_environments) +
          " environments drawn from the training bank",
      [&] {
        for (int k = 0; k < plan.drawn_environments; ++k)
          train(r, "drqn", "banks/" + r.drawn(k) + ".jsonl", "drqn-1env-" + r.drawn(k) + "/model.json",
                plan.episodes, "");
      },
      true);
  r.step(
      "drqn on " + n_env + ", " + std::to_string(plan.training_seeds) + " training seeds",
      [&] {
        train(r, "drqn", "banks/train.jsonl", r.many + "/model.json", plan.episodes, "", plan.training_seeds);
      },
      true);
  r.step(
      plan.declared + " on " + n_env + ", " + std::to_string(plan.training_seeds) + " training seeds",
      [&] {
        train(r, plan.declared, "banks/train.jsonl", r.declared() + "/model.json", plan.episodes, "",
              plan.training_seeds);
      },
      true);
  r.step(
      "hyperparameter grid " + plan.sweep,
      [&] { train(r, "drqn", "banks/train.jsonl", "sweep/model.json", plan.sweep_episodes, plan.sweep); },
      true);
  r.step(
      "benchmark on the held-out bank",
      [&] { benchmark(r, "banks/heldout.jsonl", r.policies(), plan.seeds, "run"); }, true);
  r.step(
      "study: every drqn model and the controls on " + std::to_string(plan.study_scenarios) +
          " held-out scenarios",
      [&] { study(r); }, true);
  r.step("encounter geometry", [&] { write_geometry(r); });
  if (o.analysis) {
    r.step("figures and tables (analysis/)", [&] {
      run_script(o, r.analysis_dir, "reproduce_figures.py", r.root);
      run_script(o, r.analysis_dir, "reproduce_tables.py", r.root);
      run_script(o, r.analysis_dir, "reproduce_study.py", r.root);
    });
  }
  if (process_rank() == 0)
    write_record(r, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
}

}  // namespace cambench
