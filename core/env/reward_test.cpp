#include "cambench/env/reward.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cambench {
namespace {

// Check values of docs/reference.md (Space Navigator's reward).
TEST(RewardTest, SpaceNavigatorCheckValues) {
  EXPECT_NEAR(component_reward(0.01519, 1e-4), -1359.1, 1e-9);
  EXPECT_NEAR(component_reward(183.192, 100.0), -8.487, 5e-4);
  EXPECT_NEAR(component_reward(0.013314, 0.01), -3.983, 5e-4);
}

TEST(RewardTest, PiecewiseLinearAndContinuousAtTheThreshold) {
  EXPECT_EQ(component_reward(0.0, 10.0), 0.0);
  EXPECT_EQ(component_reward(5.0, 10.0), -0.5);
  EXPECT_EQ(component_reward(10.0, 10.0), -1.0);
  EXPECT_NEAR(component_reward(10.0 * (1 + 1e-12), 10.0), -1.0, 1e-10);
  EXPECT_EQ(component_reward(20.0, 10.0), -10.0);
}

TEST(RewardTest, TotalAndThresholdsMet) {
  RewardValues v{5e-5, 1.0, 50.0, 0.001, 0.0, 0.0, 0.0};
  RewardBreakdown b = evaluate_reward(v);
  EXPECT_TRUE(b.thresholds_met);
  EXPECT_NEAR(b.total, -0.5 - 0.1 - 0.5 - 0.1, 1e-15);
  v[static_cast<std::size_t>(RewardComponent::kA)] = 100.0001;
  b = evaluate_reward(v);
  EXPECT_FALSE(b.thresholds_met);
  EXPECT_EQ(component_name(RewardComponent::kA), "da_m");
}

// Angles are compared across the wrap: 359.9 deg against 0.1 deg is a 0.2 deg deviation.
TEST(RewardTest, DeviationsWrapAngles) {
  KeplerianElements a{7e6, 0.001, 0.5, 2 * M_PI - 0.001, 0.002, 1.0};
  KeplerianElements b{7e6 + 12.5, 0.0015, 0.5, 0.001, 2 * M_PI - 0.001, 3.0};
  RewardValues v{};
  set_element_deviations(a, b, &v);
  EXPECT_DOUBLE_EQ(v[static_cast<std::size_t>(RewardComponent::kA)], 12.5);
  EXPECT_DOUBLE_EQ(v[static_cast<std::size_t>(RewardComponent::kE)], 0.0005);
  EXPECT_NEAR(v[static_cast<std::size_t>(RewardComponent::kRaan)], 0.002, 1e-12);
  EXPECT_NEAR(v[static_cast<std::size_t>(RewardComponent::kArgp)], 0.003, 1e-12);
  EXPECT_EQ(v[static_cast<std::size_t>(RewardComponent::kPc)], 0.0);
}

TEST(RewardTest, ShapedRewardsSumToTheTerminalReward) {
  ShapedReward shaped;
  RewardValues v{};
  double sum = 0.0;
  for (int k = 1; k <= 50; ++k) {
    v[0] = 1e-6 * k * k;  // Pc grows past its threshold
    v[1] = 0.3 * k;       // fuel past its threshold
    v[2] = 7.0 * std::sin(k);
    v[2] = std::abs(v[2]);
    sum += shaped.step(v);
  }
  EXPECT_NEAR(sum, evaluate_reward(v).total, 1e-9 * std::abs(evaluate_reward(v).total));
}

}  // namespace
}  // namespace cambench
