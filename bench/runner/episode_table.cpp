#include "cambench/runner/episode_table.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"

namespace cambench {

namespace {

const std::vector<std::string>& columns() {
  static const std::vector<std::string> names = {"policy",         "scenario_id",  "seed",
                                                 "status",         "return",       "pc_total",
                                                 "min_miss_m",     "collision",    "dv_mps",
                                                 "n_burns",        "da_m",         "de",
                                                 "di_rad",         "draan_rad",    "dargp_rad",
                                                 "thresholds_met", "n_decisions",  "infeasible_actions",
                                                 "n_conjunctions", "reward_pc",    "reward_dv",
                                                 "reward_da",      "reward_de",    "reward_di",
                                                 "reward_draan",   "reward_dargp", "decision_us_mean",
                                                 "message"};
  return names;
}

}  // namespace

std::string episode_header() {
  std::string line;
  for (const std::string& c : columns()) line += (line.empty() ? "" : ",") + c;
  return line;
}

std::string episode_line(const EpisodeRow& r) {
  std::vector<std::string> f = {csv_field(r.policy), csv_field(r.scenario_id), std::to_string(r.seed),
                                r.ok ? "ok" : "error"};
  if (r.ok) {
    const auto b = [](bool v) { return std::string(v ? "1" : "0"); };
    f.insert(f.end(), {format_double(r.return_value), format_double(r.pc_total),
                       r.min_miss_m ? format_double(*r.min_miss_m) : "", b(r.collision),
                       format_double(r.dv_mps), std::to_string(r.n_burns), format_double(r.da_m),
                       format_double(r.de), format_double(r.di_rad), format_double(r.draan_rad),
                       format_double(r.dargp_rad), b(r.thresholds_met), std::to_string(r.n_decisions),
                       std::to_string(r.infeasible_actions), std::to_string(r.n_conjunctions)});
    for (double c : r.reward_components) f.push_back(format_double(c));
    f.push_back(r.decision_us_mean ? format_double(*r.decision_us_mean) : "");
  } else {
    f.insert(f.end(), columns().size() - 5, "");
  }
  std::string message = r.message;
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  f.push_back(csv_field(message));
  std::string line;
  for (std::size_t k = 0; k < f.size(); ++k) line += (k ? "," : "") + f[k];
  return line;
}

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (in_quotes) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        fields.back() += '"';
        ++k;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (in_quotes) throw std::invalid_argument("unterminated quoted field");
  return fields;
}

namespace {

const std::string& reward_column(int k) {
  static const std::size_t first = static_cast<std::size_t>(
      std::find(columns().begin(), columns().end(), "reward_pc") - columns().begin());
  return columns()[first + static_cast<std::size_t>(k)];
}

[[noreturn]] void refuse(const std::string& column, const std::string& what) {
  throw std::invalid_argument(column + ": " + what);
}

void at_least_zero(double value, const char* column) {
  if (value < 0) refuse(column, format_double(value) + " is negative");
}

// What an ok row's values must satisfy together (parse_episode_line's comment lists it).
void check_outcome(const EpisodeRow& r) {
  if (r.pc_total < 0 || r.pc_total > 1) refuse("pc_total", format_double(r.pc_total) + " is outside [0, 1]");
  if (r.min_miss_m) at_least_zero(*r.min_miss_m, "min_miss_m");
  at_least_zero(r.dv_mps, "dv_mps");
  at_least_zero(r.n_burns, "n_burns");
  at_least_zero(r.n_decisions, "n_decisions");
  at_least_zero(r.infeasible_actions, "infeasible_actions");
  at_least_zero(r.n_conjunctions, "n_conjunctions");
  const std::pair<double, const char*> deviations[] = {{r.da_m, "da_m"},
                                                       {r.de, "de"},
                                                       {r.di_rad, "di_rad"},
                                                       {r.draan_rad, "draan_rad"},
                                                       {r.dargp_rad, "dargp_rad"}};
  for (const auto& [value, column] : deviations) at_least_zero(value, column);
  if (r.n_burns > r.n_decisions)
    refuse("n_burns",
           std::to_string(r.n_burns) + " burns in " + std::to_string(r.n_decisions) + " decisions");
  if (r.infeasible_actions > r.n_decisions) {
    refuse("infeasible_actions",
           std::to_string(r.infeasible_actions) + " in " + std::to_string(r.n_decisions) + " decisions");
  }
  if ((r.n_burns == 0) != (r.dv_mps == 0)) {
    refuse("dv_mps", format_double(r.dv_mps) + " m/s with " + std::to_string(r.n_burns) +
                         " burns (fuel is used exactly when a burn is made)");
  }
  double total = 0.0;  // in the reward's own order, so that the sum is the written return bit for bit
  bool within = true;
  bool past = false;
  for (int k = 0; k < kRewardComponentCount; ++k) {
    const double c = r.reward_components[static_cast<std::size_t>(k)];
    const std::string& column = reward_column(k);
    if (c > 0) refuse(column, format_double(c) + " is positive (a reward is at most 0)");
    total += c;
    within = within && c >= -1.0;
    past = past || c <= -1.0;
  }
  if (total != r.return_value) {
    refuse("return", format_double(r.return_value) + " is not the sum of the reward columns (" +
                         format_double(total) + ")");
  }
  // Within its threshold a reward is -v/t >= -1; past it, below -1 (at -1 exactly only by rounding).
  if (r.thresholds_met ? !within : !past)
    refuse("thresholds_met",
           std::string(r.thresholds_met ? "1" : "0") + " disagrees with the reward columns");
  if (r.decision_us_mean) at_least_zero(*r.decision_us_mean, "decision_us_mean");
}

}  // namespace

EpisodeRow parse_episode_line(std::string_view line, std::optional<bool> timings) {
  const std::vector<std::string> f = split_csv_line(line);
  const auto& names = columns();
  if (f.size() != names.size()) {
    throw std::invalid_argument("expected " + std::to_string(names.size()) + " columns, found " +
                                std::to_string(f.size()));
  }
  std::size_t k = 0;
  const auto number = [&]() {
    const std::string& name = names[k];
    return parse_finite_double(f[k++], name);
  };
  const auto integer = [&]() {
    const std::string& name = names[k];
    return parse_integer(f[k++], name);
  };
  const auto flag = [&]() {
    const std::string& text = f[k];
    if (text != "0" && text != "1") throw std::invalid_argument(names[k] + ": expected 0 or 1");
    ++k;
    return text == "1";
  };
  EpisodeRow r;
  r.policy = f[k++];
  r.scenario_id = f[k++];
  const long long seed = integer();
  if (seed < 0) throw std::invalid_argument("seed: must not be negative");
  r.seed = static_cast<std::uint64_t>(seed);
  const std::string& status = f[k++];
  if (status != "ok" && status != "error") throw std::invalid_argument("status: expected ok or error");
  r.ok = status == "ok";
  if (r.ok) {
    r.return_value = number();
    r.pc_total = number();
    if (f[k].empty())
      ++k;
    else
      r.min_miss_m = number();
    r.collision = flag();
    r.dv_mps = number();
    r.n_burns = static_cast<int>(integer());
    r.da_m = number();
    r.de = number();
    r.di_rad = number();
    r.draan_rad = number();
    r.dargp_rad = number();
    r.thresholds_met = flag();
    r.n_decisions = static_cast<int>(integer());
    r.infeasible_actions = static_cast<int>(integer());
    r.n_conjunctions = static_cast<int>(integer());
    for (double& c : r.reward_components) c = number();
    if (f[k].empty())
      ++k;
    else
      r.decision_us_mean = number();
    check_outcome(r);
    if (timings && *timings != r.decision_us_mean.has_value()) {
      refuse("decision_us_mean", *timings ? "empty in a run that measures decisions"
                                          : "a timing in a run without timings (--no-timings)");
    }
  } else {
    for (std::size_t column = 4; column + 1 < names.size(); ++column) {
      if (!f[column].empty()) refuse(names[column], "filled in an error row (its outcome columns are empty)");
    }
    k = names.size() - 1;
    if (f[k].empty()) refuse("message", "empty in an error row (it says why the episode failed)");
  }
  r.message = f[k];
  return r;
}

}  // namespace cambench
