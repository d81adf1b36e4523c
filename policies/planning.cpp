#include "planning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cambench/base/format.h"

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
      {"belief", T::kString, "covariance",
       "covariance (judge plans over the error the observation reports: the expected reward; with "
       "min-fuel, a bound on P(final Pc > threshold)) or point (the predicted Pc alone)"},
      {"risk", T::kNumber, "0.05", "belief=covariance with objective=min-fuel: that probability allowed"},
      {"belief_hours", T::kNumber, "1",
       "belief=covariance: judge so the encounters at most this far ahead (later ones are judged again "
       "at later decisions, with better observations)"},
      {"restore", T::kString, "on",
       "on: once the encounters that made it burn have passed, burn to take back the orbit's deviations "
       "where the reward gains; off"},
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
  // A Pc is at most 1: a trigger above it would never be met, and one that is not a number never.
  if (!(s.trigger_pc >= 0.0 && s.trigger_pc <= 1.0))
    throw std::invalid_argument("policy '" + name + "': trigger must be in [0, 1]");
  if (!(s.wait_s >= kMinWaitS))
    throw std::invalid_argument("policy '" + name + "': wait_days must be at least 1 s (1.2e-5 days)");
  if (candidates < 1 || candidates > 50)
    throw std::invalid_argument("policy '" + name + "': candidates must be in 1..50");
  s.candidates = static_cast<int>(candidates);
  if (!(s.spacing_s > 0.0))
    throw std::invalid_argument("policy '" + name + "': spacing_days must be positive");
  if (!(s.margin >= 0.0 && s.margin < 1.0))
    throw std::invalid_argument("policy '" + name + "': margin must be in [0, 1)");
  const std::string& belief = c.string("belief");
  if (belief != "covariance" && belief != "point")
    throw std::invalid_argument("policy '" + name +
                                "': parameter 'belief': expected covariance or point, got " +
                                quoted_value(belief));
  s.belief = belief == "covariance";
  s.risk = c.number("risk");
  const std::string& restore = c.string("restore");
  if (restore != "on" && restore != "off")
    throw std::invalid_argument("policy '" + name + "': parameter 'restore': expected on or off, got " +
                                quoted_value(restore));
  s.restore = restore == "on";
  s.belief_horizon_s = c.number("belief_hours") * 3600.0;
  if (!(s.belief_horizon_s >= 0.0 && s.belief_horizon_s <= 366.0 * 86400.0))
    throw std::invalid_argument("policy '" + name + "': belief_hours must be in [0, 8784]");
  if (!(s.risk > 0.0 && s.risk < 1.0))
    throw std::invalid_argument("policy '" + name + "': risk must be in (0, 1)");
  return s;
}

void RecedingHorizonPlanner::reset(const EpisodeInfo& info) {
  info_ = info;
  decision_ = 0;
  signed_deviations_ = {};
  burned_ = false;
  risky_until_s_ = -std::numeric_limits<double>::infinity();
}

double RecedingHorizonPlanner::score(const BurnEvaluator& e, int burn, const Vec3& dv) const {
  double excess = 0.0;
  const RewardValues v = e.predict_expected(burn, dv, &excess);
  return evaluate_reward(v, e.thresholds()).total - kPastThresholdSlope * excess;
}

// Whether coasting risks more than the trigger allows: the predicted Pc ahead over it, or, with
// belief, an expected Pc reward over the trigger's (a Pc t costs 1; each multiple of t past it 9 more).
bool RecedingHorizonPlanner::risky(const Observation& obs, std::span<const std::optional<FinalPcRisk>> risks,
                                   double threshold) const {
  std::vector<double> pcs;
  for (const PredictedConjunction& c : obs.predictions) {
    if (c.found && c.tca_s > obs.time_s) pcs.push_back(c.pc);
  }
  const double pc_ahead = combine_probabilities(pcs);
  if (pc_ahead > schedule_.trigger_pc) return true;
  if (!schedule_.belief) return false;
  double excess = 0.0;
  for (const std::optional<FinalPcRisk>& risk : risks) {
    if (risk) excess += risk->expected_excess();
  }
  return std::min(pc_ahead, threshold) + kPastThresholdSlope * excess * threshold > schedule_.trigger_pc;
}

Action RecedingHorizonPlanner::act(const Observation& obs) {
  ++decision_;
  Action coast;
  coast.wait_s = schedule_.wait_s;
  if (obs.fuel_left_mps <= 0.0) return coast;
  // The encounters judged over the observation's error, built once for the trigger and the plan (at
  // the threshold the evaluator plans against).
  const double threshold = info_.environment->thresholds[RewardComponent::kPc] * (1.0 - schedule_.margin);
  std::vector<std::optional<FinalPcRisk>> risks(obs.predictions.size());
  for (std::size_t i = 0; i < risks.size(); ++i) {
    if (schedule_.judges(obs.predictions[i], obs.time_s))
      risks[i].emplace(obs.predictions[i], *info_.environment, threshold);
  }
  const bool avoid = risky(obs, risks, threshold);
  if (avoid) {
    for (const PredictedConjunction& c : obs.predictions) {
      if ((c.found && c.tca_s > obs.time_s && c.pc > schedule_.trigger_pc) || schedule_.judges(c, obs.time_s))
        risky_until_s_ = std::max(risky_until_s_, c.tca_s);
    }
  }
  // Restore: once every encounter that made it plan has passed, a burn that takes back what the
  // avoidance burns did to the orbit, judged by the same reward (and kept clear of the encounters ahead).
  const bool restore = !avoid && schedule_.restore && burned_ && obs.time_s > risky_until_s_;
  if (!avoid && !restore) return coast;
  BurnEvaluator evaluator(
      info_, obs, restore ? std::vector<double>{obs.time_s} : schedule_.burn_times(obs, obs.predictions),
      obs.predictions, schedule_.margin, risks);
  if (schedule_.restore && burned_) {
    // Between burns the elements stay put in two-body; under perturbations a, e, i and RAAN of two
    // close orbits drift alike, but the argument of perigee of a near-circular orbit swings with the
    // short-period terms, so its record is not trusted there (its deviation keeps the upper bound).
    RewardValues record = signed_deviations_;
    const ForceModel& model = info_.predictor->force_model();
    if (model.zonal_degree() > 0 || model.has_drag())
      record[static_cast<std::size_t>(RewardComponent::kArgp)] = std::numeric_limits<double>::quiet_NaN();
    evaluator.set_signed_deviations(record);
  }
  const Plan plan = optimise(evaluator, obs);
  const double coast_reward = score(evaluator, 0, Vec3::Zero());
  const double gain_needed = restore ? kMinRestoreGain : 0.0;
  if (!(plan.predicted_reward > coast_reward + gain_needed) || plan.dv.norm() > obs.fuel_left_mps)
    return coast;
  if (plan.burn > 0) {
    // Burn later: come back then, with a better observation.
    Action wait;
    wait.wait_s = evaluator.burn_time_s(plan.burn) - obs.time_s;
    return wait;
  }
  // The exact re-check: the burned state through the full dynamics (epoch 0 is now).
  ObservedObject burned = obs.protected_object;
  burned.state.velocity_mps += evaluator.to_inertial(0, plan.dv);
  double excess = 0.0;
  RewardValues values = evaluator.predict_expected(0, plan.dv, &excess);
  values[static_cast<std::size_t>(RewardComponent::kPc)] =
      evaluator.combined_pc(info_.predictor->predict(obs.time_s, burned, obs.debris, obs.hbr_m), obs.time_s);
  const double exact_score =
      evaluate_reward(values, evaluator.thresholds()).total - kPastThresholdSlope * excess;
  if (!(exact_score > coast_reward + gain_needed)) return coast;
  if (restore && !(values[static_cast<std::size_t>(RewardComponent::kPc)] <= schedule_.trigger_pc))
    return coast;
  // The record of what its burns did to the elements: exact in two-body (the elements stay put between
  // burns), to first order under perturbations.
  const RewardValues change = evaluator.element_change(0, plan.dv);
  for (int c = static_cast<int>(RewardComponent::kA); c < kRewardComponentCount; ++c) {
    signed_deviations_[static_cast<std::size_t>(c)] += change[static_cast<std::size_t>(c)];
  }
  burned_ = !restore;  // one restoring burn after each avoidance: the next waits for a new avoidance
  Action burn = coast;
  burn.dv_mps = plan.dv;
  return burn;
}

}  // namespace cambench
