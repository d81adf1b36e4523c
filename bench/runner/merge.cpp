// `cambench merge`: the shards of one run (run --shard K/N) joined into the folder that run would have
// written unsharded. Shard K holds the (scenario, seed) pairs whose index in the run's order is K
// modulo N, each pair's rows consecutive and in order; so the run's order is the shards' pairs taken
// in turn, one from each shard.
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/runner/runner.h"
#include "provenance.h"
#include "reports.h"
#include "resumable_table.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

struct Shard {
  fs::path dir;
  int index = 0;
  std::vector<std::vector<EpisodeRow>> pairs;  // the rows of each (scenario, seed), in order
};

// The finished episodes.csv of a shard, its rows grouped by (scenario, seed).
std::vector<std::vector<EpisodeRow>> read_pairs(const fs::path& dir, std::optional<bool> timings) {
  const fs::path file = dir / "episodes.csv";
  if (!fs::exists(file)) {
    throw UsageError(dir.string() +
                     ": the shard is not finished (no episodes.csv): run it again with its "
                     "command, which resumes it");
  }
  const std::string text = read_file(file);
  std::vector<std::vector<EpisodeRow>> pairs;
  std::size_t at = 0;
  int line = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) throw UsageError(file.string() + ": the last line is cut short");
    const std::string_view content = std::string_view(text).substr(at, end - at);
    at = end + 1;
    if (++line == 1) {
      if (content != episode_header()) throw UsageError(file.string() + ":1: not an episodes.csv header");
      continue;
    }
    EpisodeRow row;
    try {
      row = parse_episode_line(content, timings);
    } catch (const std::invalid_argument& e) {
      throw UsageError(file.string() + ":" + std::to_string(line) + ": " + e.what());
    }
    if (pairs.empty() || pairs.back().front().scenario_id != row.scenario_id ||
        pairs.back().front().seed != row.seed)
      pairs.emplace_back();
    pairs.back().push_back(std::move(row));
  }
  return pairs;
}

// The shards named, checked to be the N shards of one run, each once, every one finished. (Its
// implicit constructor may only fail to allocate.)
struct ShardSet {  // NOLINT(bugprone-exception-escape)
  // The run's record without the shard: the same in every shard, and the merged folder's.
  Json run;
  int count = 0;
  std::map<int, Shard> shards;
};

ShardSet read_shards(const MergeOptions& o) {
  ShardSet set;
  for (const std::string& name : o.shard_dirs) {
    const fs::path dir = o.path(name);
    const std::optional<Json> record = read_run_record(dir);
    if (!record) throw UsageError(dir.string() + ": not a cambench run folder (no .cambench-run.json)");
    if (!record->contains("shard"))
      throw UsageError(dir.string() + ": a whole run, not a shard (run with --shard K/N)");
    Json base = *record;
    int index = -1, n = 0;
    try {
      index = base.at("shard").value("index", -1);
      n = base.at("shard").value("count", 0);
    } catch (const Json::exception&) {
      throw UsageError(dir.string() + ": its run record's shard is malformed");
    }
    base.erase("shard");
    if (set.shards.empty()) {
      set.run = base;
      set.count = n;
    } else if (base != set.run) {
      throw UsageError(dir.string() + " is a shard of another run than " +
                       set.shards.begin()->second.dir.string() + " (" + differing_fields(base, set.run) +
                       " differ)");
    } else if (n != set.count) {
      throw UsageError(dir.string() + " is shard " + std::to_string(index) + "/" + std::to_string(n) + ", " +
                       set.shards.begin()->second.dir.string() + " one of " + std::to_string(set.count));
    }
    if (index < 0 || index >= n) throw UsageError(dir.string() + ": its record has no valid shard index");
    if (set.shards.count(index)) {
      throw UsageError(dir.string() + " and " + set.shards.at(index).dir.string() + " are both shard " +
                       std::to_string(index) + "/" + std::to_string(set.count));
    }
    set.shards[index] = Shard{dir, index, read_pairs(dir, recorded_timings(base))};
  }
  std::string missing;
  for (int k = 0; k < set.count; ++k) {
    if (!set.shards.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!missing.empty())
    throw UsageError("shard(s) " + missing + " of " + std::to_string(set.count) + " are missing");
  return set;
}

// Every pair once (a shard's table copied over another's would repeat them); returns how many.
std::size_t count_pairs_once(const ShardSet& set) {
  std::size_t pairs = 0;
  std::set<std::pair<std::string, std::uint64_t>> seen;
  for (const auto& [k, shard] : set.shards) {
    pairs += shard.pairs.size();
    for (const auto& pair : shard.pairs) {
      if (!seen.emplace(pair.front().scenario_id, pair.front().seed).second) {
        throw UsageError(shard.dir.string() + "/episodes.csv: " + pair.front().scenario_id + ", seed " +
                         std::to_string(pair.front().seed) + " is in another shard too");
      }
    }
  }
  return pairs;
}

// What the run's record says the merged table holds.
struct RunShape {
  std::uint64_t pairs = 0;  // (scenario, seed) pairs
  std::vector<std::string> policies;
  BootstrapOptions bootstrap;
};

RunShape shape_of(const ShardSet& set) {
  RunShape shape;
  const Json& run = set.run;
  try {
    const auto seeds = run.at("seeds").at("last").get<std::uint64_t>() -
                       run.at("seeds").at("first").get<std::uint64_t>() + 1;
    shape.pairs = run.at("bank").at("scenarios").get<std::uint64_t>() * seeds;
    for (const auto& p : run.at("policies")) shape.policies.push_back(p.get<std::string>());
    shape.bootstrap.resamples = run.at("bootstrap").at("resamples").get<int>();
    shape.bootstrap.seed = run.at("bootstrap").at("seed").get<std::uint64_t>();
    shape.bootstrap.level = run.at("bootstrap").at("level").get<double>();
  } catch (const Json::exception& e) {
    throw UsageError(set.shards.begin()->second.dir.string() + ": its run record is malformed (" + e.what() +
                     ")");
  }
  return shape;
}

// The run's rows in its order: pair p of the run is pair p / N of shard p mod N, so every shard has as
// many as the first ones, or one fewer from some shard on; each pair one row of each policy.
std::vector<EpisodeRow> interleave(const ShardSet& set, const RunShape& shape) {
  std::vector<EpisodeRow> rows;
  const auto count = static_cast<std::size_t>(set.count);
  for (std::size_t p = 0; p < shape.pairs; ++p) {
    const Shard& shard = set.shards.at(static_cast<int>(p % count));
    const std::size_t j = p / count;
    if (j >= shard.pairs.size()) {
      throw UsageError(shard.dir.string() + ": shard " + std::to_string(shard.index) + " has " +
                       std::to_string(shard.pairs.size()) +
                       " (scenario, seed) pairs where the others imply more");
    }
    const std::vector<EpisodeRow>& pair = shard.pairs[j];
    bool whole = pair.size() == shape.policies.size();
    for (std::size_t k = 0; whole && k < pair.size(); ++k) whole = pair[k].policy == shape.policies[k];
    if (!whole) {
      throw UsageError(shard.dir.string() + "/episodes.csv: the rows of " + pair.front().scenario_id +
                       ", seed " + std::to_string(pair.front().seed) +
                       " are not one of each policy in the run's order");
    }
    rows.insert(rows.end(), pair.begin(), pair.end());
  }
  return rows;
}

}  // namespace

bool MergeOptions::IsValid(std::string* error) const {
  const char* why = shard_dirs.empty() ? "the shards' folders are needed"
                    : out_dir.empty()  ? "--out: a folder is needed"
                                       : nullptr;
  if (why && error) *error = why;
  return !why && JobOptions::IsValid(error);
}

RunReport merge_runs(const MergeOptions& o) {
  if (std::string why; !o.IsValid(&why)) throw UsageError(why);
  const fs::path out = o.path(o.out_dir);
  if (fs::exists(out) && !fs::is_empty(out))
    throw UsageError("--out: " + out.string() + " exists and is not empty: give a new folder");
  const ShardSet set = read_shards(o);
  const std::size_t pairs = count_pairs_once(set);
  const RunShape shape = shape_of(set);
  if (pairs != shape.pairs) {
    throw UsageError("the shards hold " + std::to_string(pairs) + " (scenario, seed) pairs, the run has " +
                     std::to_string(shape.pairs));
  }
  const std::vector<EpisodeRow> rows = interleave(set, shape);
  // Written as a run is: the record first, the table, then the reports.
  fs::create_directories(out);
  const FolderLock lock(out);
  write_run_record(out, set.run);
  std::string table = episode_header() + "\n";
  for (const EpisodeRow& row : rows) table += episode_line(row) + "\n";
  write_file_atomically(out / "episodes.csv", table);
  write_result_tables(out.string(), rows, shape.policies, shape.bootstrap);
  RunReport report;
  report.episodes = static_cast<long>(rows.size());
  for (const EpisodeRow& r : rows) report.errors += !r.ok;
  Json j = provenance_record("cambench.provenance/1", o.build, o.command_line);
  j["run"] = set.run;
  Json from = Json::array();
  for (const auto& [k, shard] : set.shards) from.push_back(shard.dir.string());
  j["merged_from"] = std::move(from);
  j["episodes"] = report.episodes;
  j["episodes_failed"] = report.errors;
  stamp_provenance(&j);
  write_file_atomically(out / "provenance.json", j.dump(2) + "\n");
  return report;
}

}  // namespace cambench
