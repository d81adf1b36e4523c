#include "cambench/runner/episode_table.h"

#include <stdexcept>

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

EpisodeRow parse_episode_line(std::string_view line) {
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
  } else {
    k = names.size() - 1;
  }
  r.message = f[k];
  return r;
}

}  // namespace cambench
