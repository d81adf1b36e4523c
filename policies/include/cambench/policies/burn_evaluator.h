// A fast prediction of what a burn does to the encounters ahead, for planners (design §13): the
// protected object's observed state is propagated once with its state-transition matrix, so that a
// candidate burn dv at time t_b moves the protected object at each later TCA by
// Phi(tca, t_b) [0; dv] to first order, and the Pc of the moved encounter, the fuel and the element
// change of the burn give the predicted reward (design §8) in microseconds.
#pragma once

#include <span>
#include <vector>

#include "cambench/core/conjunction_prediction.h"
#include "cambench/core/environment.h"
#include "cambench/core/reward.h"
#include "cambench/policies/policy.h"

namespace cambench {

class BurnEvaluator {
 public:
  // `burn_times_s`: candidate burn epochs, at or after the observation's time, increasing.
  // `ahead`: the observation's predicted conjunctions (Observation::predictions).
  // `margin`: plan against thresholds this fraction tighter than the reward's, so that the
  // linearisation's error does not carry an outcome just past a threshold.
  BurnEvaluator(const EpisodeInfo& info, const Observation& observation, std::vector<double> burn_times_s,
                const std::vector<PredictedConjunction>& ahead, double margin = 0.0);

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
  // Pc of the conjunctions ahead after the burn (combined).
  double predicted_pc(int k, const Vec3& dv) const;

  const RewardThresholds& thresholds() const { return thresholds_; }
  double fuel_left_mps() const { return fuel_left_mps_; }

 private:
  struct Encounter {
    PredictedConjunction conjunction;
    std::vector<Mat6> phi_from_burn;  // Phi(tca, t_b) for each candidate burn before the TCA
  };
  const ConjunctionPredictor* predictor_;
  EnvironmentOptions::DvFrame dv_frame_;
  RewardThresholds thresholds_;
  RewardValues known_;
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
  // Candidate burn times: now, now + spacing, ... while before the last risky TCA (and the window).
  std::vector<double> burn_times(const Observation& observation,
                                 const std::vector<PredictedConjunction>& ahead) const;
};

}  // namespace cambench
