// Space Navigator's reward (design §8), used by the paper: seven non-negative components, each scored
// against its threshold, summed into a total that is 0 at best.
#pragma once

#include <array>
#include <string_view>

#include "cambench/astro/kepler.h"

namespace cambench {

// The components, in the order of every table that lists them.
enum class RewardComponent { kPc, kFuel, kA, kE, kI, kRaan, kArgp };
inline constexpr int kRewardComponentCount = 7;
// "pc", "dv_mps", "da_m", "de", "di_rad", "draan_rad", "dargp_rad" (the episodes.csv columns).
std::string_view component_name(RewardComponent component);

// Values of the components, all non-negative: total collision probability, fuel used (sum |dv|) and
// the absolute element deviations at the episode's end.
using RewardValues = std::array<double, kRewardComponentCount>;

struct RewardThresholds {
  RewardValues values{1e-4, 10.0, 100.0, 0.01, 0.01, 0.01, 0.01};
  double operator[](RewardComponent c) const { return values[static_cast<std::size_t>(c)]; }
};

// Past its threshold a component's reward falls this much faster than within it (per unit of v/t).
inline constexpr double kPastThresholdSlope = 9.0;
// One component: -v/t while v <= t, then -1 - kPastThresholdSlope (v/t - 1): going past a threshold
// costs ten times more.
double component_reward(double value, double threshold);

struct RewardBreakdown {
  RewardValues components{};   // each component's reward (<= 0)
  double total = 0.0;          // their sum
  bool thresholds_met = true;  // every value within its threshold (Space Navigator's "thresholds overcome")
};
RewardBreakdown evaluate_reward(const RewardValues& values, const RewardThresholds& thresholds = {});

// The signed element differences da, de, di, dRAAN, dargp of `maneuvered` from `reference` (angles
// wrapped to [-pi, pi]) at [kA..kArgp]; the other entries 0.
RewardValues element_differences(const KeplerianElements& maneuvered, const KeplerianElements& reference);
// Their magnitudes |da|, |de|, |di|, |dRAAN|, |dargp|, written into values[kA..kArgp].
void set_element_deviations(const KeplerianElements& maneuvered, const KeplerianElements& reference,
                            RewardValues* values);

// The RL reward of one step, R(s_{t+1}) - R(s_t): the return of an episode telescopes to its terminal
// reward (exactly up to the rounding of the differences).
class ShapedReward {
 public:
  explicit ShapedReward(RewardThresholds thresholds = {}) : thresholds_(thresholds) {}
  // The reward for reaching a state whose component values are `values`.
  double step(const RewardValues& values);

 private:
  RewardThresholds thresholds_;
  double previous_ = 0.0;  // R(s_0) = 0: nothing used, nothing deviated, no conjunction passed
};

}  // namespace cambench
