#include "reports.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string_view>
#include <utility>

#include "cambench/base/files.h"
#include "cambench/base/format.h"

namespace cambench {

namespace {

std::string field(double v) { return std::isnan(v) ? "" : format_double(v); }

// A policy's successful episodes grouped by scenario (in the order scenarios first appear).
struct Grouped {
  std::vector<std::vector<const EpisodeRow*>> groups;
  std::vector<int> sizes() const {
    std::vector<int> s;
    for (const auto& g : groups) s.push_back(static_cast<int>(g.size()));
    return s;
  }
};

Grouped group_by_scenario(const std::vector<EpisodeRow>& rows, const std::string& policy) {
  Grouped g;
  std::map<std::string, std::size_t> index;
  for (const EpisodeRow& r : rows) {
    if (r.policy != policy || !r.ok) continue;
    const auto [it, added] = index.emplace(r.scenario_id, g.groups.size());
    if (added) g.groups.emplace_back();
    g.groups[it->second].push_back(&r);
  }
  return g;
}

}  // namespace

std::string summary_csv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& policies,
                        const BootstrapOptions& bootstrap) {
  std::string out =
      "policy,n,n_error,return_mean,return_mean_ci_low,return_mean_ci_high,return_median,return_iqm,"
      "return_iqm_ci_low,return_iqm_ci_high,collision_rate,collision_rate_ci_low,collision_rate_ci_high,"
      "thresholds_met_rate,pc_total_mean,dv_mean_mps,abs_da_mean_m,decision_us_mean\n";
  for (const std::string& policy : policies) {
    const Grouped g = group_by_scenario(rows, policy);
    std::vector<double> returns, pcs, dvs, das, latencies;
    long collisions = 0, met = 0, errors = 0;
    for (const EpisodeRow& r : rows) {
      if (r.policy != policy) continue;
      if (!r.ok) {
        ++errors;
        continue;
      }
      returns.push_back(r.return_value);
      pcs.push_back(r.pc_total);
      dvs.push_back(r.dv_mps);
      das.push_back(r.da_m);
      if (r.decision_us_mean) latencies.push_back(*r.decision_us_mean);
      collisions += r.collision;
      met += r.thresholds_met;
    }
    const auto n = static_cast<long>(returns.size());
    const auto resampled = [&](double (*statistic)(std::span<const double>)) {
      return bootstrap_interval(
          g.sizes(),
          [&](const std::vector<Pick>& picks) {
            std::vector<double> v;
            v.reserve(picks.size());
            for (const Pick& p : picks)
              v.push_back(g.groups[static_cast<std::size_t>(p.group)][static_cast<std::size_t>(p.member)]
                              ->return_value);
            return statistic(v);
          },
          bootstrap);
    };
    const Interval mean_ci = resampled(&mean);
    const Interval iqm_ci = resampled(&interquartile_mean);
    const Interval collision_ci = wilson_interval(collisions, n);
    const double nn = static_cast<double>(n);
    out += csv_field(policy) + "," + std::to_string(n) + "," + std::to_string(errors) + "," +
           field(mean(returns)) + "," + field(mean_ci.low) + "," + field(mean_ci.high) + "," +
           field(median(returns)) + "," + field(interquartile_mean(returns)) + "," + field(iqm_ci.low) + "," +
           field(iqm_ci.high) + "," + field(n ? static_cast<double>(collisions) / nn : NAN) + "," +
           field(collision_ci.low) + "," + field(collision_ci.high) + "," +
           field(n ? static_cast<double>(met) / nn : NAN) + "," + field(mean(pcs)) + "," + field(mean(dvs)) +
           "," + field(mean(das)) + "," + field(latencies.size() == returns.size() ? mean(latencies) : NAN) +
           "\n";
  }
  return out;
}

std::string pairwise_csv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& policies,
                         const BootstrapOptions& bootstrap) {
  std::string out =
      "policy_a,policy_b,n_pairs,prob_improvement,ci_low,ci_high,burn_agreement,burn_agreement_ci_low,"
      "burn_agreement_ci_high\n";
  // Returns by (scenario, seed) for each policy, and whether it burned.
  std::vector<std::map<std::pair<std::string, std::uint64_t>, double>> by_key(policies.size());
  std::vector<std::map<std::pair<std::string, std::uint64_t>, bool>> burned(policies.size());
  for (const EpisodeRow& r : rows) {
    if (!r.ok) continue;
    for (std::size_t p = 0; p < policies.size(); ++p) {
      if (r.policy != policies[p]) continue;
      by_key[p][{r.scenario_id, r.seed}] = r.return_value;
      burned[p][{r.scenario_id, r.seed}] = r.n_burns > 0;
    }
  }
  // The scenario order of the rows, for grouping pairs.
  std::vector<std::string> scenario_order;
  std::map<std::string, std::size_t> scenario_index;
  for (const EpisodeRow& r : rows) {
    if (scenario_index.emplace(r.scenario_id, scenario_order.size()).second)
      scenario_order.push_back(r.scenario_id);
  }
  for (std::size_t a = 0; a < policies.size(); ++a) {
    for (std::size_t b = 0; b < policies.size(); ++b) {
      if (a == b) continue;
      std::vector<std::vector<std::pair<double, double>>> groups(scenario_order.size());
      std::vector<double> ra, rb;
      int agree = 0;  // pairs where both burned or neither did
      for (const auto& [key, value] : by_key[a]) {
        const auto other = by_key[b].find(key);
        if (other == by_key[b].end()) continue;
        groups[scenario_index.at(key.first)].emplace_back(value, other->second);
        if (burned[a].at(key) == burned[b].at(key)) ++agree;
      }
      std::vector<std::vector<std::pair<double, double>>> kept;
      for (auto& g : groups) {
        if (g.empty()) continue;
        for (const auto& [x, y] : g) {
          ra.push_back(x);
          rb.push_back(y);
        }
        kept.push_back(std::move(g));
      }
      std::vector<int> sizes;
      sizes.reserve(kept.size());
      for (const auto& g : kept) sizes.push_back(static_cast<int>(g.size()));
      const Interval ci = bootstrap_interval(
          sizes,
          [&](const std::vector<Pick>& picks) {
            std::vector<double> x, y;
            for (const Pick& p : picks) {
              const auto& pair = kept[static_cast<std::size_t>(p.group)][static_cast<std::size_t>(p.member)];
              x.push_back(pair.first);
              y.push_back(pair.second);
            }
            return probability_of_improvement(x, y);
          },
          bootstrap);
      out += csv_field(policies[a]) + "," + csv_field(policies[b]) + "," + std::to_string(ra.size()) + "," +
             field(probability_of_improvement(ra, rb)) + "," + field(ci.low) + "," + field(ci.high) + ",";
      const int n_pairs = static_cast<int>(ra.size());
      const Interval agreement_ci = wilson_interval(agree, n_pairs);
      out += field(n_pairs ? static_cast<double>(agree) / n_pairs : NAN) + "," + field(agreement_ci.low) +
             "," + field(agreement_ci.high) + "\n";
    }
  }
  return out;
}

std::string configuration_of(const std::string& policy) {
  // Each "seed-" followed by digits becomes "seed-*" (a scan: std::regex for one fixed pattern cost
  // slow instantiations and GCC 12's false -Wmaybe-uninitialized under the sanitizers).
  constexpr std::string_view kSeed = "seed-";
  std::string out;
  std::size_t at = 0;
  for (std::size_t found = policy.find(kSeed); found != std::string::npos; found = policy.find(kSeed, at)) {
    std::size_t end = found + kSeed.size();
    while (end < policy.size() && policy[end] >= '0' && policy[end] <= '9') ++end;
    out.append(policy, at, found + kSeed.size() - at);
    if (end > found + kSeed.size()) out += '*';
    at = end;
  }
  return out.append(policy, at, std::string::npos);
}

namespace {

// One configuration's episodes: by model (its policies) and scenario, each cell the episodes of the
// scenario's seeds.
struct Crossed {
  std::vector<std::string> models;
  std::vector<std::vector<std::vector<const EpisodeRow*>>> cells;  // [model][scenario]

  // The episodes of the drawn models and scenarios.
  std::vector<const EpisodeRow*> pick(const std::vector<int>& m, const std::vector<int>& s) const {
    std::vector<const EpisodeRow*> out;
    for (int a : m) {
      for (int b : s) {
        const auto& cell = cells[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
        out.insert(out.end(), cell.begin(), cell.end());
      }
    }
    return out;
  }
};

Crossed crossed_table(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& models) {
  Crossed c;
  c.models = models;
  std::map<std::string, std::map<std::string, std::vector<const EpisodeRow*>>>
      by;  // scenario -> model -> rows
  std::vector<std::string> scenario_order;
  for (const EpisodeRow& r : rows) {
    if (!r.ok || std::find(models.begin(), models.end(), r.policy) == models.end()) continue;
    if (!by.count(r.scenario_id)) scenario_order.push_back(r.scenario_id);
    by[r.scenario_id][r.policy].push_back(&r);
  }
  c.cells.assign(models.size(), {});
  for (const std::string& s : scenario_order) {
    if (by[s].size() != models.size()) continue;  // not run by every model
    for (std::size_t m = 0; m < models.size(); ++m) c.cells[m].push_back(by[s][models[m]]);
  }
  return c;
}

double mean_return(const std::vector<const EpisodeRow*>& episodes) {
  double sum = 0.0;
  for (const EpisodeRow* r : episodes) sum += r->return_value;
  return episodes.empty() ? NAN : sum / static_cast<double>(episodes.size());
}

double iqm_return(const std::vector<const EpisodeRow*>& episodes) {
  std::vector<double> v;
  v.reserve(episodes.size());
  for (const EpisodeRow* r : episodes) v.push_back(r->return_value);
  return interquartile_mean(v);
}

std::string configuration_line(const std::string& label, const Crossed& c,
                               const BootstrapOptions& bootstrap) {
  const int models = static_cast<int>(c.models.size());
  const int scenarios = c.cells.empty() ? 0 : static_cast<int>(c.cells[0].size());
  std::vector<int> all_models(static_cast<std::size_t>(models)),
      all_scenarios(static_cast<std::size_t>(scenarios));
  for (int k = 0; k < models; ++k) all_models[static_cast<std::size_t>(k)] = k;
  for (int k = 0; k < scenarios; ++k) all_scenarios[static_cast<std::size_t>(k)] = k;
  const std::vector<const EpisodeRow*> episodes = c.pick(all_models, all_scenarios);
  const auto ci = [&](double (*statistic)(const std::vector<const EpisodeRow*>&)) {
    return crossed_bootstrap_interval(
        models, scenarios,
        [&](const std::vector<int>& m, const std::vector<int>& s) { return statistic(c.pick(m, s)); },
        bootstrap);
  };
  const Interval mean_ci = ci(&mean_return), iqm_ci = ci(&iqm_return);
  double collisions = 0, met = 0, no_burn = 0, dv = 0, da = 0;
  for (const EpisodeRow* r : episodes) {
    collisions += r->collision;
    met += r->thresholds_met;
    no_burn += r->n_burns == 0;
    dv += r->dv_mps;
    da += r->da_m;
  }
  std::vector<double> model_means;
  model_means.reserve(static_cast<std::size_t>(models));
  for (int k = 0; k < models; ++k) model_means.push_back(mean_return(c.pick({k}, all_scenarios)));
  double sd = 0.0;
  const double mm = mean(model_means);
  for (double x : model_means) sd += (x - mm) * (x - mm);
  sd = models > 1 ? std::sqrt(sd / (models - 1)) : NAN;
  const double n = static_cast<double>(episodes.size());
  return csv_field(label) + "," + std::to_string(models) + "," + std::to_string(episodes.size()) + "," +
         field(mean_return(episodes)) + "," + field(mean_ci.low) + "," + field(mean_ci.high) + "," +
         field(iqm_return(episodes)) + "," + field(iqm_ci.low) + "," + field(iqm_ci.high) + "," +
         field(collisions / n) + "," + field(met / n) + "," + field(no_burn / n) + "," + field(dv / n) + "," +
         field(da / n) + "," + field(sd) + "\n";
}

}  // namespace

std::string configurations_csv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& policies,
                               const BootstrapOptions& bootstrap) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;  // in the policies' order
  for (const std::string& p : policies) {
    const std::string label = configuration_of(p);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == label; });
    if (it == groups.end()) {
      groups.push_back({label, {p}});
    } else {
      it->second.push_back(p);
    }
  }
  std::string out;
  for (const auto& [label, models] : groups) {
    if (models.size() < 2) continue;
    out += configuration_line(label, crossed_table(rows, models), bootstrap);
  }
  if (out.empty()) return out;
  return "configuration,models,n,return_mean,return_mean_ci_low,return_mean_ci_high,return_iqm,"
         "return_iqm_ci_low,return_iqm_ci_high,collision_rate,thresholds_met_rate,no_burn_rate,dv_mean_mps,"
         "abs_da_mean_m,model_return_sd\n" +
         out;
}

void write_result_tables(const std::string& dir, const std::vector<EpisodeRow>& rows,
                         const std::vector<std::string>& policies, const BootstrapOptions& bootstrap) {
  const std::filesystem::path d(dir);
  write_file_atomically(d / "summary.csv", summary_csv(rows, policies, bootstrap));
  write_file_atomically(d / "pairwise.csv", pairwise_csv(rows, policies, bootstrap));
  // Configurations trained with several seeds, when the policies hold any (seed-N in their specs).
  const std::string configurations = configurations_csv(rows, policies, bootstrap);
  if (!configurations.empty()) write_file_atomically(d / "configurations.csv", configurations);
}

}  // namespace cambench
