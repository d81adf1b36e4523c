// The receding-horizon loop the planners share, on its own: an optimiser that always proposes the
// same burn, so that what is tested is when the loop plans (its trigger), what it makes of a plan,
// and its restoring burn once the encounters that made it plan have passed.
#include "planning.h"

#include <gtest/gtest.h>

#include "cambench/astro/constants.h"
#include "cambench/astro/kepler.h"
#include "cambench/policies/episode.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

const double kMu = default_constants().mu_m3ps2;
const Vec3 kAvoidance(0.0, 0.1, 0.0);  // 0.1 m/s along-track: about 190 m of semi-major axis
const double kTcaS = 21600.0;          // the planted encounter

// Asked to avoid (before the planted TCA), proposes the better of +-kAvoidance now; asked after it
// (to restore), the opposite of what it proposed last. Counts how often it was asked.
class ProposesOneBurn final : public RecedingHorizonPlanner {
 public:
  explicit ProposesOneBurn(PlannerSchedule schedule) : RecedingHorizonPlanner(schedule, false) {}
  int asked = 0;

 protected:
  Plan optimise(const BurnEvaluator& evaluator, const Observation& observation) override {
    ++asked;
    Plan plan;
    if (observation.time_s < kTcaS) {
      const double plus = score(evaluator, 0, kAvoidance), minus = score(evaluator, 0, -kAvoidance);
      last_ = plus >= minus ? kAvoidance : Vec3(-kAvoidance);
      plan.dv = last_;
    } else {
      plan.dv = -last_;
    }
    plan.predicted_reward = score(evaluator, 0, plan.dv);
    return plan;
  }

 private:
  Vec3 last_ = Vec3::Zero();
};

PlannerSchedule schedule(const std::string& spec) {
  return read_schedule(PolicyConfig(parse_spec(spec), schedule_parameters()));
}

// A two-body scenario of half a day, the debris planted to pass at 6 h with the given miss.
Scenario planted(double miss_m) {
  Scenario s;
  s.id = "planted";
  s.duration_s = 43200.0;
  s.force_model = "two-body";
  s.mu_m3ps2 = kMu;
  const CartesianState p = elements_to_state({7.0e6, 0.001, 0.9, 0.3, 0.2, 0.1}, kMu);
  s.objects.push_back({"PROTECTED", p, 5.0, 10.0, {}, 0.0, {}});
  s.objects.push_back(
      {"DEBRIS", testing::planted_debris(p, kTcaS, 1.7, miss_m, kMu), 0.5, 0.0, {}, 0.0, kTcaS});
  return s;
}

struct Played {
  EpisodeOutcome outcome;
  std::vector<std::pair<double, Vec3>> burns;  // time, dv
};

Played play(ProposesOneBurn& planner, const Scenario& scenario) {
  EnvironmentOptions o = EnvironmentOptions::preset_by_name("paper");
  o.noise = false;  // what is predicted is what happens
  Environment env(o);
  Played played;
  EpisodeHooks hooks;
  hooks.on_decision = [&](const Observation& obs, const Action& a, const Environment&) {
    if (a.dv_mps.norm() > 0.0) played.burns.emplace_back(obs.time_s, a.dv_mps);
  };
  played.outcome = *play_episode(env, planner, scenario, {1, 2}, hooks).outcome;
  return played;
}

TEST(RecedingHorizonPlannerTest, AHarmlessPassIsNeverPlannedFor) {
  ProposesOneBurn planner(schedule("stub()"));
  const Played p = play(planner, planted(30000.0));
  EXPECT_EQ(planner.asked, 0);
  EXPECT_TRUE(p.burns.empty());
  EXPECT_EQ(p.outcome.dv_mps, 0.0);
}

TEST(RecedingHorizonPlannerTest, AThreatIsAvoidedAndTheOrbitRestoredAfterIt) {
  ProposesOneBurn planner(schedule("stub()"));
  const Played p = play(planner, planted(0.0));
  ASSERT_GE(planner.asked, 2) << "the loop asked for an avoidance, then for a restoring burn";
  ASSERT_EQ(p.burns.size(), 2u);
  EXPECT_LT(p.burns[0].first, kTcaS);  // avoided before the TCA
  EXPECT_EQ(p.burns[0].second.cwiseAbs(), kAvoidance);
  EXPECT_GT(p.burns[1].first, kTcaS);  // restored after it
  EXPECT_EQ(p.burns[1].second, Vec3(-p.burns[0].second));
  EXPECT_FALSE(p.outcome.collision);
  EXPECT_LT(p.outcome.values[static_cast<std::size_t>(RewardComponent::kPc)], 1e-4);
  // The restoring burn takes back what the avoidance did to the semi-major axis (exactly, in
  // two-body, up to the burns' different places on the orbit).
  EXPECT_LT(p.outcome.values[static_cast<std::size_t>(RewardComponent::kA)], 10.0);
}

TEST(RecedingHorizonPlannerTest, WithoutRestoreTheAvoidanceStays) {
  ProposesOneBurn planner(schedule("stub(restore=off)"));
  const Played p = play(planner, planted(0.0));
  ASSERT_EQ(p.burns.size(), 1u);
  EXPECT_EQ(p.burns[0].second.cwiseAbs(), kAvoidance);
  EXPECT_GT(p.outcome.values[static_cast<std::size_t>(RewardComponent::kA)], 100.0);
}

TEST(RecedingHorizonPlannerTest, AHigherTriggerIgnoresALesserThreat) {
  // A pass at 100 m: its predicted Pc passes the default trigger of 1e-5, never one of 0.5.
  ProposesOneBurn eager(schedule("stub()"));
  play(eager, planted(100.0));
  ProposesOneBurn reluctant(schedule("stub(trigger=0.5)"));
  const Played p = play(reluctant, planted(100.0));
  EXPECT_GT(eager.asked, 0);
  EXPECT_EQ(reluctant.asked, 0);
  EXPECT_TRUE(p.burns.empty());
}

}  // namespace
}  // namespace cambench
