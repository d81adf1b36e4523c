// episodes.csv (design §11): one row per policy x scenario x seed, fixed columns, RFC 4180, written and
// read back exactly (numbers in their shortest round-trip form).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cambench/env/reward.h"

namespace cambench {

struct EpisodeRow {
  std::string policy;  // the policy's spec, canonical form
  std::string scenario_id;
  std::uint64_t seed = 0;
  bool ok = true;  // status "ok" or "error"
  double return_value = 0.0;
  double pc_total = 0.0;
  std::optional<double> min_miss_m;  // none: no closest approach at all
  bool collision = false;
  double dv_mps = 0.0;
  int n_burns = 0;
  double da_m = 0.0, de = 0.0, di_rad = 0.0, draan_rad = 0.0, dargp_rad = 0.0;
  bool thresholds_met = false;
  int n_decisions = 0;
  int infeasible_actions = 0;
  int n_conjunctions = 0;
  RewardValues reward_components{};        // each component's reward, design §8 order
  std::optional<double> decision_us_mean;  // none when timings are off (byte-reproducible files)
  std::string message;                     // why an episode failed; one line
};

// The header line (no newline) and one row as a line (no newline). Error rows leave the outcome
// columns empty.
std::string episode_header();
std::string episode_line(const EpisodeRow& row);
// Parses a line written by episode_line; throws std::invalid_argument naming the column. A row is
// checked as strictly as a bank line, since a resumed or merged table is taken as results: every
// value in its range (pc_total in [0, 1]; distances, fuel, deviations, counts and timings not
// negative; rewards not positive; burns and infeasible actions at most one a decision; fuel used
// exactly when burns were made), the return the sum of its reward columns as the reward adds them,
// thresholds_met agreeing with them (each reward within a threshold is at least -1), an error row's
// outcome columns empty with its message given. `timings`, when known, says whether the run measured
// decisions (a timing in a --no-timings run is refused, and a missing one in a timed run).
EpisodeRow parse_episode_line(std::string_view line, std::optional<bool> timings = std::nullopt);

// RFC 4180 fields of one line (quoted fields may hold commas and doubled quotes).
std::vector<std::string> split_csv_line(std::string_view line);

}  // namespace cambench
