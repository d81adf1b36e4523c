#include "planning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cambench/core/format.h"

namespace cambench {

Vec3 direction_rtn(const std::string& name, const std::string& policy) {
  const bool signed_name = !name.empty() && (name[0] == '-' || name[0] == '+');
  const double sign = signed_name && name[0] == '-' ? -1.0 : 1.0;
  const std::string axis = name.substr(signed_name ? 1 : 0);
  if (axis == "R") return Vec3(sign, 0, 0);
  if (axis == "T") return Vec3(0, sign, 0);
  if (axis == "N") return Vec3(0, 0, sign);
  throw std::invalid_argument("policy '" + policy +
                              "': parameter 'direction': expected R, T, N, -R, -T or -N, got " +
                              quoted_value(name));
}

bool parse_info(const PolicyConfig& config) {
  const std::string& info = config.string("info");
  if (info != "observation" && info != "truth")
    throw std::invalid_argument("policy '" + config.spec().name +
                                "': parameter 'info': expected observation or truth, got " +
                                quoted_value(info));
  return info == "truth";
}

std::vector<PolicyParameter> schedule_parameters() {
  using T = PolicyParameter::Type;
  return {
      {"trigger", T::kNumber, "1e-5", "plan only when the Pc predicted ahead exceeds this"},
      {"wait_days", T::kNumber, "0.02", "time between decisions when no burn is planned"},
      {"candidates", T::kInteger, "3", "burn epochs considered: now and the next ones"},
      {"spacing_days", T::kNumber, "0.02", "time between candidate burn epochs"},
      {"margin", T::kNumber, "0.05", "plan against thresholds this fraction tighter (linearisation error)"},
      {"info", T::kString, "observation", kInfoDoc}};
}

PlannerSchedule read_schedule(const PolicyConfig& c) {
  PlannerSchedule s;
  s.trigger_pc = c.number("trigger");
  s.wait_s = c.number("wait_days") * 86400.0;
  const long long candidates = c.integer("candidates");  // checked before it is narrowed to int
  s.spacing_s = c.number("spacing_days") * 86400.0;
  s.margin = c.number("margin");
  const std::string name = c.spec().name;
  if (!(s.trigger_pc >= 0.0))
    throw std::invalid_argument("policy '" + name + "': trigger must not be negative");
  if (!(s.wait_s >= kMinWaitS))
    throw std::invalid_argument("policy '" + name + "': wait_days must be at least 1 s (1.2e-5 days)");
  if (candidates < 1 || candidates > 50)
    throw std::invalid_argument("policy '" + name + "': candidates must be in 1..50");
  s.candidates = static_cast<int>(candidates);
  if (!(s.spacing_s > 0.0))
    throw std::invalid_argument("policy '" + name + "': spacing_days must be positive");
  if (!(s.margin >= 0.0 && s.margin < 1.0))
    throw std::invalid_argument("policy '" + name + "': margin must be in [0, 1)");
  return s;
}

void RecedingHorizonPlanner::reset(const EpisodeInfo& info) {
  info_ = info;
  decision_ = 0;
}

Action RecedingHorizonPlanner::act(const Observation& obs) {
  ++decision_;
  Action coast;
  coast.wait_s = schedule_.wait_s;
  double pc_ahead = 0.0;
  std::vector<double> pcs;
  for (const PredictedConjunction& c : obs.predictions) {
    if (c.found && c.tca_s > obs.time_s) pcs.push_back(c.pc);
  }
  pc_ahead = combine_probabilities(pcs);
  if (pc_ahead <= schedule_.trigger_pc || obs.fuel_left_mps <= 0.0) return coast;
  const BurnEvaluator evaluator(info_, obs, schedule_.burn_times(obs, obs.predictions), obs.predictions,
                                schedule_.margin);
  const Plan plan = optimise(evaluator, obs);
  const double coast_reward = evaluate_reward(evaluator.predict_coast(), evaluator.thresholds()).total;
  if (!(plan.predicted_reward > coast_reward) || plan.dv.norm() > obs.fuel_left_mps) return coast;
  if (plan.burn > 0) {
    // Burn later: come back then, with a better observation.
    Action wait;
    wait.wait_s = evaluator.burn_time_s(plan.burn) - obs.time_s;
    return wait;
  }
  // The exact re-check: the burned state through the full dynamics (epoch 0 is now).
  ObservedObject burned = obs.protected_object;
  burned.state.velocity_mps += evaluator.to_inertial(0, plan.dv);
  std::vector<double> exact;
  for (const PredictedConjunction& c : info_.predictor->predict(obs.time_s, burned, obs.debris, obs.hbr_m)) {
    if (c.found && c.tca_s > obs.time_s) exact.push_back(c.pc);
  }
  RewardValues values = evaluator.predict(0, plan.dv);
  values[static_cast<std::size_t>(RewardComponent::kPc)] = combine_probabilities(exact);
  if (!(evaluate_reward(values, evaluator.thresholds()).total > coast_reward)) return coast;
  Action burn = coast;
  burn.dv_mps = plan.dv;
  return burn;
}

}  // namespace cambench
