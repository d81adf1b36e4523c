// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 matrix kernels used by the
// 6x6 inverse below (Eigen/src/Core/arch/AVX512/PacketMath.h); the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/policies/burn_evaluator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cambench/astro/frames.h"
#include "cambench/astro/kepler.h"

namespace cambench {

BurnEvaluator::BurnEvaluator(const EpisodeInfo& info, const Observation& obs,
                             std::vector<double> burn_times_s, const std::vector<PredictedConjunction>& ahead,
                             double margin, std::span<const std::optional<FinalPcRisk>> risks)
    : predictor_(info.predictor),
      dv_frame_(info.environment->dv_frame),
      thresholds_(info.environment->thresholds),
      known_(obs.known_values),
      fuel_left_mps_(obs.fuel_left_mps),
      mu_m3ps2_(info.predictor->force_model().constants().mu_m3ps2),
      burn_times_s_(std::move(burn_times_s)) {
  if (burn_times_s_.empty()) throw std::invalid_argument("BurnEvaluator needs at least one burn time");
  if (!risks.empty() && risks.size() != ahead.size())
    throw std::invalid_argument("BurnEvaluator: risks must be empty or one per conjunction ahead");
  for (double& t : thresholds_.values) t *= 1.0 - margin;
  // One propagation of the protected object with its STM through every epoch needed, in time order.
  std::vector<double> epochs = burn_times_s_;
  for (const PredictedConjunction& c : ahead) {
    if (c.found && c.tca_s > obs.time_s) epochs.push_back(c.tca_s);
  }
  std::sort(epochs.begin(), epochs.end());
  epochs.erase(std::unique(epochs.begin(), epochs.end()), epochs.end());
  PropagatorOptions options = predictor_->propagator_options();
  options.compute_stm = true;
  Propagator p(predictor_->force_model(), obs.time_s, {obs.protected_object.state}, options);
  std::vector<CartesianState> states(epochs.size());
  std::vector<Mat6> phi(epochs.size());  // Phi(epoch, now)
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    if (epochs[k] > p.time_s()) p.propagate_to(epochs[k], Propagator::Landing::kInterpolated);
    states[k] = p.state(0);
    phi[k] = p.stm(0);
  }
  const auto index_of = [&](double t) {
    return static_cast<std::size_t>(std::lower_bound(epochs.begin(), epochs.end(), t) - epochs.begin());
  };
  std::vector<Mat6> phi_burn_inverse;
  for (double t : burn_times_s_) {
    const std::size_t i = index_of(t);
    burn_states_.push_back(states[i]);
    burn_elements_.push_back(state_to_elements(states[i], mu_m3ps2_));
    phi_burn_inverse.emplace_back(phi[i].inverse());
  }
  for (std::size_t i = 0; i < ahead.size(); ++i) {
    const PredictedConjunction& c = ahead[i];
    if (!c.found || c.tca_s <= obs.time_s) continue;
    Encounter e{c, {}, risks.empty() ? std::nullopt : risks[i]};
    const Mat6& phi_tca = phi[index_of(c.tca_s)];
    for (std::size_t b = 0; b < burn_times_s_.size(); ++b) {
      e.phi_from_burn.push_back(burn_times_s_[b] < c.tca_s ? Mat6(phi_tca.lazyProduct(phi_burn_inverse[b]))
                                                           : Mat6::Zero());
    }
    encounters_.push_back(std::move(e));
  }
}

Vec3 BurnEvaluator::to_inertial(int k, const Vec3& dv) const {
  return dv_frame_ == EnvironmentOptions::DvFrame::kRtn ? rtn_to_inertial(dv, state_at_burn(k)) : dv;
}

double BurnEvaluator::predicted_pc(int k, const Vec3& dv, double* pc_excess) const {
  const Vec3 dv_inertial = to_inertial(k, dv);
  std::vector<double> pcs;
  pcs.reserve(encounters_.size());
  if (pc_excess) *pc_excess = 0.0;
  for (const Encounter& e : encounters_) {
    const PredictedConjunction& c = e.conjunction;
    CartesianState moved = c.protected_at_tca;
    const Mat6& phi = e.phi_from_burn[static_cast<std::size_t>(k)];
    moved.position_m += phi.topRightCorner<3, 3>() * dv_inertial;
    moved.velocity_mps += phi.bottomRightCorner<3, 3>() * dv_inertial;
    double pc = predictor_->score(moved, c.cov_protected_m2, c.radius_protected_m, c.debris_at_tca,
                                  c.cov_debris_m2, c.radius_debris_m, c.hbr_m);
    if (pc_excess && e.risk && e.risk->active()) {
      pc = std::min(pc, thresholds_[RewardComponent::kPc]);
      *pc_excess += e.risk->expected_excess(moved.position_m - c.protected_at_tca.position_m);
    }
    pcs.push_back(pc);
  }
  return combine_probabilities(pcs);
}

double BurnEvaluator::predicted_exceedance(int k, const Vec3& dv) const {
  const Vec3 dv_inertial = to_inertial(k, dv);
  double none = 1.0;  // probability that no encounter ends above the threshold
  for (const Encounter& e : encounters_) {
    if (!e.risk || !e.risk->active()) continue;
    const Mat6& phi = e.phi_from_burn[static_cast<std::size_t>(k)];
    none *= 1.0 - e.risk->exceedance(phi.topRightCorner<3, 3>() * dv_inertial);
  }
  return 1.0 - none;
}

double BurnEvaluator::predicted_pc_excess(int k, const Vec3& dv) const {
  double excess = 0.0;
  predicted_pc(k, dv, &excess);
  return excess;
}

double BurnEvaluator::predicted_miss_m(int k, const Vec3& dv, int debris) const {
  const Vec3 dv_inertial = to_inertial(k, dv);
  double smallest = std::numeric_limits<double>::infinity();
  for (const Encounter& e : encounters_) {
    const PredictedConjunction& c = e.conjunction;
    if (c.debris != debris) continue;
    const Mat6& phi = e.phi_from_burn[static_cast<std::size_t>(k)];
    CartesianState moved = c.protected_at_tca;
    moved.position_m += phi.topRightCorner<3, 3>() * dv_inertial;
    moved.velocity_mps += phi.bottomRightCorner<3, 3>() * dv_inertial;
    smallest = std::min(smallest, miss_normal_to_relative_velocity(moved, c.debris_at_tca).norm());
  }
  return smallest;
}

double BurnEvaluator::combined_pc(const std::vector<PredictedConjunction>& conjunctions,
                                  double time_s) const {
  std::vector<double> pcs;
  for (const PredictedConjunction& c : conjunctions) {
    if (!c.found || c.tca_s <= time_s) continue;
    double pc = c.pc;
    for (const Encounter& e : encounters_) {
      if (e.conjunction.debris == c.debris && e.risk && e.risk->active())
        pc = std::min(pc, thresholds_[RewardComponent::kPc]);
    }
    pcs.push_back(pc);
  }
  return combine_probabilities(pcs);
}

RewardValues BurnEvaluator::predict(int k, const Vec3& dv) const { return predict_expected(k, dv, nullptr); }

RewardValues BurnEvaluator::predict_expected(int k, const Vec3& dv, double* pc_excess) const {
  RewardValues v = known_;
  v[static_cast<std::size_t>(RewardComponent::kPc)] = predicted_pc(k, dv, pc_excess);
  const double size = dv.norm();
  v[static_cast<std::size_t>(RewardComponent::kFuel)] += size;
  if (size > 0.0) {
    const RewardValues change = element_change(k, dv);
    for (int c = static_cast<int>(RewardComponent::kA); c < kRewardComponentCount; ++c) {
      const auto i = static_cast<std::size_t>(c);
      v[i] = signed_ && !std::isnan((*signed_)[i]) ? std::abs((*signed_)[i] + change[i])
                                                   : v[i] + std::abs(change[i]);
    }
  }
  return v;
}

RewardValues BurnEvaluator::element_change(int k, const Vec3& dv) const {
  const CartesianState& x = state_at_burn(k);
  return element_differences(
      state_to_elements({x.position_m, x.velocity_mps + to_inertial(k, dv)}, mu_m3ps2_),
      burn_elements_[static_cast<std::size_t>(k)]);
}

RewardValues BurnEvaluator::predict_coast() const { return predict(0, Vec3::Zero()); }

double BurnEvaluator::predicted_reward(int k, const Vec3& dv) const {
  return evaluate_reward(predict(k, dv), thresholds_).total;
}

bool PlannerSchedule::judges(const PredictedConjunction& c, double time_s) const {
  return belief && c.found && c.tca_s > time_s && c.tca_s - time_s <= belief_horizon_s;
}

std::vector<double> PlannerSchedule::burn_times(const Observation& obs,
                                                const std::vector<PredictedConjunction>& ahead) const {
  double last_tca = obs.time_s;
  for (const PredictedConjunction& c : ahead) {
    // With belief an encounter whose predicted Pc is diluted below the trigger can still be the risk.
    if ((c.found && c.pc > trigger_pc) || judges(c, obs.time_s)) last_tca = std::max(last_tca, c.tca_s);
  }
  std::vector<double> times{obs.time_s};
  for (int k = 1; k < candidates; ++k) {
    const double t = obs.time_s + k * spacing_s;
    if (t >= last_tca || t >= obs.end_s) break;
    times.push_back(t);
  }
  return times;
}

}  // namespace cambench
