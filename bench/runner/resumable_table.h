// A run folder's episodes.csv (design §11), written in task order with every row flushed, so that a
// killed run resumes where its file ends. The folder holds the run's record (.cambench-run.json, its
// fingerprint): a new folder is started, one holding the same run continues, any other is refused.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cambench/runner/episode_table.h"

namespace cambench {

// Which row a task writes.
struct RowKey {
  std::string policy;
  std::string scenario_id;
  std::uint64_t seed = 0;
};

// The record of the run a results folder holds (its fingerprint, `.cambench-run.json`); none when the
// folder has none. Throws UsageError for a record that is not JSON.
std::optional<nlohmann::ordered_json> read_run_record(const std::filesystem::path& dir);
void write_run_record(const std::filesystem::path& dir, const nlohmann::ordered_json& fingerprint);
// The top-level fields in which two run records differ (or that one of them lacks), joined by ", ":
// what a message refusing one for the other names.
std::string differing_fields(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b);
// Whether a run record's run measures decisions (its "timings"); none when it does not say.
std::optional<bool> recorded_timings(const nlohmann::ordered_json& record);

class ResumableTable {
 public:
  // Opens `dir` for the run `fingerprint` whose rows are `expected`, in order. Throws UsageError for a
  // folder of another run or of results without a record, std::runtime_error for a table whose rows
  // are not this run's. Creates the folder and the record when new.
  ResumableTable(const std::filesystem::path& dir, const nlohmann::ordered_json& fingerprint,
                 std::vector<RowKey> expected);
  ~ResumableTable();
  ResumableTable(const ResumableTable&) = delete;
  ResumableTable& operator=(const ResumableTable&) = delete;

  const std::vector<EpisodeRow>& rows() const { return rows_; }  // found before, then appended
  std::size_t resumed() const { return resumed_; }
  // The folder's episodes.csv exists and holds every row: the run finished before (nothing is
  // appended).
  bool finished() const { return finished_; }
  // The folder's episodes.csv existed but had lost rows (or ended inside one): it became the partial
  // table again, to be completed.
  bool cut_short() const { return cut_short_; }

  // Appends the next row, flushed; throws std::runtime_error when the write fails.
  void append(EpisodeRow row);
  // After the last row: the partial table becomes episodes.csv.
  void finish();

 private:
  void open_for_appending(std::uintmax_t valid_bytes);
  std::vector<EpisodeRow> read_rows(const std::filesystem::path& path, std::uintmax_t* valid_bytes) const;
  std::filesystem::path episodes_, partial_;
  std::vector<RowKey> expected_;
  std::optional<bool> timings_;  // whether the run measures decisions, as its record says
  std::vector<EpisodeRow> rows_;
  std::size_t resumed_ = 0;
  bool finished_ = false;  // episodes.csv exists, whole
  bool cut_short_ = false;
  std::FILE* file_ = nullptr;
};

}  // namespace cambench
