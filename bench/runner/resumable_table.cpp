#include "resumable_table.h"

#include "cambench/base/files.h"
#include "cambench/runner/common.h"

namespace cambench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kRecordFile = ".cambench-run.json";

}  // namespace

std::optional<Json> read_run_record(const fs::path& dir) {
  const fs::path record = dir / kRecordFile;
  if (!fs::exists(record)) return std::nullopt;
  try {
    return Json::parse(read_file(record));
  } catch (const Json::exception&) {
    throw UsageError(record.string() + ": not a cambench run record");
  }
}

void write_run_record(const fs::path& dir, const Json& fingerprint) {
  write_file_atomically(dir / kRecordFile, fingerprint.dump(2) + "\n");
}

std::string differing_fields(const Json& a, const Json& b) {
  std::string out;
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b.at(key) != value) out += (out.empty() ? "" : ", ") + key;
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) out += (out.empty() ? "" : ", ") + key;
  }
  return out;
}

namespace {

// Refuses a folder that holds another run (naming the fingerprint fields that differ) or results
// without a record; records a new run.
void check_or_write_record(const fs::path& dir, const Json& fingerprint, bool results_present) {
  const std::optional<Json> recorded = read_run_record(dir);
  if (!recorded) {
    if (results_present)
      throw UsageError(dir.string() + " holds results without a run record: give another --out");
    fs::create_directories(dir);
    write_run_record(dir, fingerprint);
    return;
  }
  if (*recorded == fingerprint) return;
  throw UsageError(dir.string() + " holds a run with another configuration (" +
                   differing_fields(fingerprint, *recorded) + " differ): give another --out, or delete it");
}

}  // namespace

std::optional<bool> recorded_timings(const Json& record) {
  const auto it = record.find("timings");
  if (it == record.end() || !it->is_boolean()) return std::nullopt;
  return it->get<bool>();
}

ResumableTable::ResumableTable(const fs::path& dir, const Json& fingerprint, std::vector<RowKey> expected)
    : episodes_(dir / "episodes.csv"),
      partial_(dir / "episodes.csv.partial"),
      expected_(std::move(expected)),
      timings_(recorded_timings(fingerprint)) {
  finished_ = fs::exists(episodes_);
  check_or_write_record(dir, fingerprint, finished_ || fs::exists(partial_));
  std::uintmax_t valid_bytes = 0;
  if (finished_) {
    rows_ = read_rows(episodes_, &valid_bytes);
    // A finished table that lost rows since (cut by hand, a copy that stopped, a full disk): its
    // valid rows are kept and the missing ones computed again, as for a killed run; taking it as
    // finished would rewrite the summaries over fewer episodes.
    if (rows_.size() != expected_.size() || valid_bytes != fs::file_size(episodes_)) {
      cut_short_ = true;
      fs::rename(episodes_, partial_);
      finished_ = false;
    }
  } else if (fs::exists(partial_)) {
    rows_ = read_rows(partial_, &valid_bytes);
  }
  resumed_ = rows_.size();
  if (!finished_) open_for_appending(valid_bytes);
}

ResumableTable::~ResumableTable() {
  if (file_) std::fclose(file_);
}

// The rows already in a table, checked against the tasks they must be; the byte length of the valid
// part (a line cut short by a kill is dropped).
std::vector<EpisodeRow> ResumableTable::read_rows(const fs::path& path, std::uintmax_t* valid_bytes) const {
  const std::string text = read_file(path);
  std::vector<EpisodeRow> rows;
  std::size_t pos = 0;
  int line_number = 0;
  *valid_bytes = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // cut short
    const std::string_view line(text.data() + pos, end - pos);
    const std::string where = path.string() + ":" + std::to_string(++line_number) + ": ";
    if (line_number == 1) {
      if (line != episode_header())
        throw UsageError(where + "not a cambench episodes table (header differs)");
    } else {
      EpisodeRow row;
      try {
        row = parse_episode_line(line, timings_);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(where + e.what());
      }
      const std::size_t k = rows.size();
      if (k >= expected_.size() || row.policy != expected_[k].policy ||
          row.scenario_id != expected_[k].scenario_id || row.seed != expected_[k].seed) {
        throw std::runtime_error(where + "row out of order for this run (policy, scenario_id or seed)");
      }
      rows.push_back(std::move(row));
    }
    pos = end + 1;
    *valid_bytes = pos;
  }
  return rows;
}

// Continues the partial table: drops a line cut short, or starts it with its header.
void ResumableTable::open_for_appending(std::uintmax_t valid_bytes) {
  if (valid_bytes == 0) {
    write_file_atomically(partial_, episode_header() + "\n");
  } else {
    fs::resize_file(partial_, valid_bytes);
  }
  file_ = std::fopen(partial_.c_str(), "ab");
  if (!file_) throw std::runtime_error(partial_.string() + ": cannot be opened for appending");
}

void ResumableTable::append(EpisodeRow row) {
  const std::string line = episode_line(row) + "\n";
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0)
    throw std::runtime_error(partial_.string() + ": write failed");
  rows_.push_back(std::move(row));
}

void ResumableTable::finish() {
  if (finished_) return;
  std::fclose(file_);
  file_ = nullptr;
  fs::rename(partial_, episodes_);
  finished_ = true;
}

}  // namespace cambench
