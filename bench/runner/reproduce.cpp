#include "reproduce.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cambench/core/collision_probability.h"
#include "cambench/core/files.h"
#include "cambench/scenarios/generator.h"
#include "cambench/scenarios/scenario.h"
#include "files.h"
#include "training.h"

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
                                    std::uint64_t seed, const EnvironmentOptions& environment, bool* burned) {
  const PolicyRegistry& registry = PolicyRegistry::global();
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
  const PolicyConfig config = registry.configure(policy_spec);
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

void run_reproduction(const ReproduceOptions& o) {
  if (o.out_dir.empty()) throw RunUsageError("--out: a folder is needed");
  if (o.threads < 1) throw RunUsageError("--threads: must be at least 1");
  const ReproducePlan plan = o.quick ? ReproducePlan::quick() : ReproducePlan::full();
  const fs::path root = fs::absolute(o.out_dir);
  // Before the working directory changes; empty (none given) stays empty.
  const fs::path analysis_dir = o.analysis_dir.empty() ? fs::path() : fs::absolute(o.analysis_dir);
  fs::create_directories(root);
  // Everything inside is named relative to the folder (policy specs name their model files), so
  // that two reproductions in different folders write the same CSVs.
  const fs::path previous_cwd = fs::current_path();
  fs::current_path(root);
  struct RestoreCwd {
    fs::path path;
    ~RestoreCwd() {
      std::error_code ec;
      fs::current_path(path, ec);
    }
  } restore{previous_cwd};

  const auto started = std::chrono::steady_clock::now();
  Json steps = Json::array();
  const auto done = [&](const std::string& what, std::chrono::steady_clock::time_point since) {
    steps.push_back(
        {{"step", what},
         {"wall_s",
          std::round(10.0 * std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count()) /
              10.0}});
  };
  const int n_steps = o.analysis ? 7 : 6;
  const std::string many = "drqn-" + std::to_string(plan.training_scenarios) + "env";

  // 1. Banks: the randomised generator (threats and harmless passes, SPEC §14) for training and
  // evaluation, and one planted-hit scenario for the single-environment training.
  auto t = std::chrono::steady_clock::now();
  step_line(o.progress, 1, n_steps, "banks");
  fs::create_directories("banks");
  // A folder that holds other banks (a reproduction by another version or plan) holds trainings and
  // a run made on them: resuming there would mix the two, so it is refused.
  const auto write_new_bank = [&](const std::string& path, const std::vector<Scenario>& bank) {
    const std::string text = bank_text(bank);
    const std::optional<std::string> before = read_text_file(path);
    if (before && *before != text) {
      throw std::runtime_error((root / path).string() +
                               " is not the bank this reproduction generates (made by another version of "
                               "cambench, or with other options?): reproduce into a new --out folder");
    }
    write_file_atomically(path, text);
  };
  GeneratorOptions mixed;
  mixed.randomised = 1;
  write_new_bank("banks/train.jsonl", generate_bank(mixed, o.seed + 1, plan.training_scenarios, o.threads));
  write_new_bank("banks/heldout.jsonl", generate_bank(mixed, o.seed + 2, plan.heldout_scenarios, o.threads));
  write_new_bank("banks/one.jsonl", generate_bank(GeneratorOptions{}, o.seed + 3, 1, 1));
  done("banks", t);

  // 2-4. Trainings, kept when a previous (interrupted) reproduction finished them: the model file is
  // written last, after training.csv.
  const auto train = [&](int step, const std::string& what, const std::string& bank, const std::string& model,
                         int episodes, const std::string& sweep) {
    t = std::chrono::steady_clock::now();
    step_line(o.progress, step, n_steps, what);
    const fs::path dir = fs::path(model).parent_path();
    if (fs::exists(model) && fs::exists(dir / "training.csv") &&
        (sweep.empty() || fs::exists(dir / "sweep.csv"))) {
      step_line(o.progress, step, n_steps, what + ": finished before, kept");
    } else {
      TrainOptions to;
      to.policy = "drqn";
      to.bank_path = bank;
      to.episodes = episodes;
      to.seed = o.seed;
      to.model_path = model;
      to.checkpoint_every = sweep.empty() ? std::max(1, episodes / 4) : 0;
      to.sweep = sweep;
      to.threads = o.threads;
      to.timings = false;
      to.progress = o.progress;
      to.command_line = o.command_line;
      to.build = o.build;
      run_training(to);
    }
    done(what, t);
  };
  train(2, "drqn on 1 environment", "banks/one.jsonl", "drqn-1env/model.json", plan.episodes, "");
  train(3, "drqn on " + std::to_string(plan.training_scenarios) + " environments", "banks/train.jsonl",
        many + "/model.json", plan.episodes, "");
  train(4, "hyperparameter grid " + plan.sweep, "banks/train.jsonl", "sweep/model.json", plan.sweep_episodes,
        plan.sweep);

  // 5. Every policy on the held-out bank.
  t = std::chrono::steady_clock::now();
  step_line(o.progress, 5, n_steps, "benchmark on the held-out bank");
  RunOptions run;
  run.bank_path = "banks/heldout.jsonl";
  run.policies = {"noop",
                  "threshold",
                  "nlopt",
                  "cem",
                  "drqn(model=drqn-1env/model.json)",
                  "drqn(model=" + many + "/model.json)"};
  run.first_seed = 0;
  run.last_seed = static_cast<std::uint64_t>(plan.seeds - 1);
  run.threads = o.threads;
  run.preset = "paper";
  run.out_dir = "run";
  run.timings = false;
  run.progress = o.progress;
  run.command_line = o.command_line;
  run.build = o.build;
  run_benchmark(run);
  done("benchmark", t);

  // 6. The encounter of the first held-out scenario where the many-environment DRQN burned against a
  // real threat (noop above the Pc threshold), seed 0.
  t = std::chrono::steady_clock::now();
  step_line(o.progress, 6, n_steps, "encounter geometry");
  const std::vector<Scenario> heldout = read_bank("banks/heldout.jsonl");
  std::map<std::string, EpisodeRow> noop_rows;
  std::map<std::string, EpisodeRow> drqn_rows;
  {
    std::istringstream table(read_file("run/episodes.csv"));
    std::string line;
    std::getline(table, line);
    while (std::getline(table, line)) {
      EpisodeRow row = parse_episode_line(line);
      if (row.seed != 0) continue;
      if (row.policy == "noop") noop_rows[row.scenario_id] = row;
      if (row.policy == run.policies.back()) drqn_rows[row.scenario_id] = row;
    }
  }
  const EnvironmentOptions paper = EnvironmentOptions::preset_by_name("paper");
  const double pc_threshold = paper.thresholds[RewardComponent::kPc];
  std::string geometry = "{\"schema\": \"cambench.encounter/1\", \"burned\": false}\n";
  for (const Scenario& s : heldout) {
    const auto a = noop_rows.find(s.id);
    const auto b = drqn_rows.find(s.id);
    if (a == noop_rows.end() || b == drqn_rows.end() || !(a->second.pc_total > pc_threshold) ||
        b->second.n_burns == 0)
      continue;
    bool burned = false;
    const std::string text =
        encounter_geometry_json(s, run.policies.back(), 0, paper, &burned);  // noop, then drqn
    if (burned) {
      geometry = text;
      break;
    }
  }
  write_file_atomically("geometry.json", geometry);
  done("geometry", t);

  if (o.analysis) {
    t = std::chrono::steady_clock::now();
    step_line(o.progress, 7, n_steps, "figures and tables (analysis/)");
    run_script(o, analysis_dir, "reproduce_figures.py", root);
    run_script(o, analysis_dir, "reproduce_tables.py", root);
    done("analysis", t);
  }

  Json record;
  record["schema"] = "cambench.reproduce/1";
  record["quick"] = o.quick;
  record["seed"] = o.seed;
  record["plan"] = {{"training_scenarios", plan.training_scenarios},
                    {"heldout_scenarios", plan.heldout_scenarios},
                    {"seeds", plan.seeds},
                    {"episodes", plan.episodes},
                    {"sweep_episodes", plan.sweep_episodes},
                    {"sweep", plan.sweep},
                    {"policies", run.policies}};
  record["cambench"] = {{"version", o.build.version}, {"git_commit", o.build.commit}};
  record["command_line"] = o.command_line;
  record["threads"] = o.threads;
  record["steps"] = steps;
  record["wall_s"] =
      std::round(10.0 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()) /
      10.0;
  record["host"] = host_name();
  record["date_utc"] = utc_now();
  write_file_atomically("reproduce.json", record.dump(2) + "\n");
}

}  // namespace cambench
