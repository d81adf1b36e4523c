// What the built-in planners share (private to the policies library): the `info` parameter, reading
// the schedule parameters, and the receding-horizon loop around an optimiser.
#pragma once

#include <string>
#include <vector>

#include "cambench/policies/burn_evaluator.h"
#include "cambench/policies/registry.h"

namespace cambench {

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
  double predicted_reward = -1e300;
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
  const EpisodeInfo& info() const { return info_; }
  int decision() const { return decision_; }

 private:
  PlannerSchedule schedule_;
  bool truth_;
  EpisodeInfo info_;
  int decision_ = 0;
};

}  // namespace cambench
