#include "cambench/runner/training.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>

#include "cambench/core/files.h"
#include "cambench/core/format.h"
#include "cambench/core/parallel.h"
#include "cambench/core/random.h"
#include "cambench/core/spec_string.h"
#include "cambench/policies/drqn.h"
#include "cambench/scenarios/scenario.h"
#include "progress.h"
#include "provenance.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

struct Job {
  Spec spec;  // canonical drqn spec
  DrqnOptions options;
  fs::path model_path;
  fs::path training_csv;
  fs::path checkpoints;
};

struct Shared {
  const TrainOptions& o;
  const std::vector<Scenario>& bank;
  const EnvironmentOptions& environment;
  std::string bank_hash;
};

std::string provenance_text(const Shared& s, const Job& job) {
  nlohmann::ordered_json j = provenance_record("cambench.training/1", s.o.build, s.o.command_line);
  j["policy"] = job.spec.to_string();
  j["bank"] = {{"path", s.o.bank_path}, {"fnv1a64", s.bank_hash}, {"scenarios", s.bank.size()}};
  j["preset"] = s.o.preset;
  stamp_provenance(&j);
  return j.dump();
}

// Trains one configuration; returns its rows.
std::vector<DrqnEpisodeRecord> train_one(const Shared& s, const Job& job, Progress* progress,
                                         std::mutex* progress_mutex, long* progress_done) {
  DrqnTrainer trainer(s.bank, s.environment, job.options, s.o.seed, s.o.episodes);
  const std::string provenance = provenance_text(s, job);
  const fs::path partial = job.training_csv.string() + ".partial";
  std::ofstream csv(partial, std::ios::binary | std::ios::trunc);
  if (!csv) throw std::runtime_error(partial.string() + ": cannot be written");
  csv << drqn_training_header() << "\n";
  std::vector<DrqnEpisodeRecord> rows;
  for (int e = 0; e < s.o.episodes; ++e) {
    rows.push_back(trainer.run_episode());
    csv << drqn_training_line(rows.back(), s.o.timings) << "\n";
    csv.flush();
    if (!csv) throw std::runtime_error(partial.string() + ": cannot be written");
    if (s.o.checkpoint_every > 0 && (e + 1) % s.o.checkpoint_every == 0 && e + 1 < s.o.episodes) {
      fs::create_directories(job.checkpoints);
      char name[32];
      std::snprintf(name, sizeof name, "episode-%06d.json", e + 1);
      write_file_atomically(job.checkpoints / name, trainer.model_json(provenance));
    }
    if (progress) {
      const std::lock_guard<std::mutex> lock(*progress_mutex);
      progress->update(++*progress_done);
    }
  }
  csv.close();
  write_file_atomically(job.model_path, trainer.model_json(provenance));
  fs::rename(partial, job.training_csv);
  return rows;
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
      throw UsageError("--sweep: '" + item + "' is not key=value1,value2,...");
    const std::string key = item.substr(0, eq);
    Grid next;
    for (const auto& point : grid) {
      for (std::string_view value : split(std::string_view(item).substr(eq + 1), ',')) {
        if (value.empty()) throw UsageError("--sweep: an empty value for '" + key + "'");
        auto p = point;
        p.emplace_back(key, std::string(value));
        next.push_back(std::move(p));
      }
    }
    grid = std::move(next);
  }
  return grid;
}

namespace {

// A path as training reads it: relative ones are in the training's folder.
fs::path in_base(const TrainOptions& o, const std::string& path) {
  const fs::path p(path);
  return o.base_dir.empty() || p.is_absolute() ? p : fs::path(o.base_dir) / p;
}

// A drqn spec with training parameters, checked, and its options.
std::pair<Spec, DrqnOptions> configure_drqn(const std::string& spec_text) {
  PolicyConfig c = [&] {
    try {
      return PolicyRegistry::global().configure(spec_text);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--policy: ") + e.what());
    }
  }();
  if (c.spec().name != "drqn")
    throw UsageError("--policy: only drqn(...) is trained, got '" + spec_text + "'");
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

// One training, or one per grid point under sweep/K/ beside the model.
std::vector<Job> plan_jobs(const TrainOptions& o, const fs::path& model, const Grid& grid) {
  const auto [base, base_options] = configure_drqn(o.policy);
  const fs::path dir = model.parent_path().empty() ? fs::path(".") : model.parent_path();
  if (grid.empty()) return {{base, base_options, model, dir / "training.csv", dir / "checkpoints"}};
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const auto [spec, options] = configure_drqn(with_overrides(base, grid[k]).to_string());
    const fs::path point = dir / "sweep" / std::to_string(k);
    jobs.push_back({spec, options, point / "model.json", point / "training.csv", point / "checkpoints"});
  }
  return jobs;
}

// Every job, `threads` at once; each one's rows and wall time.
std::vector<std::vector<DrqnEpisodeRecord>> train_all(const Shared& shared, const std::vector<Job>& jobs,
                                                      std::vector<double>* walls) {
  Progress progress("train", static_cast<long>(jobs.size()) * shared.o.episodes, 0, shared.o.progress);
  std::mutex progress_mutex;
  long progress_done = 0;
  std::vector<std::vector<DrqnEpisodeRecord>> results(jobs.size());
  walls->assign(jobs.size(), 0.0);
  parallel_for(jobs.size(), shared.o.threads, [&](std::size_t k) {
    const auto started = std::chrono::steady_clock::now();
    results[k] = train_one(shared, jobs[k], &progress, &progress_mutex, &progress_done);
    (*walls)[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  });
  progress.finish();
  return results;
}

// sweep.csv, one row per grid point, and the best point's model and training.csv as the result (the
// best final return wins, the first among ties).
void report_sweep(const TrainOptions& o, const Grid& grid, const std::vector<Job>& jobs,
                  const std::vector<std::vector<DrqnEpisodeRecord>>& results,
                  const std::vector<double>& walls, const fs::path& model, TrainReport* report) {
  std::string csv = "point";
  for (const auto& [key, value] : grid[0]) csv += "," + key;
  csv += ",policy,final_return,final_loss,wall_s\n";
  // Appended field by field: GCC 12 warns falsely (-Wrestrict) on "," + std::string temporaries.
  const auto field = [&csv](const std::string& text) {
    csv += ',';
    csv += text;
  };
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    SweepPoint p;
    p.values = grid[k];
    p.policy = jobs[k].spec.to_string();
    std::tie(p.final_return, p.final_loss) = final_means(results[k]);
    p.wall_s = walls[k];
    if (report->best < 0 ||
        p.final_return > report->sweep[static_cast<std::size_t>(report->best)].final_return)
      report->best = static_cast<int>(k);
    csv += std::to_string(k);
    for (const auto& [key, value] : p.values) field(csv_field(value));
    field(csv_field(p.policy));
    field(format_double(p.final_return));
    field(std::isnan(p.final_loss) ? std::string() : format_double(p.final_loss));
    csv += ',';
    if (o.timings) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.3f", p.wall_s);
      csv += buffer;
    }
    csv += "\n";
    report->sweep.push_back(std::move(p));
  }
  const fs::path dir = model.parent_path().empty() ? fs::path(".") : model.parent_path();
  write_file_atomically(dir / "sweep.csv", csv);
  const Job& best = jobs[static_cast<std::size_t>(report->best)];
  write_file_atomically(model, read_file(best.model_path));
  write_file_atomically(dir / "training.csv", read_file(best.training_csv));
  report->final_return = report->sweep[static_cast<std::size_t>(report->best)].final_return;
}

}  // namespace

TrainReport run_training(const TrainOptions& o) {
  if (o.episodes < 1) throw UsageError("--episodes: must be at least 1");
  if (o.model_path.empty()) throw UsageError("--out: a model file is needed");
  if (o.threads < 1) throw UsageError("--threads: must be at least 1");
  const fs::path model = in_base(o, o.model_path);
  const Grid grid = o.sweep.empty() ? Grid{} : parse_sweep(o.sweep);
  const std::vector<Job> jobs = plan_jobs(o, model, grid);
  const EnvironmentOptions environment = environment_options(o.preset, o.environment);
  const std::string bank_bytes = read_file(in_base(o, o.bank_path));
  const std::vector<Scenario> bank = parse_bank(bank_bytes, o.bank_path);
  if (bank.empty()) throw UsageError("--bank: " + o.bank_path + " holds no scenario");
  for (const Job& job : jobs)
    fs::create_directories(job.model_path.parent_path().empty() ? "." : job.model_path.parent_path());

  const Shared shared{o, bank, environment, hex64(fnv1a64(bank_bytes))};
  std::vector<double> walls;
  const std::vector<std::vector<DrqnEpisodeRecord>> results = train_all(shared, jobs, &walls);
  TrainReport report;
  report.episodes = o.episodes;
  if (grid.empty()) {
    report.final_return = final_means(results[0]).first;
  } else {
    report_sweep(o, grid, jobs, results, walls, model, &report);
  }
  return report;
}

}  // namespace cambench
