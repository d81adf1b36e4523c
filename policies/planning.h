// What the built-in planners share (private to the policies library): the `info` parameter, reading
// the schedule parameters, and the receding-horizon loop around an optimiser.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cambench/policies/burn_evaluator.h"
#include "cambench/policies/registry.h"

namespace cambench {

// The planners' ranking penalty: the reward's slope past a threshold (kPastThresholdSlope, reward.h)
// raised a hundredfold, so that a plan trades a threshold away only when none can keep them all.
inline constexpr double kExcessWeight = 100.0 * kPastThresholdSlope;
// A restoring burn is made only when it gains at least this much reward (a metre of semi-major axis
// is 0.01): below it, a burn is not worth an operator's manoeuvre.
inline constexpr double kMinRestoreGain = 1e-3;

// `info=observation` (default) or `info=truth` (an oracle, for calibration only).
inline const char* kInfoDoc = "observation, or truth: an oracle with perfect knowledge, for calibration only";
bool parse_info(const PolicyConfig& config);

// "R", "T", "N", "-R", "-T" or "-N": a unit vector of the protected object's RTN frame; throws
// std::invalid_argument naming the policy's `direction` parameter otherwise.
Vec3 direction_rtn(const std::string& name, const std::string& policy);
inline const char* kDirectionDoc = "R, T, N, -R, -T or -N of the protected object's RTN frame";

// The schedule parameters every planner takes, with these defaults.
std::vector<PolicyParameter> schedule_parameters();
PlannerSchedule read_schedule(const PolicyConfig& config);

// A burn the optimiser proposes: at candidate epoch `burn`, delta-v in the environment's dv frame.
struct Plan {
  int burn = 0;
  Vec3 dv = Vec3::Zero();
  double predicted_reward = -1e300;  // its score (RecedingHorizonPlanner::score)
};

// At each decision: when the Pc predicted ahead exceeds the trigger, ask the optimiser for the best
// burn over the candidate epochs; a burn planned for later becomes a wait until then (to re-plan with
// better observations); a burn planned for now is re-checked by propagating the burned state through
// the full dynamics, and made only if it still beats coasting.
class RecedingHorizonPlanner : public Policy {
 public:
  RecedingHorizonPlanner(PlannerSchedule schedule, bool truth) : schedule_(schedule), truth_(truth) {}
  ObservationNeeds needs() const override { return {true, false, truth_}; }
  void reset(const EpisodeInfo& info) override;
  Action act(const Observation& observation) override;

 protected:
  virtual Plan optimise(const BurnEvaluator& evaluator, const Observation& observation) = 0;
  // What a plan is judged by: its predicted reward; with `belief`, its expected reward over the
  // observation's error for the encounters within the belief horizon (BurnEvaluator::predict_expected).
  double score(const BurnEvaluator& evaluator, int burn, const Vec3& dv) const;
  const PlannerSchedule& schedule() const { return schedule_; }
  const EpisodeInfo& info() const { return info_; }
  int decision() const { return decision_; }

 private:
  bool risky(const Observation& observation, std::span<const std::optional<FinalPcRisk>> risks,
             double threshold) const;

  PlannerSchedule schedule_;
  bool truth_;
  EpisodeInfo info_;
  int decision_ = 0;
  RewardValues signed_deviations_{};  // the deviations its burns made, with their signs (kA..kArgp)
  bool burned_ = false;               // an avoidance burn not yet restored
  double risky_until_s_ = 0.0;        // the last TCA that made it plan
};

}  // namespace cambench
