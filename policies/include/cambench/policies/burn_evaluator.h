// A fast prediction of what a burn does to the encounters ahead, for planners (design §13): the
// protected object's observed state is propagated once with its state-transition matrix, so that a
// candidate burn dv at time t_b moves the protected object at each later TCA by
// Phi(tca, t_b) [0; dv] to first order, and the Pc of the moved encounter, the fuel and the element
// change of the burn give the predicted reward (design §8) in microseconds.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "cambench/conjunction/conjunction_prediction.h"
#include "cambench/env/environment.h"
#include "cambench/env/reward.h"
#include "cambench/policies/final_pc_risk.h"
#include "cambench/policies/policy.h"

namespace cambench {

class BurnEvaluator {
 public:
  // `burn_times_s`: candidate burn epochs, at or after the observation's time, increasing.
  // `ahead`: the observation's predicted conjunctions (Observation::predictions).
  // `margin`: plan against thresholds this fraction tighter than the reward's, so that the
  // linearisation's error does not carry an outcome just past a threshold.
  // `risks`: empty, or one per entry of `ahead`: the FinalPcRisk of each encounter to be judged over
  // the observation's error (at the margin-tightened threshold), for predicted_exceedance,
  // predicted_pc_excess and predict_expected.
  BurnEvaluator(const EpisodeInfo& info, const Observation& observation, std::vector<double> burn_times_s,
                const std::vector<PredictedConjunction>& ahead, double margin = 0.0,
                std::span<const std::optional<FinalPcRisk>> risks = {});

  int burn_time_count() const { return static_cast<int>(burn_times_s_.size()); }
  double burn_time_s(int k) const { return burn_times_s_[static_cast<std::size_t>(k)]; }
  // The protected object's predicted state just before the k-th candidate burn.
  const CartesianState& state_at_burn(int k) const { return burn_states_[static_cast<std::size_t>(k)]; }
  // A burn given in the environment's dv frame, in inertial axes at the k-th candidate epoch.
  Vec3 to_inertial(int k, const Vec3& dv) const;

  // Predicted reward component values after a burn dv (in the environment's dv frame) at candidate k:
  // Pc of the conjunctions still ahead of the observation, fuel used so far plus |dv|, and the
  // deviations known now plus those of the burn (an upper bound when several burns add up).
  RewardValues predict(int k, const Vec3& dv) const;
  double predicted_reward(int k, const Vec3& dv) const;
  // The same without a burn.
  RewardValues predict_coast() const;
  // The signed element change of a burn dv at candidate k (a, e, i, RAAN, argp at kA..kArgp, angles
  // wrapped to [-pi, pi); the other entries 0).
  RewardValues element_change(int k, const Vec3& dv) const;
  // Deviations with their signs (the planner's own record of its burns): predict() then takes a
  // burn's deviations as |signed + change|, so that a burn can undo an earlier one, instead of the
  // upper bound known + |change|. A NaN component keeps the upper bound.
  void set_signed_deviations(const RewardValues& signed_deviations) { signed_ = signed_deviations; }
  // Pc of the conjunctions ahead after the burn (combined). With `pc_excess`: as predict_expected.
  double predicted_pc(int k, const Vec3& dv, double* pc_excess = nullptr) const;
  // The predicted miss (normal to the relative velocity) of the encounter with debris `debris` after
  // the burn; infinity when it has none ahead.
  double predicted_miss_m(int k, const Vec3& dv, int debris) const;
  // Over the observation's reported error, for the encounters given a FinalPcRisk: the probability
  // that the Pc the episode scores exceeds the (margin-tightened) Pc threshold t after the burn,
  // 1 - prod(1 - p_i); and the expected excess E[max(0, Pc - t)] / t, summed over them. Both 0
  // without risks or when the observation is exact.
  double predicted_exceedance(int k, const Vec3& dv) const;
  double predicted_pc_excess(int k, const Vec3& dv) const;
  // predict() for an expected reward: the Pc of each encounter judged by its FinalPcRisk is clipped
  // at the threshold t, and its expected excess over t goes to `*pc_excess` (summed), so that the
  // expected reward is evaluate_reward(values) - 9 * pc_excess. Without FinalPcRisk it is predict().
  RewardValues predict_expected(int k, const Vec3& dv, double* pc_excess) const;
  // The combined Pc of conjunctions predicted otherwise (a burn re-checked through the full dynamics)
  // as predict_expected takes it: the Pc of debris judged by FinalPcRisk clipped at the threshold.
  double combined_pc(const std::vector<PredictedConjunction>& conjunctions, double time_s) const;

  const RewardThresholds& thresholds() const { return thresholds_; }
  double fuel_left_mps() const { return fuel_left_mps_; }

 private:
  struct Encounter {
    PredictedConjunction conjunction;
    std::vector<Mat6> phi_from_burn;  // Phi(tca, t_b) for each candidate burn before the TCA
    std::optional<FinalPcRisk> risk;  // when it is judged over the observation's error
  };
  const ConjunctionPredictor* predictor_;
  EnvironmentOptions::DvFrame dv_frame_;
  RewardThresholds thresholds_;
  RewardValues known_;
  std::optional<RewardValues> signed_;
  double fuel_left_mps_;
  double mu_m3ps2_;
  std::vector<double> burn_times_s_;
  std::vector<CartesianState> burn_states_;
  std::vector<KeplerianElements> burn_elements_;
  std::vector<Encounter> encounters_;
};

// The planners' common parameters and how they read them.
struct PlannerSchedule {
  double wait_s = 0.02 * 86400.0;  // between decisions when nothing is planned
  double trigger_pc = 1e-5;        // plan only when the predicted Pc ahead exceeds this
  int candidates = 4;              // burn epochs considered: now and the next ones, `spacing_s` apart
  double spacing_s = 0.02 * 86400.0;
  double margin = 0.05;  // BurnEvaluator's threshold margin
  // Belief (docs/policies.md): judge the encounters within `belief_horizon_s` over the observation's
  // error (FinalPcRisk): plans by their expected reward, and plan when that expectation of coasting
  // passes the trigger's, even where the predicted Pc does not; with min-fuel, P(final Pc > threshold)
  // at most `risk`. A later encounter is judged again at a later decision, with a better observation.
  bool belief = false;
  double risk = 0.05;
  double belief_horizon_s = 3600.0;
  // After the encounters that made it burn: burn to take the deviations back where the reward gains.
  bool restore = false;
  // Whether `conjunction`, seen at `time_s`, is judged over the observation's error (belief, ahead
  // and within the horizon).
  bool judges(const PredictedConjunction& conjunction, double time_s) const;
  // Candidate burn times: now, now + spacing, ... while before the last risky TCA (and the window).
  std::vector<double> burn_times(const Observation& observation,
                                 const std::vector<PredictedConjunction>& ahead) const;
};

}  // namespace cambench
