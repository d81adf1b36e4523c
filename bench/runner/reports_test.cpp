// Golden outputs of the CSV writers: fixed rows give these exact bytes. The statistics in them are
// checked independently in statistics_test.cpp (Wilson intervals 0/4 -> [0, 0.48989], 4/4 ->
// [0.51011, 1]).
#include "reports.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cambench {
namespace {

EpisodeRow ok_row(const std::string& policy, const std::string& scenario, std::uint64_t seed, double ret,
                  bool collision) {
  EpisodeRow r;
  r.policy = policy;
  r.scenario_id = scenario;
  r.seed = seed;
  r.return_value = ret;
  r.pc_total = collision ? 0.5 : 1e-5;
  r.min_miss_m = collision ? 0.25 : 1500.0;
  r.collision = collision;
  r.dv_mps = collision ? 0.0 : 0.1;
  r.n_burns = collision ? 0 : 1;
  r.da_m = collision ? 0.0 : 12.5;
  r.thresholds_met = !collision;
  r.n_decisions = 100;
  r.n_conjunctions = 1;
  r.reward_components = {ret, 0, 0, 0, 0, 0, 0};
  r.decision_us_mean = 2.5;
  return r;
}

TEST(EpisodeTableTest, GoldenLines) {
  EXPECT_EQ(
      episode_header(),
      "policy,scenario_id,seed,status,return,pc_total,min_miss_m,collision,dv_mps,n_burns,da_m,de,di_rad,"
      "draan_rad,dargp_rad,thresholds_met,n_decisions,infeasible_actions,n_conjunctions,reward_pc,reward_dv,"
      "reward_da,reward_de,reward_di,reward_draan,reward_dargp,decision_us_mean,message");
  EpisodeRow r = ok_row("threshold(pc=1e-4,dv=0.1)", "gen-1-0", 3, -0.25, false);
  EXPECT_EQ(episode_line(r),
            "\"threshold(pc=1e-4,dv=0.1)\",gen-1-0,3,ok,-0.25,1e-05,1500,0,0.1,1,12.5,0,0,0,0,1,100,0,1,-0."
            "25,0,0,0,0,"
            "0,0,2.5,");
  r.decision_us_mean.reset();
  r.min_miss_m.reset();
  EXPECT_EQ(episode_line(r),
            "\"threshold(pc=1e-4,dv=0.1)\",gen-1-0,3,ok,-0.25,1e-05,,0,0.1,1,12.5,0,0,0,0,1,100,0,1,-0.25,0,"
            "0,0,0,0,"
            "0,,");
  EpisodeRow failed;
  failed.policy = "noop";
  failed.scenario_id.assign(1, 'x');  // (a literal here trips GCC 12's false -Wrestrict)
  failed.ok = false;
  failed.message = "CVODE said \"no\",\nthen stopped";
  EXPECT_EQ(episode_line(failed),
            "noop,x,0,error,,,,,,,,,,,,,,,,,,,,,,,,\"CVODE said \"\"no\"\", then stopped\"");
}

TEST(EpisodeTableTest, LinesReadBackExactly) {
  EpisodeRow r = ok_row("a,b", "s", 7, -1.0 / 3.0, true);
  r.thresholds_met = true;  // its one reward, -1/3, is within its threshold
  r.de = 1e-300;
  r.message = "oracle";
  const EpisodeRow back = parse_episode_line(episode_line(r));
  EXPECT_EQ(episode_line(back), episode_line(r));
  EXPECT_EQ(back.return_value, r.return_value);
  EXPECT_EQ(back.policy, "a,b");
  EpisodeRow failed;
  failed.ok = false;
  failed.message = "bad";
  EXPECT_EQ(episode_line(parse_episode_line(episode_line(failed))), episode_line(failed));
  EXPECT_THROW(parse_episode_line("noop,x,0,ok,1"), std::invalid_argument);
  EXPECT_THROW(parse_episode_line(episode_line(r).replace(episode_line(r).find(",1,"), 3, ",2,")),
               std::invalid_argument);  // collision must be 0 or 1
}

// A resumed or merged table is taken as results: a row edited by hand (or by a broken tool) is
// refused with the column that gives it away, as a bank line would be.
TEST(EpisodeTableTest, TamperedRowsAreRefused) {
  EpisodeRow r = ok_row("noop", "s", 0, -0.25, false);
  r.reward_components = {-0.125, -0.0625, -0.0625, 0, 0, 0, 0};
  r.return_value = -0.25;
  const std::string good = episode_line(r);
  ASSERT_NO_THROW(parse_episode_line(good, true));
  const std::vector<std::string> fields = split_csv_line(good);
  const std::string header = episode_header();
  const std::vector<std::string> names = split_csv_line(header);
  const auto with = [&](std::vector<std::pair<std::string, std::string>> changes) {
    std::vector<std::string> f = fields;
    for (const auto& [column, value] : changes)
      f[std::find(names.begin(), names.end(), column) - names.begin()] = value;
    std::string line;
    for (std::size_t k = 0; k < f.size(); ++k) line += (k ? "," : "") + f[k];
    return line;
  };
  const auto refusal = [](const std::string& line, std::optional<bool> timings = std::nullopt) {
    try {
      (void)parse_episode_line(line, timings);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal(with({{"pc_total", "7.5"}})), "pc_total: 7.5 is outside [0, 1]");
  EXPECT_EQ(refusal(with({{"pc_total", "-0.1"}})), "pc_total: -0.1 is outside [0, 1]");
  EXPECT_EQ(refusal(with({{"dv_mps", "-3"}})), "dv_mps: -3 is negative");
  EXPECT_EQ(refusal(with({{"n_burns", "-1"}})), "n_burns: -1 is negative");
  EXPECT_EQ(refusal(with({{"da_m", "-12.5"}})), "da_m: -12.5 is negative");
  EXPECT_EQ(refusal(with({{"min_miss_m", "-1"}})), "min_miss_m: -1 is negative");
  EXPECT_EQ(refusal(with({{"n_burns", "101"}})), "n_burns: 101 burns in 100 decisions");
  EXPECT_EQ(refusal(with({{"infeasible_actions", "101"}})), "infeasible_actions: 101 in 100 decisions");
  EXPECT_EQ(refusal(with({{"dv_mps", "0"}})),
            "dv_mps: 0 m/s with 1 burns (fuel is used exactly when a burn is made)");
  EXPECT_EQ(refusal(with({{"return", "-0.3"}})), "return: -0.3 is not the sum of the reward columns (-0.25)");
  EXPECT_EQ(refusal(with({{"reward_dv", "0.0625"}, {"return", "-0.0625"}})),
            "reward_dv: 0.0625 is positive (a reward is at most 0)");
  EXPECT_EQ(refusal(with({{"thresholds_met", "0"}})), "thresholds_met: 0 disagrees with the reward columns");
  EXPECT_EQ(refusal(with({{"reward_pc", "-2"}, {"return", "-2.125"}})),
            "thresholds_met: 1 disagrees with the reward columns");
  EXPECT_EQ(refusal(with({{"decision_us_mean", "-2.5"}})), "decision_us_mean: -2.5 is negative");
  EXPECT_EQ(refusal(good, false), "decision_us_mean: a timing in a run without timings (--no-timings)");
  EXPECT_EQ(refusal(with({{"decision_us_mean", ""}}), true),
            "decision_us_mean: empty in a run that measures decisions");
  EXPECT_EQ(refusal(with({{"decision_us_mean", ""}}), false), "accepted");
  EpisodeRow failed;
  failed.policy = "noop";
  failed.scenario_id = "s";
  failed.ok = false;
  failed.message = "CVODE failed";
  const std::string error_line = episode_line(failed);
  EXPECT_EQ(refusal(error_line), "accepted");
  std::vector<std::string> e = split_csv_line(error_line);
  e[5] = "0.5";
  std::string filled;
  for (std::size_t k = 0; k < e.size(); ++k) filled += (k ? "," : "") + e[k];
  EXPECT_EQ(refusal(filled), "pc_total: filled in an error row (its outcome columns are empty)");
  failed.message.clear();
  EXPECT_EQ(refusal(episode_line(failed)), "message: empty in an error row (it says why the episode failed)");
}

TEST(ReportsTest, GoldenSummaryAndPairwise) {
  std::vector<EpisodeRow> rows;
  for (const char* scenario : {"s1", "s2"}) {
    for (std::uint64_t seed : {0, 1}) rows.push_back(ok_row("careful", scenario, seed, -1.0, false));
  }
  for (const char* scenario : {"s1", "s2"}) {
    for (std::uint64_t seed : {0, 1}) rows.push_back(ok_row("noop", scenario, seed, -2.0, true));
  }
  rows[4].n_burns = 1;  // noop "burned" in one of its four episodes: agreement 1/4 with careful
  EpisodeRow failed;
  failed.policy = "noop";
  failed.scenario_id = "s3";
  failed.ok = false;
  rows.push_back(failed);
  EXPECT_EQ(
      summary_csv(rows, {"careful", "noop"}),
      "policy,n,n_error,return_mean,return_mean_ci_low,return_mean_ci_high,return_median,return_iqm,"
      "return_iqm_ci_low,return_iqm_ci_high,collision_rate,collision_rate_ci_low,collision_rate_ci_high,"
      "thresholds_met_rate,pc_total_mean,dv_mean_mps,abs_da_mean_m,decision_us_mean\n"
      "careful,4,0,-1,-1,-1,-1,-1,-1,-1,0,0,0.4898908364545973,1,1e-05,0.1,12.5,2.5\n"
      "noop,4,1,-2,-2,-2,-2,-2,-2,-2,1,0.5101091635454027,1,0,0.5,0,0,2.5\n");
  EXPECT_EQ(pairwise_csv(rows, {"careful", "noop"}),
            "policy_a,policy_b,n_pairs,prob_improvement,ci_low,ci_high,burn_agreement,burn_agreement_ci_low,"
            "burn_agreement_ci_high\n"
            "careful,noop,4,1,1,1,0.25,0.04558726080970055,0.6993581574175981\n"
            "noop,careful,4,0,0,0,0.25,0.04558726080970055,0.6993581574175981\n");
}

// A varied set: the CI brackets the estimate and the bootstrap seed fixes it.
TEST(ReportsTest, IntervalsBracketTheEstimates) {
  std::vector<EpisodeRow> rows;
  for (int s = 0; s < 30; ++s) {
    for (std::uint64_t seed : {0, 1, 2}) {
      rows.push_back(
          ok_row("p", std::to_string(s).insert(0, 1, 's'), seed, -std::pow(1.1, s) - seed, s % 3 == 0));
    }
  }
  const std::string once = summary_csv(rows, {"p"});
  EXPECT_EQ(once, summary_csv(rows, {"p"}));
  const auto fields =
      split_csv_line(once.substr(once.find('\n') + 1, once.rfind('\n') - once.find('\n') - 1));
  const double m = std::stod(fields[3]), lo = std::stod(fields[4]), hi = std::stod(fields[5]);
  const double iqm = std::stod(fields[7]), iqm_lo = std::stod(fields[8]), iqm_hi = std::stod(fields[9]);
  EXPECT_LT(lo, m);
  EXPECT_GT(hi, m);
  EXPECT_LT(iqm_lo, iqm);
  EXPECT_GT(iqm_hi, iqm);
  EXPECT_EQ(fields[10], "0.3333333333333333");
}

// Configurations trained with several seeds: their models grouped by the seed-N part of the spec, the
// statistics over all their episodes, intervals from the crossed bootstrap.
TEST(ConfigurationsTest, SeedsOfAConfigurationAreOneRow) {
  EXPECT_EQ(configuration_of("drqn(model=runs/a/seed-12/model.json)"),
            "drqn(model=runs/a/seed-*/model.json)");
  EXPECT_EQ(configuration_of("noop"), "noop");
  // As the pattern seed-[0-9]+ replaced everywhere: every such part, only with digits after it.
  EXPECT_EQ(configuration_of("seed-seed-3/seed-/seed-0x/a-seed-45"), "seed-seed-*/seed-/seed-*x/a-seed-*");
  std::vector<EpisodeRow> rows;
  std::vector<std::string> policies{"noop"};
  // Three models of one configuration, 4 scenarios x 2 seeds; model k's returns are -10 (k + 1) on
  // scenario 0 and -1 elsewhere; model 2 burned nothing anywhere.
  for (int k = 0; k < 3; ++k) {
    const std::string policy = "drqn(model=a/seed-" + std::to_string(k) + "/model.json)";
    policies.push_back(policy);
    for (int s = 0; s < 4; ++s) {
      for (std::uint64_t seed = 0; seed < 2; ++seed) {
        EpisodeRow r = ok_row(policy, "sc" + std::to_string(s), seed, s == 0 ? -10.0 * (k + 1) : -1.0, false);
        if (k == 2) r.n_burns = 0;
        rows.push_back(r);
      }
    }
  }
  for (int s = 0; s < 4; ++s) rows.push_back(ok_row("noop", "sc" + std::to_string(s), 0, -5.0, true));
  const std::string csv = configurations_csv(rows, policies);
  ASSERT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2)
      << csv;  // header, one configuration (noop alone is not)
  const std::vector<std::string> f =
      split_csv_line(csv.substr(csv.find('\n') + 1, csv.rfind('\n') - csv.find('\n') - 1));
  ASSERT_EQ(f.size(), 15U);
  EXPECT_EQ(f[0], "drqn(model=a/seed-*/model.json)");
  EXPECT_EQ(f[1], "3");
  EXPECT_EQ(f[2], "24");
  // Mean: (2 x (-10 - 20 - 30) + 18 x -1) / 24 = -138 / 24.
  EXPECT_DOUBLE_EQ(std::stod(f[3]), -138.0 / 24.0);
  const double low = std::stod(f[4]), high = std::stod(f[5]);
  EXPECT_LT(low, -138.0 / 24.0);
  EXPECT_GT(high, -138.0 / 24.0);
  EXPECT_GE(low, -30.0);  // no resample is worse than every episode at model 3's -30 on scenario 0
  EXPECT_LE(high, -1.0);
  EXPECT_DOUBLE_EQ(std::stod(f[11]), 8.0 / 24.0);  // no-burn share: model 2's 8 episodes
  // Per-model mean returns -3.25, -5.75, -8.25: their standard deviation is 2.5.
  EXPECT_NEAR(std::stod(f[14]), 2.5, 1e-12);
  // Identical models: the interval comes from the scenarios alone, and the spread across models is 0.
  std::vector<EpisodeRow> same;
  for (const EpisodeRow& r : rows) {
    if (r.policy == "noop") continue;
    EpisodeRow c = r;
    c.return_value = r.scenario_id == "sc0" ? -20.0 : -1.0;
    same.push_back(c);
  }
  const std::string same_csv = configurations_csv(same, policies);
  const std::vector<std::string> g = split_csv_line(
      same_csv.substr(same_csv.find('\n') + 1, same_csv.rfind('\n') - same_csv.find('\n') - 1));
  EXPECT_EQ(g[14], "0");
  EXPECT_EQ(configurations_csv(rows, {"noop", "drqn(model=a/seed-0/model.json)"}), "");  // one model: no row
}

}  // namespace
}  // namespace cambench
