#include "cambench/runner/training.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/base/parallel.h"
#include "cambench/base/random.h"
#include "cambench/base/spec_string.h"
#include "cambench/drqn/drqn.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/episode.h"
#include "cambench/runner/cluster.h"
#include "cambench/scenarios/scenario.h"
#include "progress.h"
#include "provenance.h"
#include "task_farm.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// The folder a file is in ("." for a bare name).
fs::path folder_of(const fs::path& file) {
  return file.parent_path().empty() ? fs::path(".") : file.parent_path();
}

struct Job {
  Spec spec;  // canonical drqn spec
  DrqnOptions options;
  std::uint64_t seed = 0;
  fs::path model_path;    // training.csv, eval.csv and checkpoints/ beside it
  std::size_t point = 0;  // in the grid
  fs::path dir() const { return folder_of(model_path); }
};

struct Shared {
  const TrainOptions& o;
  const std::vector<Scenario>& bank;
  const EnvironmentOptions& environment;
  std::string bank_hash;
  std::vector<Scenario> eval_bank;  // empty: no evaluation
  int learning_threads = 1;         // each trainer's, for its learning step's slices
};

// A CSV written row by row as NAME.partial and renamed when complete.
class PartialCsv {
 public:
  PartialCsv(fs::path path, const std::string& header)
      : path_(std::move(path)), partial_(path_.string() + ".partial") {
    out_.open(partial_, std::ios::binary | std::ios::trunc);
    write(header);
  }
  void write(const std::string& line) {
    out_ << line << "\n";
    out_.flush();
    if (!out_) throw std::runtime_error(partial_.string() + ": cannot be written");
  }
  void finish() {
    out_.close();
    fs::rename(partial_, path_);
  }

 private:
  fs::path path_, partial_;
  std::ofstream out_;
};

// The greedy network after `episode` training episodes on every scenario of the evaluation bank: a
// row of eval.csv, and the actions it chose, counted, as rows of eval_actions.csv.
void evaluate(const Shared& s, const DrqnTrainer& trainer, int episode, PartialCsv* eval,
              PartialCsv* actions) {
  std::vector<Action> grid;  // the actions the greedy policy chooses among
  for (int k = 0; k < kDiscreteActionCount; ++k) grid.push_back(discrete_action(k));
  std::map<int, long> counts;  // action index -> decisions
  double ret = 0.0, dv = 0.0, da = 0.0;
  int collisions = 0, met = 0, no_burn = 0;
  // One snapshot of the network for the whole evaluation (play_episode resets it each episode).
  const std::unique_ptr<Policy> policy = trainer.greedy_policy();
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation&, const Action& a, const Environment&) {
    for (int k = 0; k < kDiscreteActionCount; ++k) {
      const Action& g = grid[static_cast<std::size_t>(k)];
      if (g.dv_mps == a.dv_mps && g.wait_s == a.wait_s) {
        ++counts[k];
        break;
      }
    }
  };
  for (const Scenario& scenario : s.eval_bank) {
    Environment env(s.environment);
    const EpisodeOutcome& out =
        *play_episode(env, *policy, scenario, EpisodeSeeds::for_scenario(scenario.id, s.o.eval_seed), hooks)
             .outcome;
    ret += out.reward.total;
    collisions += out.collision;
    met += out.reward.thresholds_met;
    no_burn += out.n_burns == 0;
    dv += out.dv_mps;
    da += out.values[static_cast<std::size_t>(RewardComponent::kA)];
  }
  const double n = static_cast<double>(s.eval_bank.size());
  eval->write(std::to_string(episode) + "," + format_double(ret / n) + "," + format_double(collisions / n) +
              "," + format_double(met / n) + "," + format_double(no_burn / n) + "," + format_double(dv / n) +
              "," + format_double(da / n));
  for (const auto& [a, count] : counts) {
    const Action& g = grid[static_cast<std::size_t>(a)];
    actions->write(std::to_string(episode) + "," + std::to_string(a) + "," + format_double(g.dv_mps.x()) +
                   "," + format_double(g.dv_mps.y()) + "," + format_double(g.dv_mps.z()) + "," +
                   format_double(g.wait_s / 86400.0) + "," + std::to_string(count));
  }
}

std::string provenance_text(const Shared& s, const Job& job) {
  nlohmann::ordered_json j = provenance_record("cambench.training/1", s.o.build, s.o.command_line);
  j["policy"] = job.spec.to_string();
  j["bank"] = {{"path", s.o.bank_path}, {"fnv1a64", s.bank_hash}, {"scenarios", s.bank.size()}};
  j["preset"] = s.o.preset;
  stamp_provenance(&j);
  return j.dump();
}

// Mean return and loss over the last fifth of the episodes (at least one).
std::pair<double, double> final_means(const std::vector<DrqnEpisodeRecord>& rows) {
  const std::size_t n = std::max<std::size_t>(1, rows.size() / 5);
  double ret = 0.0;
  double loss = 0.0;
  int losses = 0;
  for (std::size_t k = rows.size() - n; k < rows.size(); ++k) {
    ret += rows[k].episode_return;
    if (!std::isnan(rows[k].mean_loss)) {
      loss += rows[k].mean_loss;
      ++losses;
    }
  }
  return {ret / static_cast<double>(n), losses ? loss / losses : std::numeric_limits<double>::quiet_NaN()};
}

// What the reports need of one training: its final means and wall time. Under MPI it travels from the
// rank that trained it as the three doubles' bytes.
struct JobResult {
  double final_return = 0.0;
  double final_loss = std::numeric_limits<double>::quiet_NaN();
  double wall_s = 0.0;
};

// Trains one configuration with one seed; returns its rows.
std::vector<DrqnEpisodeRecord> train_one(const Shared& s, const Job& job, Progress* progress,
                                         std::mutex* progress_mutex, long* progress_done) {
  DrqnTrainer trainer(s.bank, s.environment, job.options, job.seed, s.o.episodes);
  trainer.set_threads(s.learning_threads);
  const std::string provenance = provenance_text(s, job);
  PartialCsv csv(job.dir() / "training.csv", drqn_training_header());
  std::optional<PartialCsv> eval, actions;
  if (!s.eval_bank.empty()) {
    eval.emplace(job.dir() / "eval.csv",
                 "episode,return_mean,collision_rate,thresholds_met_rate,no_burn_rate,dv_mean_mps,da_mean_m");
    actions.emplace(job.dir() / "eval_actions.csv",
                    "episode,action,dv_r_mps,dv_t_mps,dv_n_mps,wait_days,decisions");
    evaluate(s, trainer, 0, &*eval, &*actions);
  }
  std::vector<DrqnEpisodeRecord> rows;
  // With drqn(envs=N) episodes come N at a time: a checkpoint or an evaluation falls due when a group
  // passes its multiple, and is made after that group (named by the episodes done then).
  const auto passed = [](int before, int after, int every) {
    return every > 0 && after / every > before / every;
  };
  while (trainer.episodes_done() < s.o.episodes) {
    const int before = trainer.episodes_done();
    for (DrqnEpisodeRecord& row : trainer.run_episodes()) {
      csv.write(drqn_training_line(row, s.o.timings));
      rows.push_back(std::move(row));
    }
    const int done = trainer.episodes_done();
    if (passed(before, done, s.o.checkpoint_every) && done < s.o.episodes) {
      fs::create_directories(job.dir() / "checkpoints");
      char name[32];
      std::snprintf(name, sizeof name, "episode-%06d.json", done);
      write_file_atomically(job.dir() / "checkpoints" / name, trainer.model_json(provenance));
    }
    if (eval && (passed(before, done, s.o.eval_every) || done == s.o.episodes))
      evaluate(s, trainer, done, &*eval, &*actions);
    if (progress) {
      const std::lock_guard<std::mutex> lock(*progress_mutex);
      *progress_done += done - before;
      progress->update(*progress_done);
    }
  }
  if (eval) {
    eval->finish();
    actions->finish();
  }
  csv.finish();
  write_file_atomically(job.model_path, trainer.model_json(provenance));
  return rows;
}

Spec with_overrides(Spec spec, const std::vector<std::pair<std::string, std::string>>& overrides) {
  for (const auto& [key, value] : overrides) {
    bool found = false;
    for (auto& [k, v] : spec.params) {
      if (k == key) {
        v = value;
        found = true;
      }
    }
    if (!found) spec.params.emplace_back(key, value);
  }
  return spec;
}

}  // namespace

Grid parse_sweep(const std::string& text) {
  Grid grid{{}};
  for (std::string_view part : split(text, ';')) {
    const std::string item(part);
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--sweep: " + quoted_value(item) + " is not key=value1,value2,...");
    const std::string key = item.substr(0, eq);
    Grid next;
    for (const auto& point : grid) {
      for (std::string_view value : split(std::string_view(item).substr(eq + 1), ',')) {
        if (value.empty()) throw UsageError("--sweep: an empty value for " + quoted_value(key));
        auto p = point;
        p.emplace_back(key, std::string(value));
        next.push_back(std::move(p));
      }
    }
    grid = std::move(next);
  }
  return grid;
}

bool TrainOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (episodes < 1) return fail("--episodes: must be at least 1");
  if (model_path.empty()) return fail("--out: a model file is needed");
  if (seeds < 1 || seeds > 1000) return fail("--seeds: between 1 and 1000 training seeds");
  if (eval_every < 0) return fail("--eval-every: must be positive");
  if (eval_bank_path.empty() != (eval_every == 0))
    return fail("--eval-bank and --eval-every go together (every K >= 1 episodes)");
  if (checkpoint_every < 0) return fail("--checkpoint-every: must not be negative");
  return JobOptions::IsValid(error);
}

namespace {

// A drqn spec with training parameters, checked, and its options.
std::pair<Spec, DrqnOptions> configure_drqn(const std::string& spec_text) {
  PolicyConfig c = [&] {
    try {
      return global_policy_registry().configure(spec_text);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--policy: ") + e.what());
    }
  }();
  if (c.spec().name != "drqn")
    throw UsageError("--policy: only drqn(...) is trained, got " + quoted_value(spec_text));
  for (const auto& [key, value] : c.spec().params) {
    if (key == "model")
      throw UsageError("--policy: 'model' is what training writes (--out), not a parameter");
  }
  try {
    return {c.spec(), DrqnOptions::from_config(c)};
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--policy: ") + e.what());
  }
}

// One training per grid point (under sweep/K/ beside the model; or the model itself without a grid)
// and training seed (under seed-S/ when there are several).
std::vector<Job> plan_jobs(const TrainOptions& o, const fs::path& model, const Grid& grid) {
  const auto [base, base_options] = configure_drqn(o.policy);
  const fs::path dir = folder_of(model);
  const Grid points = grid.empty() ? Grid{{}} : grid;
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto [spec, options] = grid.empty() ? std::make_pair(base, base_options)
                                              : configure_drqn(with_overrides(base, grid[k]).to_string());
    const fs::path point = grid.empty() ? dir : dir / "sweep" / std::to_string(k);
    for (int j = 0; j < o.seeds; ++j) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(j);
      const fs::path folder = o.seeds > 1 ? point / ("seed-" + std::to_string(seed)) : point;
      jobs.push_back({spec, options, seed, grid.empty() && o.seeds == 1 ? model : folder / "model.json", k});
    }
  }
  return jobs;
}

// One job trained here, timed.
JobResult train_and_time(const Shared& shared, const Job& job, Progress* progress, std::mutex* progress_mutex,
                         long* progress_done) {
  const auto started = std::chrono::steady_clock::now();
  const auto [ret, loss] = final_means(train_one(shared, job, progress, progress_mutex, progress_done));
  return {ret, loss, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()};
}

// Every job, `threads` at once here, or, in an MPI job, on the other ranks one at a time each.
std::vector<JobResult> train_all(const Shared& shared, const std::vector<Job>& jobs) {
  std::vector<JobResult> results(jobs.size());
  if (process_count() > 1) {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> items;
    for (std::size_t k = 0; k < jobs.size(); ++k) items.emplace_back(k, k + 1);
    farm_items(items, [&](std::size_t k, std::string&& bytes) {
      if (bytes.size() != sizeof(JobResult))
        throw std::runtime_error("train: a worker's result is malformed");
      std::memcpy(&results[k], bytes.data(), sizeof(JobResult));
      return true;
    });
    return results;
  }
  Progress progress("train", static_cast<long>(jobs.size()) * shared.o.episodes, 0, shared.o.progress);
  std::mutex progress_mutex;
  long progress_done = 0;
  parallel_for(jobs.size(), shared.o.threads, [&](std::size_t k) {
    results[k] = train_and_time(shared, jobs[k], &progress, &progress_mutex, &progress_done);
  });
  progress.finish();
  return results;
}

// The wall time as sweep.csv and seeds.csv write it (empty without timings).
std::string wall_text(bool timings, double wall_s) {
  if (!timings) return {};
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", wall_s);
  return buffer;
}

// seeds.csv beside the model with several seeds: one row per job of one grid point.
void report_seeds(const TrainOptions& o, const std::vector<Job>& jobs, const std::vector<JobResult>& results,
                  const fs::path& dir) {
  std::string csv = "point,seed,model,final_return,final_loss,wall_s\n";
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const double ret = results[k].final_return, loss = results[k].final_loss;
    csv += std::to_string(jobs[k].point) + "," + std::to_string(jobs[k].seed) + "," +
           csv_field(fs::relative(jobs[k].model_path, dir).string()) + "," + format_double(ret) + "," +
           (std::isnan(loss) ? std::string() : format_double(loss)) + "," +
           wall_text(o.timings, results[k].wall_s) + "\n";
  }
  write_file_atomically(dir / "seeds.csv", csv);
}

// sweep.csv, one row per grid point (its seeds' mean final return and loss, their total wall time);
// with one seed the best point's model and training.csv become the result (the best final return
// wins, the first among ties).
void report_sweep(const TrainOptions& o, const Grid& grid, const std::vector<Job>& jobs,
                  const std::vector<JobResult>& results, const fs::path& model, TrainReport* report) {
  std::string csv = "point";
  for (const auto& [key, value] : grid[0]) csv += "," + key;
  csv += ",policy,final_return,final_loss,wall_s\n";
  // Appended field by field: GCC 12 warns falsely (-Wrestrict) on "," + std::string temporaries.
  const auto field = [&csv](const std::string& text) {
    csv += ',';
    csv += text;
  };
  for (std::size_t k = 0; k < grid.size(); ++k) {
    SweepPoint p;
    p.values = grid[k];
    double loss_sum = 0.0;
    int losses = 0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (jobs[j].point != k) continue;
      p.policy = jobs[j].spec.to_string();
      const double ret = results[j].final_return, loss = results[j].final_loss;
      p.final_return += ret / o.seeds;
      if (!std::isnan(loss)) {
        loss_sum += loss;
        ++losses;
      }
      p.wall_s += results[j].wall_s;
    }
    p.final_loss = losses ? loss_sum / losses : std::numeric_limits<double>::quiet_NaN();
    if (report->best < 0 ||
        p.final_return > report->sweep[static_cast<std::size_t>(report->best)].final_return)
      report->best = static_cast<int>(k);
    csv += std::to_string(k);
    for (const auto& [key, value] : p.values) field(csv_field(value));
    field(csv_field(p.policy));
    field(format_double(p.final_return));
    field(std::isnan(p.final_loss) ? std::string() : format_double(p.final_loss));
    field(wall_text(o.timings, p.wall_s));
    csv += "\n";
    report->sweep.push_back(std::move(p));
  }
  const fs::path dir = folder_of(model);
  write_file_atomically(dir / "sweep.csv", csv);
  report->final_return = report->sweep[static_cast<std::size_t>(report->best)].final_return;
  if (o.seeds > 1) return;  // several models a point: nothing to copy
  const Job& best = jobs[static_cast<std::size_t>(report->best)];
  write_file_atomically(model, read_file(best.model_path));
  write_file_atomically(dir / "training.csv", read_file(best.dir() / "training.csv"));
}

void check_train_options(const TrainOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw UsageError(why);
}

// What every rank reads: the environment and the bank.
struct Inputs {
  EnvironmentOptions environment;
  std::vector<Scenario> bank;
  std::string bank_bytes;
};

Inputs read_inputs(const TrainOptions& o) {
  Inputs in;
  in.environment = environment_options(o.preset, o.environment);
  in.bank_bytes = read_file(o.path(o.bank_path));
  in.bank = parse_bank(in.bank_bytes, o.bank_path);
  if (in.bank.empty()) throw UsageError("--bank: " + o.bank_path + " holds no scenario");
  return in;
}

// What every job shares; `inputs` must outlive it.
Shared shared_of(const TrainOptions& o, const Inputs& inputs, const std::vector<Job>& jobs) {
  Shared shared{o, inputs.bank, inputs.environment, hex64(fnv1a64(inputs.bank_bytes)), {}};
  // The threads that the jobs running at once leave over go to each one's learning step; in an MPI
  // job every other rank trains one job at a time, on all its threads.
  const int at_once =
      process_rank() != 0
          ? 1
          : static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(o.threads), jobs.size()));
  shared.learning_threads = std::max(1, o.threads / std::max(1, at_once));
  if (!o.eval_bank_path.empty()) {
    shared.eval_bank = read_bank(o.path(o.eval_bank_path).string());
    if (shared.eval_bank.empty()) throw UsageError("--eval-bank: " + o.eval_bank_path + " holds no scenario");
  }
  return shared;
}

TrainReport train_here(const TrainOptions& o) {
  check_train_options(o);
  const fs::path model = o.path(o.model_path);
  const Grid grid = o.sweep.empty() ? Grid{} : parse_sweep(o.sweep);
  const std::vector<Job> jobs = plan_jobs(o, model, grid);
  const Inputs inputs = read_inputs(o);
  const Shared shared = shared_of(o, inputs, jobs);
  // Everything is read and checked; now the folders, claimed (two trainings into one would race).
  const FolderLock lock(folder_of(model));
  for (const Job& job : jobs) fs::create_directories(job.dir());
  const std::vector<JobResult> results = train_all(shared, jobs);
  TrainReport report;
  report.episodes = o.episodes;
  const fs::path dir = folder_of(model);
  if (o.seeds > 1) report_seeds(o, jobs, results, dir);
  if (!grid.empty()) {
    report_sweep(o, grid, jobs, results, model, &report);
  } else {
    for (const JobResult& r : results) report.final_return += r.final_return / o.seeds;
  }
  return report;
}

// A rank other than 0 of an MPI job: trains the jobs rank 0 hands it (into their folders, which rank 0
// made) and writes no report.
TrainReport serve_training(const TrainOptions& o) {
  std::optional<Inputs> inputs;
  std::optional<Shared> shared;
  std::vector<Job> jobs;
  const auto prepare = [&] {
    check_train_options(o);
    jobs = plan_jobs(o, o.path(o.model_path), o.sweep.empty() ? Grid{} : parse_sweep(o.sweep));
    inputs.emplace(read_inputs(o));
    shared.emplace(shared_of(o, *inputs, jobs));
  };
  serve_items(1, prepare, [&](std::pair<std::uint64_t, std::uint64_t> item) {
    const JobResult r =
        train_and_time(*shared, jobs.at(static_cast<std::size_t>(item.first)), nullptr, nullptr, nullptr);
    return std::string(reinterpret_cast<const char*>(&r), sizeof r);
  });
  TrainReport report;
  report.served = true;
  return report;
}

}  // namespace

TrainReport run_training(const TrainOptions& o) {
  return lead_or_serve<TrainReport>(
      process_rank(), process_count(), [&] { return train_here(o); }, [&] { return serve_training(o); });
}

}  // namespace cambench
