#include "cambench/env/reward.h"

#include <cmath>

namespace cambench {

std::string_view component_name(RewardComponent component) {
  switch (component) {
    case RewardComponent::kPc:
      return "pc";
    case RewardComponent::kFuel:
      return "dv_mps";
    case RewardComponent::kA:
      return "da_m";
    case RewardComponent::kE:
      return "de";
    case RewardComponent::kI:
      return "di_rad";
    case RewardComponent::kRaan:
      return "draan_rad";
    case RewardComponent::kArgp:
      return "dargp_rad";
  }
  return "?";
}

double component_reward(double value, double threshold) {
  const double ratio = value / threshold;
  if (ratio <= 1.0) return 0.0 - ratio;  // 0 - 0 is +0: an unused component prints as 0, not -0
  return -1.0 - kPastThresholdSlope * (ratio - 1.0);
}

RewardBreakdown evaluate_reward(const RewardValues& values, const RewardThresholds& thresholds) {
  RewardBreakdown b;
  for (std::size_t k = 0; k < values.size(); ++k) {
    b.components[k] = component_reward(values[k], thresholds.values[k]);
    b.total += b.components[k];
    if (!(values[k] <= thresholds.values[k])) b.thresholds_met = false;
  }
  return b;
}

RewardValues element_differences(const KeplerianElements& maneuvered, const KeplerianElements& reference) {
  RewardValues d{};
  d[static_cast<std::size_t>(RewardComponent::kA)] = maneuvered.a_m - reference.a_m;
  d[static_cast<std::size_t>(RewardComponent::kE)] = maneuvered.e - reference.e;
  d[static_cast<std::size_t>(RewardComponent::kI)] = wrap_pi(maneuvered.i_rad - reference.i_rad);
  d[static_cast<std::size_t>(RewardComponent::kRaan)] = wrap_pi(maneuvered.raan_rad - reference.raan_rad);
  d[static_cast<std::size_t>(RewardComponent::kArgp)] = wrap_pi(maneuvered.argp_rad - reference.argp_rad);
  return d;
}

void set_element_deviations(const KeplerianElements& maneuvered, const KeplerianElements& reference,
                            RewardValues* values) {
  const RewardValues d = element_differences(maneuvered, reference);
  for (int c = static_cast<int>(RewardComponent::kA); c < kRewardComponentCount; ++c) {
    (*values)[static_cast<std::size_t>(c)] = std::abs(d[static_cast<std::size_t>(c)]);
  }
}

double ShapedReward::step(const RewardValues& values) {
  const double total = evaluate_reward(values, thresholds_).total;
  const double r = total - previous_;
  previous_ = total;
  return r;
}

}  // namespace cambench
