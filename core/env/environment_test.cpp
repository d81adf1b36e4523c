#include "cambench/env/environment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "cambench/astro/constants.h"
#include "cambench/astro/frames.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

using testing::planted_debris;

const double kMu = default_constants().mu_m3ps2;

// A two-body scenario: a protected object on a near-circular 7000 km orbit and debris planted to pass
// at the given times and miss distances.
Scenario planted_scenario(double duration_s, const std::vector<std::pair<double, double>>& tca_and_miss,
                          double protected_radius_m = 100.0, double debris_radius_m = 0.1) {
  Scenario s;
  s.id = "planted";
  s.duration_s = duration_s;
  s.force_model = "two-body";
  s.mu_m3ps2 = kMu;
  const CartesianState p = elements_to_state({7.0e6, 0.001, 0.9, 0.3, 0.2, 0.1}, kMu);
  s.objects.push_back({"PROTECTED", p, protected_radius_m, 10.0, {}, 0.0, {}});
  int k = 0;
  for (const auto& [tca, miss] : tca_and_miss) {
    s.objects.push_back({"DEBRIS" + std::to_string(k++),
                         planted_debris(p, tca, 1.7, miss, kMu),
                         debris_radius_m,
                         0.0,
                         {},
                         0.0,
                         tca});
  }
  return s;
}

Action wait(double seconds, Vec3 dv = Vec3::Zero()) {
  Action a;
  a.dv_mps = dv;
  a.wait_s = seconds;
  return a;
}

const EpisodeOutcome& run_to_end(Environment& env, double wait_s) {
  while (!env.done()) env.step(wait(wait_s));
  return env.outcome();
}

// Space Navigator's reference: a direct hit with sigmas 50 m and 300 m and radii 100 m + 0.1 m has
// P = 1 - exp(-100.1^2 / 185000) = 0.052722.
TEST(EnvironmentTest, DirectHitScoresSpaceNavigatorsChenBaiValue) {
  Environment env(EnvironmentOptions::preset_by_name("space-navigator"));
  env.reset(planted_scenario(6000.0, {{3000.0, 0.0}}), 1);
  const EpisodeOutcome& out = run_to_end(env, -1.0);
  ASSERT_EQ(out.conjunctions.size(), 1u);
  EXPECT_NEAR(out.conjunctions[0].tca_s, 3000.0, 1e-3);
  EXPECT_NEAR(out.pc_total, 1.0 - std::exp(-100.1 * 100.1 / 185000.0), 1e-9);
  EXPECT_NEAR(out.pc_total, 0.052722, 5e-7);
  EXPECT_TRUE(out.collision);
  EXPECT_LT(out.min_miss_m, 0.01);
  EXPECT_EQ(out.n_decisions, 1);
  EXPECT_FALSE(out.reward.thresholds_met);
  EXPECT_DOUBLE_EQ(out.reward.total, component_reward(out.pc_total, 1e-4));
}

// Three independent hits combine as 1 - prod(1 - P_i) (collision.env's 0.14997).
TEST(EnvironmentTest, ConjunctionsCombine) {
  Environment env(EnvironmentOptions::preset_by_name("space-navigator"));
  env.reset(planted_scenario(9000.0, {{1000.0, 0.0}, {4000.0, 0.0}, {8000.0, 0.0}}), 1);
  const EpisodeOutcome& out = run_to_end(env, 600.0);
  ASSERT_EQ(out.conjunctions.size(), 3u);
  const double p = 1.0 - std::exp(-100.1 * 100.1 / 185000.0);
  EXPECT_NEAR(out.pc_total, 1.0 - std::pow(1.0 - p, 3), 1e-9);
  EXPECT_NEAR(out.pc_total, 0.14997, 5e-6);
  EXPECT_EQ(out.n_decisions, 15);  // 0, 600, ..., 8400
}

// A minimum just after the window's end counts (design §5); one beyond the margin does not; a pass
// farther than the screening distance carries no Pc but sets the minimum miss.
TEST(EnvironmentTest, EndMarginAndScreening) {
  Environment env(EnvironmentOptions::preset_by_name("space-navigator"));
  env.reset(planted_scenario(6000.0, {{6300.0, 0.0}, {6900.0, 0.0}, {2000.0, 2500.0}}), 1);
  const EpisodeOutcome& out = run_to_end(env, -1.0);
  ASSERT_EQ(out.conjunctions.size(), 1u);
  EXPECT_EQ(out.conjunctions[0].debris, 0);
  EXPECT_NEAR(out.conjunctions[0].tca_s, 6300.0, 1e-3);
  EXPECT_LT(out.min_miss_m, 0.01);
}

// With two-body motion the elements other than the anomaly are constants, so the deviations at the end
// are those of the burn itself; the step rewards sum to the terminal reward.
TEST(EnvironmentTest, BurnDeviationsAndReturn) {
  Environment env(EnvironmentOptions::preset_by_name("space-navigator"));  // inertial dv
  const Scenario s = planted_scenario(6000.0, {{3000.0, 0.0}});
  env.reset(s, 1);
  const Vec3 dv(0.3, -0.2, 0.1);
  StepResult first = env.step(wait(500.0, dv));
  EXPECT_TRUE(first.burned);
  double sum = first.reward;
  while (!env.done()) sum += env.step(wait(500.0)).reward;
  const EpisodeOutcome& out = env.outcome();
  const KeplerianElements before = state_to_elements(s.objects[0].state, kMu);
  const KeplerianElements after =
      state_to_elements({s.objects[0].state.position_m, s.objects[0].state.velocity_mps + dv}, kMu);
  RewardValues expected{};
  set_element_deviations(after, before, &expected);
  for (int c = 2; c < kRewardComponentCount; ++c) {
    EXPECT_NEAR(out.values[c], expected[c], 1e-6 * expected[c] + 1e-9) << component_name(RewardComponent(c));
  }
  EXPECT_NEAR(out.dv_mps, dv.norm(), 1e-15);
  EXPECT_EQ(out.n_burns, 1);
  EXPECT_NEAR(sum, out.reward.total, 1e-9 * std::abs(out.reward.total));
  EXPECT_NEAR(out.shaped_return, out.reward.total, 1e-9 * std::abs(out.reward.total));
  EXPECT_LT(out.pc_total, 0.052);  // the burn moved the protected object off the debris' path
}

// burn_cost: each burn made costs that much reward, in the step that makes it and in the return; a
// refused burn costs nothing.
TEST(EnvironmentTest, BurnCostIsChargedPerBurnMade) {
  const Scenario s = planted_scenario(6000.0, {{3000.0, 0.0}});
  const auto play = [&](double cost, std::vector<double>* rewards) {
    EnvironmentOptions o = EnvironmentOptions::preset_by_name("space-navigator");
    o.set("burn_cost", std::to_string(cost));
    Environment env(o);
    env.reset(s, 1);
    rewards->push_back(env.step(wait(500.0, Vec3(0.3, 0, 0))).reward);
    rewards->push_back(env.step(wait(500.0, Vec3(0, 0.2, 0))).reward);
    rewards->push_back(env.step(wait(500.0, Vec3(0, 0, 50.0))).reward);  // beyond the budget: refused
    while (!env.done()) rewards->push_back(env.step(wait(500.0)).reward);
    return env.outcome();
  };
  std::vector<double> free_rewards, costly_rewards;
  const EpisodeOutcome free = play(0.0, &free_rewards);
  const EpisodeOutcome costly = play(2.5, &costly_rewards);
  EXPECT_EQ(costly.n_burns, 2);
  EXPECT_EQ(costly.infeasible_actions, 1);
  EXPECT_NEAR(costly.reward.total, free.reward.total - 5.0, 1e-9);
  EXPECT_NEAR(costly.shaped_return, costly.reward.total, 1e-9 * std::abs(costly.reward.total));
  ASSERT_EQ(costly_rewards.size(), free_rewards.size());
  EXPECT_NEAR(costly_rewards[0], free_rewards[0] - 2.5, 1e-12);
  EXPECT_NEAR(costly_rewards[1], free_rewards[1] - 2.5, 1e-12);
  EXPECT_EQ(costly_rewards[2], free_rewards[2]);
  EXPECT_EQ(costly.reward.thresholds_met, free.reward.thresholds_met);
  EnvironmentOptions bad;
  bad.set("burn_cost", "-1");
  EXPECT_FALSE(bad.IsValid(nullptr));
}

TEST(EnvironmentTest, BurnsBeyondTheBudgetAreRefused) {
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  Scenario s = planted_scenario(3000.0, {{1500.0, 500.0}});
  s.objects[0].fuel_mps = 1.0;
  env.reset(s, 3);
  EXPECT_TRUE(env.step(wait(100.0, Vec3(0.0, 0.8, 0.0))).burned);
  const StepResult refused = env.step(wait(100.0, Vec3(0.0, 0.0, 0.5)));
  EXPECT_TRUE(refused.infeasible);
  EXPECT_FALSE(refused.burned);
  EXPECT_NEAR(env.observation().fuel_left_mps, 0.2, 1e-15);
  EXPECT_TRUE(env.step(wait(100.0, Vec3(0.2, 0.0, 0.0))).burned);  // exactly what is left
  const EpisodeOutcome& out = run_to_end(env, -1.0);
  EXPECT_EQ(out.infeasible_actions, 1);
  EXPECT_EQ(out.n_burns, 2);
  EXPECT_NEAR(out.dv_mps, 1.0, 1e-15);
}

TEST(EnvironmentTest, NoiseOffObservesTheTruth) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  o.set("noise", "off");
  Environment env(o);
  env.reset(planted_scenario(3000.0, {{1500.0, 100.0}, {2000.0, 300.0}}), 9);
  while (!env.done()) {
    const std::vector<CartesianState> truth = env.truth();
    const Observation& obs = env.observation();
    EXPECT_EQ(obs.protected_object.state.as_vector(), truth[0].as_vector());
    for (std::size_t k = 0; k < obs.debris.size(); ++k)
      EXPECT_EQ(obs.debris[k].state.as_vector(), truth[k + 1].as_vector());
    env.step(wait(500.0));
  }
}

// One definition of the reported covariances serves the observation, the scoring and the planners
// (EnvironmentOptions::covariances_at_tca): the encounter is scored with what the observer reports
// about the true states at TCA, where the debris' bias has shrunk to f_min.
TEST(EnvironmentTest, TheCovarianceScoredAtTcaIsTheOneObservedThere) {
  for (const char* preset : {"paper", "space-navigator"}) {
    EnvironmentOptions o = EnvironmentOptions::preset_by_name(preset);
    if (o.pc.method == PcMethod::kChenBai) o.pc.sigma_protected_ntw_m = {20.0, 50.0, 80.0};  // rotated
    Environment env(o);
    env.reset(planted_scenario(2000.0, {{1000.0, 200.0}}), 3);
    env.step(wait(1000.0));
    ASSERT_NEAR(env.observation().time_s, 1000.0, 1e-9);
    const std::vector<CartesianState> truth = env.truth();
    const EnvironmentOptions::TcaCovariances at_tca = o.covariances_at_tca(truth[0], truth[1]);
    const Mat3 observed_debris = env.observation().debris[0].covariance.topLeftCorner<3, 3>();
    const Mat3 observed_protected = env.observation().protected_object.covariance.topLeftCorner<3, 3>();
    EXPECT_LT((observed_debris - at_tca.debris_m2).norm(), 1e-12 * at_tca.debris_m2.norm()) << preset;
    EXPECT_LT((observed_protected - at_tca.protected_m2).norm(), 1e-12 * at_tca.protected_m2.norm())
        << preset;
    // The protected object's sigmas are along its own R, T, N.
    const Mat3 rtn = rtn_basis(truth[0].position_m, truth[0].velocity_mps);
    const Vec3 own_rtn = (rtn.transpose() * at_tca.protected_m2 * rtn).diagonal().cwiseSqrt();
    const Vec3 own_expected = o.pc.method == PcMethod::kChenBai ? o.pc.sigma_protected_ntw_m
                                                                : Vec3::Constant(o.own_position_sigma_m);
    EXPECT_LT((own_rtn - own_expected).norm(), 1e-9 * own_expected.norm()) << preset;

    const EpisodeOutcome& out = run_to_end(env, 500.0);
    ASSERT_EQ(out.conjunctions.size(), 1u) << preset;
    const ScoredConjunction& c = out.conjunctions[0];
    const EnvironmentOptions::TcaCovariances scored =
        o.covariances_at_tca(c.protected_at_tca, c.debris_at_tca);
    EXPECT_EQ(c.covariance_m2, scored.protected_m2 + scored.debris_m2) << preset;
  }
}

// The observation model, statistically: over many episodes (seeds) the debris' observed-minus-true
// error in its RTN frame has mean 0, variance f(t)^2 S_epi + S_ale, and the bias part correlates
// across decisions as f(t1) f(t2) S_epi. Checks within 5 standard errors.
TEST(EnvironmentTest, ObservationErrorStatistics) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  Environment env(o);
  const Scenario s = planted_scenario(2000.0, {{1000.0, 5000.0}});
  const int n = 4000;
  const std::vector<double> f = {1.0, 0.5, 0.1, 0.1};  // t = 0, 500, 1000 (TCA), 1500 s
  Vec6 sigma_epi, sigma_ale;
  sigma_epi << o.bias_position_sigma_m, o.bias_velocity_sigma_mps;
  sigma_ale << o.noise_position_sigma_m, o.noise_velocity_sigma_mps;
  std::vector<Vec6> sum(4, Vec6::Zero()), sum_sq(4, Vec6::Zero());
  Vec6 sum_cross = Vec6::Zero();  // error(t=0) * error(t=500)
  for (int seed = 0; seed < n; ++seed) {
    env.reset(s, static_cast<std::uint64_t>(seed));
    std::vector<Vec6> err;
    for (int j = 0; j < 4; ++j) {
      const CartesianState truth = env.truth()[1];
      const Observation& obs = env.observation();
      const Mat3 m = rtn_basis(truth.position_m, truth.velocity_mps);
      // By halves, not a comma initialiser: GCC 12 reports a false -Warray-bounds for that one's
      // vectorised copy of a 3-vector.
      Vec6 e;
      e.head<3>() = m.transpose() * (obs.debris[0].state.position_m - truth.position_m);
      e.tail<3>() = m.transpose() * (obs.debris[0].state.velocity_mps - truth.velocity_mps);
      err.push_back(e);
      if (seed == 0) {
        // The reported covariance is f^2 S_epi + S_ale in the debris' RTN axes.
        Mat6 r = Mat6::Zero();
        r.topLeftCorner<3, 3>() = m;
        r.bottomRightCorner<3, 3>() = m;
        const Mat6 reported = r.transpose() * obs.debris[0].covariance * r;
        for (int i = 0; i < 6; ++i) {
          const double expected = std::pow(f[j] * sigma_epi[i], 2) + std::pow(sigma_ale[i], 2);
          EXPECT_NEAR(reported(i, i), expected, 1e-9 * expected);
        }
      }
      env.step(wait(500.0));
    }
    for (int j = 0; j < 4; ++j) {
      sum[j] += err[j];
      sum_sq[j] += err[j].cwiseAbs2();
    }
    sum_cross += err[0].cwiseProduct(err[1]);
  }
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 6; ++i) {
      const double var = std::pow(f[j] * sigma_epi[i], 2) + std::pow(sigma_ale[i], 2);
      EXPECT_NEAR(sum[j][i] / n, 0.0, 5 * std::sqrt(var / n)) << "decision " << j << " component " << i;
      EXPECT_NEAR(sum_sq[j][i] / n, var, 5 * var * std::sqrt(2.0 / n))
          << "decision " << j << " component " << i;
    }
  }
  for (int i = 0; i < 6; ++i) {
    const double cross = f[0] * f[1] * sigma_epi[i] * sigma_epi[i];
    const double v0 = sigma_epi[i] * sigma_epi[i] + sigma_ale[i] * sigma_ale[i];
    const double v1 = std::pow(f[1] * sigma_epi[i], 2) + sigma_ale[i] * sigma_ale[i];
    EXPECT_NEAR(sum_cross[i] / n, cross, 5 * std::sqrt(v0 * v1 + cross * cross) / std::sqrt(n)) << i;
  }
}

// Common random numbers: what a policy does changes neither the debris nor their observation noise.
TEST(EnvironmentTest, NoiseDoesNotDependOnThePolicy) {
  Environment a(EnvironmentOptions::preset_by_name("paper"));
  Environment b(EnvironmentOptions::preset_by_name("paper"));
  const Scenario s = planted_scenario(3000.0, {{1500.0, 50.0}, {2500.0, 80.0}});
  a.reset(s, 42);
  b.reset(s, 42);
  a.step(wait(600.0, Vec3(0.0, 0.5, 0.0)));
  b.step(wait(600.0));
  EXPECT_GT((a.truth()[0].position_m - b.truth()[0].position_m).norm(), 100.0);
  for (std::size_t k = 0; k < a.observation().debris.size(); ++k) {
    // The same errors (the truths differ by the integrator's rounding only: the burn restarted it).
    const Vec6 error_a = a.observation().debris[k].state.as_vector() - a.truth()[k + 1].as_vector();
    const Vec6 error_b = b.observation().debris[k].state.as_vector() - b.truth()[k + 1].as_vector();
    EXPECT_LT((error_a - error_b).norm(), 1e-6);
    EXPECT_LT((a.truth()[k + 1].position_m - b.truth()[k + 1].position_m).norm(), 1e-4);
  }
  Environment c(EnvironmentOptions::preset_by_name("paper"));
  c.reset(s, 43);
  EXPECT_NE(c.observation().debris[0].state.as_vector(), a.observation().debris[0].state.as_vector());
}

TEST(EnvironmentTest, DiscreteActionGrid) {
  EXPECT_EQ(discrete_action(0).dv_mps, Vec3::Zero());
  EXPECT_EQ(discrete_action(0).wait_s, 0.0);
  const Action last = discrete_action(624);
  EXPECT_EQ(last.dv_mps, Vec3(-0.05, -0.05, -0.05));
  EXPECT_EQ(last.wait_s, -0.05 * 86400.0);
  const Action a = discrete_action(((1 * 5 + 2) * 5 + 3) * 5 + 4);
  EXPECT_EQ(a.dv_mps, Vec3(0.01, 0.05, 0.1));
  EXPECT_EQ(a.wait_s, -0.05 * 86400.0);
  EXPECT_THROW(discrete_action(625), std::out_of_range);
  EXPECT_THROW(discrete_action(-1), std::out_of_range);
}

// Wait 0 is one base step; a negative wait ends the decisions.
TEST(EnvironmentTest, WaitsAndBaseStep) {
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  env.reset(planted_scenario(864.0, {{400.0, 1000.0}}), 1);
  EXPECT_EQ(run_to_end(env, 0.0).n_decisions, 10);
  env.reset(planted_scenario(864.0, {{400.0, 1000.0}}), 1);
  env.step(wait(0.0));
  EXPECT_DOUBLE_EQ(env.observation().time_s, 86.4);
  env.step(wait(-1.0));
  EXPECT_TRUE(env.done());
  EXPECT_THROW(env.step(wait(1.0)), std::logic_error);
  // A positive wait shorter than 1 s would let a policy decide without end.
  env.reset(planted_scenario(864.0, {{400.0, 1000.0}}), 1);
  EXPECT_THROW(env.step(wait(1e-9 * 86400.0)), std::invalid_argument);
  env.step(wait(kMinWaitS));
  EXPECT_DOUBLE_EQ(env.observation().time_s, 1.0);
}

// Every option has a range that keeps an episode finite, checked before anything starts.
TEST(EnvironmentTest, OptionsOutsideTheirRangesAreRefused) {
  for (const auto& [key, value, words] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"end_margin_s", "1e30", "end_margin_s must be in [0, 864000] s"},
           {"base_step_s", "1e-9", "base_step_s must be in [1, 86400] s"},
           {"base_step_s", "1e7", "base_step_s must be in [1, 86400] s"},
           {"screening_distance_m", "1e30", "screening_distance_m must be in (0, 4e8] m"},
           {"rtol", "1e-20", "rtol: rtol must be in [1e-15, 1e-2)"},
           {"prediction_rtol", "1e-16", "prediction_rtol: rtol must be in [1e-15, 1e-2)"},
       }) {
    EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
    o.set(key, value);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << key << "=" << value;
    EXPECT_NE(why.find(words), std::string::npos) << why;
  }
}

// max_decisions=N: the N-th decision coasts to the end whatever its wait; the one-decision task.
TEST(EnvironmentTest, MaxDecisionsEndsTheEpisodeAtTheNthDecision) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  o.set("max_decisions", "3");
  Environment env(o);
  env.reset(planted_scenario(864.0, {{400.0, 1000.0}}), 1);
  EXPECT_EQ(run_to_end(env, 0.0).n_decisions, 3);  // 0, 86.4, then 172.8 to the end
  o.set("max_decisions", "1");
  Environment one(o);
  one.reset(planted_scenario(864.0, {{400.0, 1000.0}}), 1);
  EXPECT_TRUE(one.step(wait(10.0)).done);
  for (const char* bad : {"-1", "1000001", "99999999999999", "1.5"})
    EXPECT_THROW(o.set("max_decisions", bad), std::invalid_argument) << bad;
}

// first_decision_lead_s: the episode coasts to that long before the earliest nominal TCA and decides
// there; a pass before it still counts, and coasting on gives the same truth as coasting from t = 0.
TEST(EnvironmentTest, FirstDecisionComesALeadBeforeTheEarliestTca) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("space-navigator");
  const Scenario s = planted_scenario(9000.0, {{5000.0, 0.0}, {3000.0, 50.0}});
  Environment from_start(o);
  from_start.reset(s, 1);
  const EpisodeOutcome reference = run_to_end(from_start, -1.0);
  o.set("first_decision_lead_s", "1200");
  Environment env(o);
  env.reset(s, 1);
  EXPECT_DOUBLE_EQ(env.observation().time_s, 1800.0);
  EXPECT_EQ(env.observation().decision, 0);
  const double reward = env.step(wait(-1.0)).reward;
  const EpisodeOutcome& out = env.outcome();
  ASSERT_EQ(out.conjunctions.size(), 2u);
  // The same truth up to the integrator's stop at the decision (a rounding of the step sequence).
  EXPECT_NEAR(out.pc_total, reference.pc_total, 1e-8 * reference.pc_total);
  EXPECT_NEAR(reward, reference.reward.total, 1e-8 * std::abs(reference.reward.total));
  EXPECT_EQ(out.n_decisions, 1);
  // Clamped to the window: at t = 0 when the lead reaches before it, one base step before the end at
  // the latest; "start" restores the default.
  o.set("first_decision_lead_s", "4000");
  Environment early(o);
  early.reset(s, 1);
  EXPECT_DOUBLE_EQ(early.observation().time_s, 0.0);
  o.set("first_decision_lead_s", "0");
  Environment late(o);
  late.reset(planted_scenario(1000.0, {{990.0, 0.0}}), 1);
  EXPECT_DOUBLE_EQ(late.observation().time_s, 1000.0 - o.base_step_s);
  o.set("first_decision_lead_s", "start");
  EXPECT_FALSE(o.first_decision_lead_s.has_value());
  o.set("first_decision_lead_s", "-5");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("first_decision_lead_s"), std::string::npos) << why;
}

TEST(EnvironmentTest, OptionsAreValidatedByKey) {
  EnvironmentOptions o;
  try {
    o.set("nosie", "off");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown environment key 'nosie' (valid: dv_frame, pc_method,"),
              std::string::npos);
  }
  EXPECT_THROW(o.set("noise", "maybe"), std::invalid_argument);
  EXPECT_THROW(o.set("f_min", "0.1x"), std::invalid_argument);
  EXPECT_THROW(o.set("bias_position_sigma_m", "1,2"), std::invalid_argument);
  EXPECT_THROW(EnvironmentOptions::preset_by_name("gym"), std::invalid_argument);
  o.set("pc_method", "monte-carlo");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("Pc method monte-carlo is not for episodes"), std::string::npos) << why;
  EXPECT_NE(why.find("(valid there: circle, square-equal-area, square-circumscribing, chan, chen-bai)"),
            std::string::npos)
      << why;
  try {
    o.set("pc_method", "foster");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown Pc method 'foster' (valid: circle,"), std::string::npos);
  }
  EXPECT_THROW((Environment(o)), std::invalid_argument);
  // Every key reads back what key_values() prints.
  EnvironmentOptions sn = EnvironmentOptions::preset_by_name("space-navigator");
  sn.set("bias_position_sigma_m", "1,2,3.5");
  sn.set("first_decision_lead_s", "3600");
  sn.set("max_decisions", "1");
  sn.set("burn_cost", "0.5");
  EnvironmentOptions copy;
  for (const auto& [key, value] : sn.key_values()) copy.set(key, value);
  EXPECT_EQ(copy.key_values(), sn.key_values());
}

TEST(EnvironmentTest, FeaturesAreBoundedAndRankTheDanger) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  o.set("noise", "off");
  Environment env(o);
  env.reset(planted_scenario(3000.0, {{2500.0, 3000.0}, {1500.0, 20.0}}), 1);
  std::vector<double> f = env.features(env.observation());
  ASSERT_EQ(static_cast<int>(f.size()), env.feature_count());
  ASSERT_EQ(f.size(), 7u + 12u * 3u);
  for (double x : f) EXPECT_LE(std::abs(x), 10.0);
  EXPECT_EQ(f[0], 1.0);  // all fuel left
  EXPECT_EQ(f[1], 0.0);  // no time elapsed
  // Slot 0: the 20 m pass of debris 1 at t = 1500 s; slot 1: the 3 km one; slot 2 empty.
  EXPECT_EQ(f[7], 1.0);
  EXPECT_NEAR(f[8], 1500.0 / 3000.0, 1e-6);
  EXPECT_NEAR(std::sqrt(f[9] * f[9] + f[10] * f[10] + f[11] * f[11]), 0.020, 1e-5);
  EXPECT_EQ(f[19], 1.0);
  EXPECT_GT(f[15], f[27]);  // log10 Pc, most dangerous first
  for (int i = 31; i < 43; ++i) EXPECT_EQ(f[static_cast<std::size_t>(i)], 0.0);
  o.set("obs", "raw");
  Environment raw(o);
  raw.reset(planted_scenario(3000.0, {{2500.0, 3000.0}}), 1);
  EXPECT_EQ(raw.features(raw.observation()).size(), 24u);
}

// The deviation features are |value| / threshold clipped at deviation_clip: at 10 (default) a burn of
// 5 m/s along-track (the semi-major axis about 9 km off) reads 10; at 1e4 it reads its size.
TEST(EnvironmentTest, DeviationFeaturesClipWhereTheOptionSays) {
  for (double clip : {10.0, 1e4}) {
    EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
    o.set("noise", "off");
    o.set("deviation_clip", std::to_string(clip));
    Environment env(o);
    env.reset(planted_scenario(3000.0, {{2500.0, 3000.0}}), 1);
    Action burn;
    burn.dv_mps = Vec3(0.0, 5.0, 0.0);
    burn.wait_s = 600.0;
    env.step(burn);
    const double da_m = env.observation().known_values[static_cast<std::size_t>(RewardComponent::kA)];
    ASSERT_GT(da_m, 5000.0);
    const double feature = env.features(env.observation())[2];  // da over its 100 m threshold
    EXPECT_DOUBLE_EQ(feature, std::min(clip, da_m / 100.0));
  }
  EnvironmentOptions bad;
  bad.set("deviation_clip", "0.5");
  EXPECT_FALSE(bad.IsValid(nullptr));
}

}  // namespace
}  // namespace cambench

namespace cambench {
namespace {

bool within(const std::vector<double>& f, const Environment::FeatureBounds& b, std::string* where) {
  if (f.size() != b.low.size() || f.size() != b.high.size()) {
    *where = "sizes " + std::to_string(f.size()) + " / " + std::to_string(b.low.size());
    return false;
  }
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!(f[k] >= b.low[k] && f[k] <= b.high[k])) {
      *where = "feature " + std::to_string(k) + " = " + std::to_string(f[k]) + " outside [" +
               std::to_string(b.low[k]) + ", " + std::to_string(b.high[k]) + "]";
      return false;
    }
  }
  return true;
}

// Every feature of every observation, the one after the last step included, lies within
// feature_bounds; and the clips hold for states no orbit has (hyperbolic speed, a huge covariance).
TEST(EnvironmentTest, FeaturesLieWithinTheirBounds) {
  for (const char* preset : {"paper", "space-navigator"}) {
    for (const char* set : {"relative", "raw"}) {
      EnvironmentOptions o = EnvironmentOptions::preset_by_name(preset);
      o.set("obs", set);
      Environment env(o);
      const Scenario s = planted_scenario(3000.0, {{600.0, 30.0}, {1500.0, 400.0}, {2900.0, 2000.0}});
      const Environment::FeatureBounds bounds = env.feature_bounds(s.duration_s);
      env.reset(s, 4);
      std::string where;
      int step = 0;
      while (true) {
        Observation obs = env.observation();
        obs.predictions = env.predict(obs);
        ASSERT_TRUE(within(env.features(obs), bounds, &where))
            << preset << " " << set << " step " << step << ": " << where;
        if (env.done()) break;
        env.step(wait(300.0, step == 1 ? Vec3(0.0, 2.0, 0.0) : Vec3::Zero()));
        ++step;
      }
      Observation absurd = env.observation();
      absurd.protected_object.state.velocity_mps *= 30.0;
      for (ObservedObject& d : absurd.debris) {
        d.covariance *= 1e20;
        d.state.position_m *= 1e3;
      }
      absurd.predictions = env.predict(env.observation());
      for (PredictedConjunction& c : absurd.predictions) c.relative_velocity_rtn_mps *= 1e3;
      EXPECT_TRUE(within(env.features(absurd), bounds, &where)) << preset << " " << set << ": " << where;
    }
  }
  Environment env(EnvironmentOptions::preset_by_name("paper"));
  EXPECT_THROW(env.feature_bounds(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace cambench
