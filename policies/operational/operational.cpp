// operational: the rule of thumb of conjunction operations, the baseline a planner has to beat. When
// a conjunction ahead has a predicted Pc above `pc` and its TCA is at most `lead_hours` away (24 h:
// the usual decision point), burn once along the one of +-T, +-R, +-N that reaches the predicted miss
// `target_miss_m` with the least delta-v while keeping every orbit deviation and the fuel within the
// reward's thresholds (by the planners' STM prediction); if no axis can, the axis and size with the
// best predicted reward among those tried. Later decisions re-check, up to `max_burns` burns.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "builtin_entries.h"
#include "cambench/policies/burn_evaluator.h"
#include "planning.h"

namespace cambench {

namespace {

class OperationalPolicy final : public Policy {
 public:
  OperationalPolicy(double pc, double lead_s, double target_miss_m, double max_dv, int max_burns,
                    double wait_s, bool truth)
      : pc_(pc),
        lead_s_(lead_s),
        target_miss_m_(target_miss_m),
        max_dv_(max_dv),
        max_burns_(max_burns),
        wait_s_(wait_s),
        truth_(truth) {}
  ObservationNeeds needs() const override { return {true, false, truth_}; }
  void reset(const EpisodeInfo& info) override {
    info_ = info;
    burns_ = 0;
  }
  Action act(const Observation& obs) override {
    Action a;
    a.wait_s = wait_s_;
    if (burns_ >= max_burns_ || obs.fuel_left_mps <= 0.0) return a;
    risky_.clear();
    for (const PredictedConjunction& c : obs.predictions) {
      if (c.found && c.pc > pc_ && c.tca_s > obs.time_s && c.tca_s - obs.time_s <= lead_s_)
        risky_.push_back(c.debris);
    }
    if (risky_.empty()) return a;
    const BurnEvaluator e(info_, obs, {obs.time_s}, obs.predictions);
    const double max_dv = std::min(max_dv_, obs.fuel_left_mps);
    Vec3 best = Vec3::Zero();
    bool best_keeps_thresholds = false;
    double best_reward = -std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        Vec3 direction = Vec3::Zero();
        direction[axis] = sign;  // RTN (the environment's dv frame) or inertial axes
        const Vec3 dv = size_for_target(e, direction, max_dv);
        const RewardValues v = e.predict(0, dv);
        const RewardBreakdown r = evaluate_reward(v, e.thresholds());
        // Reaching the target must not make another encounter risky.
        const bool keeps = reaches_target(e, dv) &&
                           v[static_cast<std::size_t>(RewardComponent::kPc)] <= pc_ &&
                           keeps_orbit_thresholds(v, e.thresholds());
        // The least delta-v among the axes that reach the target within the thresholds; else the best reward.
        if (keeps ? (!best_keeps_thresholds || dv.norm() < best.norm())
                  : (!best_keeps_thresholds && r.total > best_reward)) {
          best = dv;
          best_keeps_thresholds = keeps;
          best_reward = r.total;
        }
      }
    }
    if (best.norm() == 0.0) return a;
    a.dv_mps = best;
    ++burns_;
    return a;
  }

 private:
  static bool keeps_orbit_thresholds(const RewardValues& v, const RewardThresholds& t) {
    for (int c = static_cast<int>(RewardComponent::kFuel); c < kRewardComponentCount; ++c) {
      if (v[static_cast<std::size_t>(c)] > t.values[static_cast<std::size_t>(c)]) return false;
    }
    return true;
  }

  // Whether the burn moves every risky encounter to at least the target miss.
  bool reaches_target(const BurnEvaluator& e, const Vec3& dv) const {
    for (int debris : risky_) {
      if (e.predicted_miss_m(0, dv, debris) < target_miss_m_) return false;
    }
    return true;
  }

  // The least size along `direction` whose predicted miss reaches the target: a geometric scan from
  // 1 mm/s (the miss need not grow monotonically near zero), then bisection on the first bracket.
  // max_dv when none reaches it.
  Vec3 size_for_target(const BurnEvaluator& e, const Vec3& direction, double max_dv) const {
    double low = 0.0;
    for (double size = 1e-3;; size *= 1.5) {
      const double s = std::min(size, max_dv);
      if (reaches_target(e, s * direction)) {
        double high = s;
        for (int k = 0; k < 40 && high - low > 1e-5; ++k) {
          const double mid = 0.5 * (low + high);
          (reaches_target(e, mid * direction) ? high : low) = mid;
        }
        return high * direction;
      }
      if (s >= max_dv) return max_dv * direction;
      low = s;
    }
  }

  double pc_, lead_s_, target_miss_m_, max_dv_;
  int max_burns_;
  double wait_s_;
  bool truth_;
  EpisodeInfo info_;
  int burns_ = 0;
  std::vector<int> risky_;  // debris of the risky encounters at this decision
};

}  // namespace

PolicyInfo operational_policy_info() {
  using T = PolicyParameter::Type;
  return {
      "operational",
      "the operators' rule: a fixed lead time before a risky TCA, one burn sized for a target miss "
      "within the orbit thresholds",
      {{"pc", T::kNumber, "1e-4", "act on a conjunction whose predicted Pc exceeds this"},
       {"lead_hours", T::kNumber, "24", "act once its TCA is at most this far ahead"},
       {"target_miss_m", T::kNumber, "2000", "the predicted miss the burn is sized for [m]"},
       {"max_dv", T::kNumber, "5", "the largest burn considered [m/s]"},
       {"max_burns", T::kInteger, "2", "burns per episode at most"},
       {"wait_days", T::kNumber, "0.02", "time between decisions"},
       {"info", T::kString, "observation", kInfoDoc}},
      [](const PolicyConfig& c) -> std::unique_ptr<Policy> {
        const double pc = c.number("pc"), lead = c.number("lead_hours") * 3600.0,
                     target = c.number("target_miss_m"), max_dv = c.number("max_dv"),
                     wait = c.number("wait_days") * 86400.0;
        const long long max_burns = c.integer("max_burns");
        if (!(pc >= 0.0 && pc <= 1.0))
          throw std::invalid_argument("policy 'operational': pc must be in [0, 1]");
        if (!(lead > 0.0 && lead <= 366.0 * 86400.0))
          throw std::invalid_argument("policy 'operational': lead_hours must be in (0, 8784]");
        if (!(target > 0.0 && target <= 1e8))
          throw std::invalid_argument("policy 'operational': target_miss_m must be in (0, 1e8]");
        if (!(max_dv > 0.0 && max_dv <= 1e4))
          throw std::invalid_argument("policy 'operational': max_dv must be in (0, 10000]");
        if (!(wait >= kMinWaitS))
          throw std::invalid_argument("policy 'operational': wait_days must be at least 1 s (1.2e-5 days)");
        if (max_burns < 0 || max_burns > 1000)
          throw std::invalid_argument("policy 'operational': max_burns must be in 0..1000");
        return std::make_unique<OperationalPolicy>(pc, lead, target, max_dv, static_cast<int>(max_burns),
                                                   wait, parse_info(c));
      }};
}

}  // namespace cambench
