#include "cambench/runner/runner.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/base/parallel.h"
#include "cambench/base/random.h"
#include "cambench/policies/builtins.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/plugin.h"
#include "cambench/runner/cluster.h"
#include "cambench/scenarios/scenario.h"
#include "progress.h"
#include "provenance.h"
#include "reports.h"
#include "resumable_table.h"
#include "task_farm.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

struct Task {
  std::size_t policy;
  std::size_t scenario;
  std::uint64_t seed;
};

PolicyRegistry& registry_of(const RunOptions& o) {
  return o.registry ? *o.registry : global_policy_registry();
}

// Everything a run needs, loaded and checked before anything is written.
struct RunPlan {
  std::vector<PolicyConfig> configs;
  std::vector<std::string> policies;  // canonical specs, the table's policy column
  std::vector<std::string> details;   // what decides a policy beyond its spec (PolicyInfo::describe)
  EnvironmentOptions environment;
  std::string bank_bytes;
  std::vector<Scenario> bank;
  std::vector<Task> tasks;
  Json fingerprint;
};

void configure_policies(const RunOptions& o, PolicyRegistry& registry, RunPlan* plan) {
  for (const std::string& plugin : o.plugins) {
    try {
      load_plugin(o.path(plugin).string(), registry);
    } catch (const PluginError& e) {
      throw UsageError(std::string("--plugin: ") + e.what());
    }
  }
  for (const std::string& spec : o.policies) {
    try {
      plan->configs.push_back(registry.configure(spec, o.base_dir));
      plan->details.push_back(registry.describe(plan->configs.back()));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--policy: ") + e.what());
    }
    const std::string canonical = plan->configs.back().spec().to_string();
    if (std::find(plan->policies.begin(), plan->policies.end(), canonical) != plan->policies.end())
      throw UsageError("--policy: " + quoted_value(canonical) + " is given twice");
    plan->policies.push_back(canonical);
  }
}

// Every policy built and started once on the bank's first scenario before anything is written: a
// value the policy refuses (threshold(pc=-1)), a model file that does not load or was trained on
// other features, is a usage error rather than a folder of error rows. A scenario the environment
// cannot start is left to the run, which reports it in its row.
void check_policies_start(const RunPlan& plan, const PolicyRegistry& registry) {
  Environment env(plan.environment);
  try {
    env.reset(plan.bank.front(), 0);
  } catch (const std::exception&) {
    return;
  }
  for (std::size_t k = 0; k < plan.configs.size(); ++k) {
    try {
      registry.make(plan.configs[k])->reset(episode_info(env, 0));
    } catch (const std::exception& e) {
      throw UsageError("--policy: " + plan.policies[k] + ": " + e.what());
    }
  }
}

// Read once: the bytes hashed into the run record are the bytes parsed.
void load_bank(const RunOptions& o, RunPlan* plan) {
  plan->bank_bytes = o.bank_text ? *o.bank_text : read_file(o.path(o.bank_path));
  plan->bank = parse_bank(plan->bank_bytes, o.bank_path);
  if (plan->bank.empty()) throw UsageError("--bank: " + o.bank_path + " holds no scenario");
  std::set<std::string> ids;
  for (const Scenario& s : plan->bank) {
    if (!ids.insert(s.id).second)
      throw UsageError(o.bank_path + ": scenario id " + quoted_value(s.id) + " appears twice");
  }
}

// Everything that decides the rows: a resumed run must match it.
Json run_fingerprint(const RunOptions& o, const RunPlan& plan) {
  Json j;
  j["schema"] = "cambench.run/1";
  j["bank"] = {{"fnv1a64", hex64(fnv1a64(plan.bank_bytes))}, {"scenarios", plan.bank.size()}};
  j["policies"] = plan.policies;
  Json d = Json::object();
  for (std::size_t k = 0; k < plan.policies.size(); ++k) {
    if (!plan.details[k].empty()) d[plan.policies[k]] = plan.details[k];
  }
  j["policy_details"] = std::move(d);
  j["plugins"] = o.plugins;
  j["seeds"] = {{"first", o.first_seed}, {"last", o.last_seed}};
  j["preset"] = o.preset;
  Json e = Json::object();
  for (const auto& [key, value] : plan.environment.key_values()) e[key] = value;
  j["environment"] = std::move(e);
  j["timings"] = o.timings;
  j["bootstrap"] = {
      {"resamples", o.bootstrap.resamples}, {"seed", o.bootstrap.seed}, {"level", o.bootstrap.level}};
  // Only for shards, so that an unsharded run's record is the one it always was.
  if (o.shard_count > 1) j["shard"] = {{"index", o.shard_index}, {"count", o.shard_count}};
  return j;
}

RunPlan plan_run(const RunOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw UsageError(why);
  RunPlan plan;
  configure_policies(o, registry_of(o), &plan);
  plan.environment = environment_options(o.preset, o.environment);
  load_bank(o, &plan);
  // Every row is held in memory until the reports are written (about 1 KB each).
  const long double episodes = static_cast<long double>(plan.policies.size()) * plan.bank.size() *
                               (static_cast<long double>(o.last_seed - o.first_seed) + 1.0L);
  if (episodes > kMaxRunEpisodes)
    throw UsageError("--seeds: the run would hold more than " + std::to_string(kMaxRunEpisodes) +
                     " episodes (policies x scenarios x seeds): split it over several --out folders");
  check_policies_start(plan, registry_of(o));
  // Scenario, seed, then policy: the policies of one (scenario, seed) run together and share their
  // predictions (PredictionMemo).
  // A shard keeps the pairs whose index in that order is its own modulo the shard count: round robin,
  // so that costly scenarios spread over the shards.
  const auto pairs = static_cast<long double>(plan.bank.size()) *
                     (static_cast<long double>(o.last_seed - o.first_seed) + 1.0L);
  if (o.shard_count > pairs)
    throw UsageError("--shard: " + std::to_string(o.shard_count) + " shards for " +
                     std::to_string(static_cast<long long>(pairs)) +
                     " (scenario, seed) pairs: at most one a pair");
  std::uint64_t pair = 0;
  for (std::size_t s = 0; s < plan.bank.size(); ++s)
    for (std::uint64_t seed = o.first_seed;; ++seed) {
      const bool ours =
          pair++ % static_cast<std::uint64_t>(o.shard_count) == static_cast<std::uint64_t>(o.shard_index);
      if (ours) {
        for (std::size_t p = 0; p < plan.policies.size(); ++p) plan.tasks.push_back({p, s, seed});
      }
      if (seed == o.last_seed) break;
    }
  plan.fingerprint = run_fingerprint(o, plan);
  return plan;
}

// Tasks [first, last) of one (scenario, seed): every policy in turn with one PredictionMemo.
std::vector<EpisodeRow> play_group(const RunOptions& o, const RunPlan& plan, std::size_t first,
                                   std::size_t last) {
  PredictionMemo memo;
  std::vector<EpisodeRow> rows;
  for (std::size_t k = first; k < last; ++k) {
    const Task& t = plan.tasks[k];
    Environment env(plan.environment);
    rows.push_back(run_episode(env, registry_of(o), plan.configs[t.policy], plan.bank[t.scenario], t.seed,
                               o.timings, nullptr, &memo));
  }
  return rows;
}

// Groups of consecutive tasks of one (scenario, seed) from task `first` on, as [begin, end) ranges; the
// first group may have lost its head to an earlier, interrupted run.
std::vector<std::pair<std::uint64_t, std::uint64_t>> remaining_groups(const RunPlan& plan,
                                                                      std::size_t first) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> groups;
  for (std::size_t k = first; k < plan.tasks.size(); ++k) {
    if (k == first || plan.tasks[k].scenario != plan.tasks[k - 1].scenario ||
        plan.tasks[k].seed != plan.tasks[k - 1].seed) {
      if (!groups.empty()) groups.back().second = k;
      groups.emplace_back(k, plan.tasks.size());
    }
  }
  return groups;
}

// The episodes not in the table yet, appended in task order: the groups of remaining_groups are played
// by worker threads (or, in an MPI job, by the other processes' threads) and appended in order as they
// finish.
void run_remaining(const RunOptions& o, const RunPlan& plan, ResumableTable* table) {
  const std::size_t first = table->rows().size();
  const auto groups = remaining_groups(plan, first);
  Progress progress("cambench run", static_cast<long>(plan.tasks.size()), static_cast<long>(first),
                    o.progress);
  bool stopped = false;
  const auto append = [&](std::vector<EpisodeRow>&& rows) {
    for (EpisodeRow& row : rows) table->append(std::move(row));
    progress.update(static_cast<long>(table->rows().size()));
    stopped = o.keep_going && !o.keep_going();
    return !stopped;
  };
  if (process_count() > 1) {
    // The rows travel as the lines episodes.csv holds, which read back exactly (as on resume).
    farm_items(groups, [&](std::size_t, std::string&& lines) {
      std::vector<EpisodeRow> rows;
      for (std::size_t at = 0; at < lines.size();) {
        const std::size_t end = lines.find('\n', at);
        rows.push_back(parse_episode_line(std::string_view(lines).substr(at, end - at)));
        at = end + 1;
      }
      return append(std::move(rows));
    });
  } else {
    std::vector<std::vector<EpisodeRow>> done(groups.size());
    parallel_for_ordered(
        0, groups.size(), o.threads,
        [&](std::size_t g) { done[g] = play_group(o, plan, groups[g].first, groups[g].second); },
        [&](std::size_t g) { return append(std::move(done[g])); });
  }
  progress.finish();
  if (stopped) {
    throw RunInterrupted("interrupted after " + std::to_string(table->rows().size()) + " of " +
                         std::to_string(plan.tasks.size()) + " episodes; the same run resumes from there");
  }
  table->finish();
}

// A process of an MPI job other than rank 0: plays the groups rank 0 hands it and writes nothing.
RunReport serve_run(const RunOptions& o) {
  std::optional<RunPlan> plan;
  serve_items(
      o.threads, [&] { plan.emplace(plan_run(o)); },
      [&](std::pair<std::uint64_t, std::uint64_t> group) {
        std::string lines;
        for (const EpisodeRow& row : play_group(o, *plan, group.first, group.second))
          lines += episode_line(row) + "\n";
        return lines;
      });
  RunReport report;
  report.served = true;
  return report;
}

void write_reports(const RunOptions& o, const RunPlan& plan, const fs::path& dir, const RunReport& report,
                   const std::vector<EpisodeRow>& rows) {
  write_result_tables(dir.string(), rows, plan.policies, o.bootstrap);
  Json j = provenance_record("cambench.provenance/1", o.build, o.command_line);
  j["bank_path"] = o.bank_path;
  j["run"] = plan.fingerprint;
  j["registered_policies"] = registry_of(o).names();
  j["threads"] = o.threads;
  j["processes"] = process_count();
  j["episodes"] = report.episodes;
  j["episodes_resumed"] = report.resumed;
  j["episodes_failed"] = report.errors;
  stamp_provenance(&j);
  write_file_atomically(dir / "provenance.json", j.dump(2) + "\n");
}

void fill_outcome(const EpisodeSummary& played, bool timings, EpisodeRow* row) {
  const EpisodeOutcome& out = *played.outcome;
  const auto v = [&](RewardComponent c) { return out.values[static_cast<std::size_t>(c)]; };
  row->return_value = out.reward.total;
  row->pc_total = out.pc_total;
  if (!std::isnan(out.min_miss_m)) row->min_miss_m = out.min_miss_m;
  row->collision = out.collision;
  row->dv_mps = out.dv_mps;
  row->n_burns = out.n_burns;
  row->da_m = v(RewardComponent::kA);
  row->de = v(RewardComponent::kE);
  row->di_rad = v(RewardComponent::kI);
  row->draan_rad = v(RewardComponent::kRaan);
  row->dargp_rad = v(RewardComponent::kArgp);
  row->thresholds_met = out.reward.thresholds_met;
  row->n_decisions = out.n_decisions;
  row->infeasible_actions = out.infeasible_actions;
  row->n_conjunctions = static_cast<int>(out.conjunctions.size());
  row->reward_components = out.reward.components;
  if (timings) row->decision_us_mean = 1e6 * played.decision_s / std::max(1, out.n_decisions);
  if (played.oracle) row->message = "oracle: the policy saw the true states";
}

}  // namespace

EpisodeRow run_episode(Environment& env, const PolicyRegistry& registry, const PolicyConfig& config,
                       const Scenario& scenario, std::uint64_t seed, bool timings,
                       const DecisionObserver& observer, PredictionMemo* memo) {
  EpisodeRow row;
  row.policy = config.spec().to_string();
  row.scenario_id = scenario.id;
  row.seed = seed;
  try {
    std::unique_ptr<Policy> policy = registry.make(config);
    EpisodeHooks hooks;
    hooks.on_decision = observer;
    fill_outcome(
        play_episode(env, *policy, scenario, EpisodeSeeds::for_scenario(scenario.id, seed), hooks, memo),
        timings, &row);
  } catch (const std::exception& e) {
    EpisodeRow failed;
    failed.policy = row.policy;
    failed.scenario_id = row.scenario_id;
    failed.seed = row.seed;
    row = std::move(failed);
    row.ok = false;
    row.message = e.what();
  }
  return row;
}

bool JobOptions::IsValid(std::string* error) const {
  if (threads >= 1 && threads <= kMaxJobThreads) return true;
  if (error) *error = "--threads: must be in 1.." + std::to_string(kMaxJobThreads);
  return false;
}

bool RunOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (policies.empty()) return fail("--policy: at least one policy is needed");
  if (!JobOptions::IsValid(error)) return false;
  if (last_seed < first_seed) return fail("--seeds: the last seed is before the first");
  if (out_dir.empty()) return fail("--out: a folder is needed");
  if (shard_count < 1 || shard_count > kMaxRunShards || shard_index < 0 || shard_index >= shard_count)
    return fail("--shard: K/N with 0 <= K < N <= " + std::to_string(kMaxRunShards));
  return bootstrap.IsValid(error);
}

EnvironmentOptions environment_options(const std::string& preset,
                                       const std::vector<std::pair<std::string, std::string>>& overrides) {
  EnvironmentOptions options;
  try {
    options = EnvironmentOptions::preset_by_name(preset);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--preset: ") + e.what());
  }
  apply_overrides(overrides, "--env", &options);
  return options;
}

namespace {

// The run in this process, or as rank 0 of an MPI job.
RunReport run_here(const RunOptions& o) {
  const RunPlan plan = plan_run(o);
  const fs::path dir = o.path(o.out_dir);
  const FolderLock lock(dir);  // a second run on the folder would interleave its rows with ours
  std::vector<RowKey> expected;
  expected.reserve(plan.tasks.size());
  for (const Task& t : plan.tasks)
    expected.push_back({plan.policies[t.policy], plan.bank[t.scenario].id, t.seed});
  ResumableTable table(dir, plan.fingerprint, std::move(expected));
  RunReport report;
  report.resumed = static_cast<long>(table.resumed());
  if (table.cut_short()) {
    std::cerr << "cambench run: " << (dir / "episodes.csv").string() << " held " << table.resumed() << " of "
              << plan.tasks.size()
              << " rows (cut short after the run finished?): computing the missing ones\n";
  }
  if (!table.finished()) {
    run_remaining(o, plan, &table);
  } else if (process_count() > 1) {
    farm_items({}, nullptr);  // nothing left to do: the workers are told so
  }
  report.episodes = static_cast<long>(table.rows().size());
  report.out_dir = o.out_dir;
  report.policies = plan.policies;
  report.scenarios = static_cast<long>(plan.bank.size());
  report.seeds = static_cast<long>(o.last_seed - o.first_seed + 1);
  report.shard_index = o.shard_index;
  report.shard_count = o.shard_count;
  report.errors_by_policy.assign(plan.policies.size(), 0);
  for (const EpisodeRow& r : table.rows()) {
    if (r.ok) continue;
    ++report.errors;
    const auto at = std::find(plan.policies.begin(), plan.policies.end(), r.policy);
    if (at != plan.policies.end())
      ++report.errors_by_policy[static_cast<std::size_t>(at - plan.policies.begin())];
  }
  write_reports(o, plan, dir, report, table.rows());
  return report;
}

}  // namespace

std::string RunReport::BriefReport() const {
  std::string s = std::to_string(episodes) + " episode(s) in " + out_dir + "/episodes.csv";
  if (resumed > 0) s += " (" + std::to_string(resumed) + " found finished)";
  if (errors > 0) s += ", " + std::to_string(errors) + " failed (status=error)";
  return s;
}

std::string RunReport::FullReport() const {
  std::string s = BriefReport() + "\n";
  s += "  " + std::to_string(policies.size()) + " policies x " + std::to_string(scenarios) + " scenarios x " +
       std::to_string(seeds) + " seeds";
  if (shard_count > 1)
    s += ", shard " + std::to_string(shard_index) + " of " + std::to_string(shard_count) +
         " (its share of them)";
  s += "\n";
  for (std::size_t k = 0; k < policies.size(); ++k) {
    s += "  " + policies[k];
    const long failed = k < errors_by_policy.size() ? errors_by_policy[k] : 0;
    if (failed > 0) s += ": " + std::to_string(failed) + " failed";
    s += "\n";
  }
  for (const char* file : {"episodes.csv", "summary.csv", "pairwise.csv", "provenance.json"})
    s += "  " + out_dir + "/" + file + "\n";
  return s;
}

RunReport run_benchmark(const RunOptions& o) {
  return lead_or_serve<RunReport>(
      process_rank(), process_count(), [&] { return run_here(o); }, [&] { return serve_run(o); });
}

}  // namespace cambench
