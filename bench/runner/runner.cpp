#include "runner.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "cambench/core/build_info.h"
#include "cambench/core/files.h"
#include "cambench/core/random.h"
#include "cambench/policies/episode.h"
#include "cambench/policies/plugin.h"
#include "cambench/scenarios/scenario.h"
#include "files.h"
#include "progress.h"
#include "reports.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kStateFile = ".cambench-run.json";
constexpr const char* kEpisodes = "episodes.csv";
constexpr const char* kPartial = "episodes.csv.partial";

struct Task {
  std::size_t policy;
  std::size_t scenario;
  std::uint64_t seed;
};

// Everything that decides the rows: a resumed run must match it.
Json run_fingerprint(const RunOptions& o, const std::string& bank_bytes, std::size_t scenarios,
                     const std::vector<std::string>& policies, const std::vector<std::string>& details,
                     const EnvironmentOptions& env) {
  Json j;
  j["schema"] = "cambench.run/1";
  j["bank"] = {{"fnv1a64", hex64(fnv1a64(bank_bytes))}, {"scenarios", scenarios}};
  j["policies"] = policies;
  // What decides a policy beyond its spec (a model file's hash), for the policies that say.
  Json d = Json::object();
  for (std::size_t k = 0; k < policies.size(); ++k) {
    if (!details[k].empty()) d[policies[k]] = details[k];
  }
  j["policy_details"] = std::move(d);
  j["plugins"] = o.plugins;
  j["seeds"] = {{"first", o.first_seed}, {"last", o.last_seed}};
  j["preset"] = o.preset;
  Json e = Json::object();
  for (const auto& [key, value] : env.key_values()) e[key] = value;
  j["environment"] = std::move(e);
  j["timings"] = o.timings;
  j["bootstrap"] = {
      {"resamples", o.bootstrap.resamples}, {"seed", o.bootstrap.seed}, {"level", o.bootstrap.level}};
  return j;
}

// The rows already in a partial (or finished) table, checked against the tasks they must be; the byte
// length of the valid part (a line cut short by a kill is dropped).
std::vector<EpisodeRow> read_finished_rows(const fs::path& path, const std::vector<Task>& tasks,
                                           const std::vector<std::string>& policies,
                                           const std::vector<Scenario>& bank, std::uintmax_t* valid_bytes) {
  const std::string text = read_file(path);
  std::vector<EpisodeRow> rows;
  std::size_t pos = 0;
  int line_number = 0;
  *valid_bytes = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // cut short
    const std::string_view line(text.data() + pos, end - pos);
    ++line_number;
    const std::string where = path.string() + ":" + std::to_string(line_number) + ": ";
    if (line_number == 1) {
      if (line != episode_header())
        throw RunUsageError(where + "not a cambench episodes table (header differs)");
    } else {
      EpisodeRow row;
      try {
        row = parse_episode_line(line);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(where + e.what());
      }
      const std::size_t k = rows.size();
      if (k >= tasks.size() || row.policy != policies[tasks[k].policy] ||
          row.scenario_id != bank[tasks[k].scenario].id || row.seed != tasks[k].seed) {
        throw std::runtime_error(where + "row out of order for this run (policy, scenario_id or seed)");
      }
      rows.push_back(std::move(row));
    }
    pos = end + 1;
    *valid_bytes = pos;
  }
  return rows;
}

Json provenance(const RunOptions& o, const Json& fingerprint, const RunReport& report) {
  Json j;
  j["schema"] = "cambench.provenance/1";
  j["cambench"] = {{"version", o.build.version}, {"git_commit", o.build.commit}};
  j["build"] = {{"compiler", o.build.compiler}, {"build_type", o.build.build_type}, {"flags", o.build.flags}};
  Json libs = Json::object();
  for (const auto& [name, version] : library_versions()) libs[name] = version;
  libs["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                          std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                          std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  j["libraries"] = std::move(libs);
  j["command_line"] = o.command_line;
  j["bank_path"] = o.bank_path;
  j["run"] = fingerprint;
  j["registered_policies"] = PolicyRegistry::global().names();
  j["threads"] = o.threads;
  j["episodes"] = report.episodes;
  j["episodes_resumed"] = report.resumed;
  j["episodes_failed"] = report.errors;
  j["host"] = host_name();
  j["date_utc"] = utc_now();
  return j;
}

}  // namespace

EpisodeRow run_episode(Environment& env, const PolicyRegistry& registry, const PolicyConfig& config,
                       const Scenario& scenario, std::uint64_t seed, bool timings,
                       const DecisionObserver& observer) {
  EpisodeRow row;
  row.policy = config.spec().to_string();
  row.scenario_id = scenario.id;
  row.seed = seed;
  try {
    std::unique_ptr<Policy> policy = registry.make(config);
    EpisodeHooks hooks;
    hooks.on_decision = observer;
    const EpisodeSummary played =
        play_episode(env, *policy, scenario, EpisodeSeeds::for_scenario(scenario.id, seed), hooks);
    const EpisodeOutcome& out = *played.outcome;
    const auto v = [&](RewardComponent c) { return out.values[static_cast<std::size_t>(c)]; };
    row.return_value = out.reward.total;
    row.pc_total = out.pc_total;
    if (!std::isnan(out.min_miss_m)) row.min_miss_m = out.min_miss_m;
    row.collision = out.collision;
    row.dv_mps = out.dv_mps;
    row.n_burns = out.n_burns;
    row.da_m = v(RewardComponent::kA);
    row.de = v(RewardComponent::kE);
    row.di_rad = v(RewardComponent::kI);
    row.draan_rad = v(RewardComponent::kRaan);
    row.dargp_rad = v(RewardComponent::kArgp);
    row.thresholds_met = out.reward.thresholds_met;
    row.n_decisions = out.n_decisions;
    row.infeasible_actions = out.infeasible_actions;
    row.n_conjunctions = static_cast<int>(out.conjunctions.size());
    row.reward_components = out.reward.components;
    if (timings) row.decision_us_mean = 1e6 * played.decision_s / std::max(1, out.n_decisions);
    if (played.oracle) row.message = "oracle: the policy saw the true states";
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

EnvironmentOptions environment_options(const std::string& preset,
                                       const std::vector<std::pair<std::string, std::string>>& overrides) {
  EnvironmentOptions options;
  try {
    options = EnvironmentOptions::preset_by_name(preset);
  } catch (const std::invalid_argument& e) {
    throw RunUsageError(std::string("--preset: ") + e.what());
  }
  for (const auto& [key, value] : overrides) {
    try {
      options.set(key, value);
    } catch (const std::invalid_argument& e) {
      throw RunUsageError(std::string("--env: ") + e.what());
    }
  }
  std::string why;
  if (!options.IsValid(&why)) throw RunUsageError("--env: " + why);
  return options;
}

RunReport run_benchmark(const RunOptions& o) {
  // Everything is checked before anything is written.
  if (o.policies.empty()) throw RunUsageError("--policy: at least one policy is needed");
  if (o.threads < 1) throw RunUsageError("--threads: must be at least 1");
  if (o.last_seed < o.first_seed) throw RunUsageError("--seeds: the last seed is before the first");
  if (o.out_dir.empty()) throw RunUsageError("--out: a folder is needed");
  PolicyRegistry& registry = PolicyRegistry::global();
  for (const std::string& plugin : o.plugins) {
    try {
      load_plugin(plugin, registry);
    } catch (const PluginError& e) {
      throw RunUsageError(std::string("--plugin: ") + e.what());
    }
  }
  std::vector<PolicyConfig> configs;
  std::vector<std::string> policies;
  for (const std::string& spec : o.policies) {
    try {
      configs.push_back(registry.configure(spec));
    } catch (const std::invalid_argument& e) {
      throw RunUsageError(std::string("--policy: ") + e.what());
    }
    const std::string canonical = configs.back().spec().to_string();
    if (std::find(policies.begin(), policies.end(), canonical) != policies.end())
      throw RunUsageError("--policy: '" + canonical + "' is given twice");
    policies.push_back(canonical);
  }
  std::vector<std::string> details;
  for (const PolicyConfig& c : configs) {
    try {
      details.push_back(registry.describe(c));
    } catch (const std::invalid_argument& e) {
      throw RunUsageError(std::string("--policy: ") + e.what());
    }
  }
  const EnvironmentOptions env_options = environment_options(o.preset, o.environment);
  // Read once: the bytes hashed into the run record are the bytes parsed.
  const std::string bank_bytes = read_file(o.bank_path);
  const std::vector<Scenario> bank = parse_bank(bank_bytes, o.bank_path);
  if (bank.empty()) throw RunUsageError("--bank: " + o.bank_path + " holds no scenario");
  std::set<std::string> ids;
  for (const Scenario& s : bank) {
    if (!ids.insert(s.id).second)
      throw RunUsageError(o.bank_path + ": scenario id '" + s.id + "' appears twice");
  }

  std::vector<Task> tasks;
  for (std::size_t p = 0; p < policies.size(); ++p)
    for (std::size_t s = 0; s < bank.size(); ++s)
      for (std::uint64_t seed = o.first_seed;; ++seed) {
        tasks.push_back({p, s, seed});
        if (seed == o.last_seed) break;
      }

  // The output folder: new, or a run of this same configuration to resume.
  const fs::path dir(o.out_dir);
  const Json fingerprint = run_fingerprint(o, bank_bytes, bank.size(), policies, details, env_options);
  const fs::path state = dir / kStateFile, episodes = dir / kEpisodes, partial = dir / kPartial;
  std::vector<EpisodeRow> rows;
  std::uintmax_t valid_bytes = 0;
  bool finished = false;
  if (fs::exists(state)) {
    Json previous;
    try {
      previous = Json::parse(read_file(state));
    } catch (const Json::parse_error&) {
      throw RunUsageError(state.string() + ": not a cambench run record");
    }
    if (previous != fingerprint) {
      std::string differs;
      for (const auto& [key, value] : fingerprint.items()) {
        if (!previous.contains(key) || previous[key] != value) differs += (differs.empty() ? "" : ", ") + key;
      }
      throw RunUsageError(dir.string() + " holds a run with another configuration (" + differs +
                          " differ): give another --out, or delete it");
    }
    if (fs::exists(episodes)) {
      finished = true;
      rows = read_finished_rows(episodes, tasks, policies, bank, &valid_bytes);
    } else if (fs::exists(partial)) {
      rows = read_finished_rows(partial, tasks, policies, bank, &valid_bytes);
    }
  } else if (fs::exists(episodes) || fs::exists(partial)) {
    throw RunUsageError(dir.string() + " holds results without a run record: give another --out");
  }
  fs::create_directories(dir);
  if (!fs::exists(state)) write_file_atomically(state, fingerprint.dump(2) + "\n");

  RunReport report;
  report.resumed = static_cast<long>(rows.size());
  if (!finished) {
    // Continue the table: drop a line cut short, or start it with its header.
    if (valid_bytes == 0) {
      write_file_atomically(partial, episode_header() + "\n");
    } else {
      fs::resize_file(partial, valid_bytes);
    }
    std::FILE* table = std::fopen(partial.c_str(), "ab");
    if (!table) throw std::runtime_error(partial.string() + ": cannot be opened for appending");
    const std::size_t first = rows.size();
    std::vector<std::optional<EpisodeRow>> done(tasks.size());
    std::mutex mutex;
    std::condition_variable ready;
    std::atomic<std::size_t> next{first};
    std::exception_ptr failure;
    const auto work = [&] {
      try {
        Environment env(env_options);
        for (std::size_t k = next++; k < tasks.size(); k = next++) {
          const Task& t = tasks[k];
          EpisodeRow row = run_episode(env, registry, configs[t.policy], bank[t.scenario], t.seed, o.timings);
          std::lock_guard lock(mutex);
          done[k] = std::move(row);
          ready.notify_one();
        }
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = tasks.size();
        ready.notify_one();
      }
    };
    std::vector<std::thread> workers;
    const std::size_t remaining = tasks.size() - first;
    const int n_threads = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(o.threads), std::max<std::size_t>(remaining, 1)));
    workers.reserve(static_cast<std::size_t>(n_threads));
    for (int k = 0; k < n_threads; ++k) workers.emplace_back(work);
    Progress progress("cambench run", static_cast<long>(tasks.size()), static_cast<long>(first), o.progress);
    // Rows are written in task order as soon as the next one is done, and flushed: a killed run loses
    // only the rows still running.
    bool write_failed = false;
    for (std::size_t k = first; k < tasks.size(); ++k) {
      std::unique_lock lock(mutex);
      ready.wait(lock, [&] { return done[k].has_value() || failure; });
      if (!done[k]) break;
      EpisodeRow row = std::move(*done[k]);
      done[k].reset();
      lock.unlock();
      const std::string line = episode_line(row) + "\n";
      if (std::fputs(line.c_str(), table) < 0 || std::fflush(table) != 0) {
        write_failed = true;
        next = tasks.size();
        break;
      }
      rows.push_back(std::move(row));
      progress.update(static_cast<long>(rows.size()));
    }
    for (std::thread& w : workers) w.join();
    std::fclose(table);
    if (failure) std::rethrow_exception(failure);
    if (write_failed) throw std::runtime_error(partial.string() + ": write failed");
    progress.finish();
    fs::rename(partial, episodes);
  }
  report.episodes = static_cast<long>(rows.size());
  for (const EpisodeRow& r : rows) report.errors += !r.ok;
  write_file_atomically(dir / "summary.csv", summary_csv(rows, policies, o.bootstrap));
  write_file_atomically(dir / "pairwise.csv", pairwise_csv(rows, policies, o.bootstrap));
  write_file_atomically(dir / "provenance.json", provenance(o, fingerprint, report).dump(2) + "\n");
  return report;
}

}  // namespace cambench
