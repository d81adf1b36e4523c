// The planners' linear (STM) prediction of a burn against the full dynamics: the burned orbit
// propagated again and its encounter scored the same way.
#include "cambench/policies/burn_evaluator.h"

#include <gtest/gtest.h>

#include <limits>

#include "cambench/astro/constants.h"
#include "cambench/astro/frames.h"
#include "cambench/astro/kepler.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

Scenario planted(const std::string& force_model) {
  const double mu = default_constants().mu_m3ps2;
  Scenario s;
  s.id = "planted";
  s.duration_s = 6000.0;
  s.force_model = force_model;
  s.mu_m3ps2 = mu;
  const CartesianState p = elements_to_state({7.0e6, 0.001, 0.9, 0.3, 0.2, 0.1}, mu);
  s.objects.push_back({"PROTECTED", p, 10.0, 10.0, {}, 0.0, {}});
  // A debris passing 30 m radially from the protected object at t = 4000 s under the scenario's
  // dynamics: built there and carried back.
  const ForceModel model = ForceModel::parse(force_model);
  Propagator forward(model, 0.0, {p});
  forward.propagate_to(4000.0);
  const CartesianState at = forward.state(0);
  const Vec3 r_hat = at.position_m.normalized();
  const CartesianState debris{at.position_m + 30.0 * r_hat,
                              1.04 * (Eigen::AngleAxisd(1.7, r_hat) * at.velocity_mps)};
  Propagator back(model, 4000.0, {debris});
  back.propagate_to(0.0);
  s.objects.push_back({"DEBRIS", back.state(0), 1.0, 0.0, {}, 0.0, 4000.0});
  return s;
}

// The Pc and miss after a burn, through the full dynamics.
double exact_pc(const Environment& env, const Observation& obs, double burn_time_s, const Vec3& dv_rtn) {
  std::vector<CartesianState> states{obs.protected_object.state};
  for (const ObservedObject& d : obs.debris) states.push_back(d.state);
  Propagator p(env.predictor().force_model(), obs.time_s, states, env.predictor().propagator_options());
  p.propagate_to(burn_time_s);
  ObservedObject burned = obs.protected_object;
  burned.state = p.state(0);
  burned.state.velocity_mps += rtn_to_inertial(dv_rtn, burned.state);
  std::vector<ObservedObject> debris = obs.debris;
  debris[0].state = p.state(1);
  const auto ahead = env.predictor().predict(burn_time_s, burned, debris, obs.hbr_m);
  // Scored with the covariances known at the observation (those the linear prediction uses).
  const PredictedConjunction& now = obs.predictions[0];
  return env.predictor().score(ahead[0].protected_at_tca, now.cov_protected_m2, now.radius_protected_m,
                               ahead[0].debris_at_tca, now.cov_debris_m2, now.radius_debris_m, now.hbr_m);
}

TEST(BurnEvaluatorTest, LinearPredictionMatchesTheFullDynamics) {
  for (const char* model : {"two-body", "j2"}) {
    EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
    o.noise = false;
    Environment env(o);
    env.reset(planted(model), 1);
    Observation obs = env.observation();
    obs.predictions = env.predict(obs);
    ASSERT_TRUE(obs.predictions[0].found);
    ASSERT_GT(obs.predictions[0].pc, 1e-6) << "miss " << obs.predictions[0].miss_m;
    EpisodeInfo info;
    info.environment = &env.options();
    info.predictor = &env.predictor();
    const BurnEvaluator e(info, obs, {0.0, 1500.0}, obs.predictions);
    EXPECT_NEAR(e.predicted_pc(0, Vec3::Zero()), obs.predictions[0].pc, 1e-15);
    for (const Vec3& dv : {Vec3(0.0, 0.02, 0.0), Vec3(0.05, 0.0, 0.0), Vec3(0.0, -0.01, 0.03)}) {
      for (int k = 0; k < 2; ++k) {
        const double exact = exact_pc(env, obs, e.burn_time_s(k), dv);
        const double linear = e.predicted_pc(k, dv);
        EXPECT_NEAR(linear, exact, 0.02 * exact + 1e-12)
            << model << " dv " << dv.transpose() << " epoch " << k;
        EXPECT_NE(linear, obs.predictions[0].pc);  // the burn does move the encounter
      }
    }
    // Fuel and element change of a burn: exact for the burn itself.
    const Vec3 dv(0.01, 0.1, -0.02);
    const RewardValues v = e.predict(0, dv);
    EXPECT_NEAR(v[static_cast<std::size_t>(RewardComponent::kFuel)], dv.norm(), 1e-15);
    const double mu = env.predictor().force_model().constants().mu_m3ps2;
    const CartesianState x = obs.protected_object.state;
    const KeplerianElements before = state_to_elements(x, mu);
    const KeplerianElements after =
        state_to_elements({x.position_m, x.velocity_mps + rtn_to_inertial(dv, x)}, mu);
    EXPECT_NEAR(v[static_cast<std::size_t>(RewardComponent::kA)], std::abs(after.a_m - before.a_m), 1e-6);
  }
}

// The FinalPcRisk of every encounter of `predictions` (as the planners build them for those they judge).
std::vector<std::optional<FinalPcRisk>> every_risk(const std::vector<PredictedConjunction>& predictions,
                                                   const EnvironmentOptions& o, double threshold) {
  std::vector<std::optional<FinalPcRisk>> risks(predictions.size());
  for (std::size_t i = 0; i < predictions.size(); ++i) risks[i].emplace(predictions[i], o, threshold);
  return risks;
}

// Given their FinalPcRisk the evaluator judges encounters by it, moved by the burn as the point
// prediction is; without one (an encounter the planner does not judge), or with an exact observation,
// it is the point prediction.
TEST(BurnEvaluatorTest, BeliefJudgesTheMovedEncounterOverTheReportedError) {
  const EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");  // noise on
  Environment env(o);
  env.reset(planted("two-body"), 3);
  Observation obs = env.observation();
  obs.predictions = env.predict(obs);
  ASSERT_TRUE(obs.predictions[0].found);
  EpisodeInfo info;
  info.environment = &env.options();
  info.predictor = &env.predictor();
  constexpr double kMargin = 0.05;
  const double threshold = o.thresholds[RewardComponent::kPc] * (1.0 - kMargin);
  const FinalPcRisk risk(obs.predictions[0], o, threshold);
  ASSERT_TRUE(risk.active());
  ASSERT_GT(risk.expected_excess(), 0.0);

  const BurnEvaluator point(info, obs, {0.0, 1500.0}, obs.predictions, kMargin);
  const auto risks = every_risk(obs.predictions, o, threshold);
  const std::vector<std::optional<FinalPcRisk>> unjudged(obs.predictions.size());
  const BurnEvaluator belief(info, obs, {0.0, 1500.0}, obs.predictions, kMargin, risks);
  const BurnEvaluator beyond(info, obs, {0.0, 1500.0}, obs.predictions, kMargin, unjudged);
  const std::vector<std::optional<FinalPcRisk>> one_too_many(obs.predictions.size() + 1);
  EXPECT_THROW(BurnEvaluator(info, obs, {0.0}, obs.predictions, kMargin, one_too_many),
               std::invalid_argument);
  EXPECT_NEAR(belief.predicted_exceedance(0, Vec3::Zero()), risk.exceedance(), 1e-15);
  EXPECT_DOUBLE_EQ(belief.predicted_pc_excess(0, Vec3::Zero()), risk.expected_excess());
  for (const BurnEvaluator* none : {&point, &beyond}) {
    EXPECT_EQ(none->predicted_exceedance(0, Vec3::Zero()), 0.0);
    double excess = -1.0;
    const RewardValues v = none->predict_expected(0, Vec3(0.0, 0.02, 0.0), &excess);
    EXPECT_EQ(excess, 0.0);
    EXPECT_EQ(v, none->predict(0, Vec3(0.0, 0.02, 0.0)));
  }
  // The expected reward clips the judged encounter's Pc at the threshold and charges its expected excess.
  for (const Vec3& dv : {Vec3(0.0, 0.02, 0.0), Vec3(0.3, 0.0, 0.0), Vec3(0.0, -0.05, 0.1)}) {
    for (int k = 0; k < 2; ++k) {
      double excess = 0.0;
      const RewardValues v = belief.predict_expected(k, dv, &excess);
      EXPECT_EQ(v[0], std::min(point.predicted_pc(k, dv), threshold));
      EXPECT_EQ(excess, belief.predicted_pc_excess(k, dv));
    }
  }
  // A burn that moves the encounter tens of kilometres away leaves nothing to fear.
  EXPECT_LT(belief.predicted_pc_excess(0, Vec3(0.0, 3.0, 0.0)), 1e-9);
  EXPECT_LT(belief.predicted_exceedance(0, Vec3(0.0, 3.0, 0.0)), 1e-9);

  // Without noise the observation is the truth: belief changes nothing.
  EnvironmentOptions exact = o;
  exact.noise = false;
  Environment env_exact(exact);
  env_exact.reset(planted("two-body"), 3);
  Observation obs_exact = env_exact.observation();
  obs_exact.predictions = env_exact.predict(obs_exact);
  info.environment = &env_exact.options();
  info.predictor = &env_exact.predictor();
  const auto exact_risks = every_risk(obs_exact.predictions, exact, threshold);
  const BurnEvaluator exact_belief(info, obs_exact, {0.0}, obs_exact.predictions, kMargin, exact_risks);
  const BurnEvaluator exact_point(info, obs_exact, {0.0}, obs_exact.predictions, kMargin);
  double excess = -1.0;
  EXPECT_EQ(exact_belief.predict_expected(0, Vec3(0.0, 0.02, 0.0), &excess),
            exact_point.predict(0, Vec3(0.0, 0.02, 0.0)));
  EXPECT_EQ(excess, 0.0);
}

// With the signed record of earlier burns a burn can take their deviations back; without it the
// evaluator adds the burn's change to what is known (an upper bound).
TEST(BurnEvaluatorTest, SignedDeviationsLetABurnUndoAnother) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  o.noise = false;
  Environment env(o);
  env.reset(planted("two-body"), 1);
  Observation obs = env.observation();
  obs.predictions = env.predict(obs);
  EpisodeInfo info;
  info.environment = &env.options();
  info.predictor = &env.predictor();
  BurnEvaluator e(info, obs, {0.0}, obs.predictions);
  const Vec3 dv(0.0, 0.03, 0.0);
  const RewardValues change = e.element_change(0, dv);
  const double mu = env.predictor().force_model().constants().mu_m3ps2;
  const CartesianState x = obs.protected_object.state;
  const KeplerianElements before = state_to_elements(x, mu);
  const KeplerianElements after =
      state_to_elements({x.position_m, x.velocity_mps + rtn_to_inertial(dv, x)}, mu);
  constexpr auto kA = static_cast<std::size_t>(RewardComponent::kA);
  constexpr auto kE = static_cast<std::size_t>(RewardComponent::kE);
  constexpr auto kArgp = static_cast<std::size_t>(RewardComponent::kArgp);
  EXPECT_DOUBLE_EQ(change[kA], after.a_m - before.a_m);
  EXPECT_GT(change[kA], 50.0);  // about 55 m for 3 cm/s along track at 7000 km
  EXPECT_DOUBLE_EQ(change[kE], after.e - before.e);
  // An earlier burn that raised a by as much: undone exactly, its other deviations kept as recorded.
  RewardValues record{};
  record[kA] = -change[kA];
  record[kArgp] = std::numeric_limits<double>::quiet_NaN();  // not trusted: the upper bound
  e.set_signed_deviations(record);
  const RewardValues undone = e.predict(0, dv);
  EXPECT_NEAR(undone[kA], 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(undone[kE], std::abs(change[kE]));
  EXPECT_DOUBLE_EQ(undone[kArgp], obs.known_values[kArgp] + std::abs(change[kArgp]));
}

TEST(BurnEvaluatorTest, CandidateEpochsStopBeforeTheLastRiskyEncounter) {
  PlannerSchedule s;
  s.candidates = 5;
  s.spacing_s = 1000.0;
  s.trigger_pc = 1e-6;
  Observation obs;
  obs.time_s = 500.0;
  obs.end_s = 86400.0;
  PredictedConjunction risky;
  risky.found = true;
  risky.tca_s = 3000.0;
  risky.pc = 1e-3;
  PredictedConjunction harmless = risky;
  harmless.tca_s = 80000.0;
  harmless.pc = 1e-9;
  EXPECT_EQ(s.burn_times(obs, {risky, harmless}), (std::vector<double>{500.0, 1500.0, 2500.0}));
  EXPECT_EQ(s.burn_times(obs, {harmless}), (std::vector<double>{500.0}));
  // With belief, an encounter within the horizon is judged over the error, and counts as risky for
  // the candidate epochs even with a diluted Pc; one beyond it, or passed, is not.
  s.belief = true;
  s.belief_horizon_s = 3600.0;
  PredictedConjunction diluted = harmless;
  diluted.tca_s = 3900.0;
  EXPECT_TRUE(s.judges(diluted, obs.time_s));
  EXPECT_FALSE(s.judges(harmless, obs.time_s));
  EXPECT_FALSE(s.judges(diluted, 4000.0));
  EXPECT_EQ(s.burn_times(obs, {diluted, harmless}), (std::vector<double>{500.0, 1500.0, 2500.0, 3500.0}));
  s.belief = false;
  EXPECT_FALSE(s.judges(diluted, obs.time_s));
}

}  // namespace
}  // namespace cambench
