#include "cambench/scenarios/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "cambench/core/constants.h"
#include "cambench/core/kepler.h"
#include "cambench/core/propagator.h"

namespace cambench {
namespace {

std::vector<std::string> lines(const std::vector<Scenario>& bank) {
  std::vector<std::string> out;
  out.reserve(bank.size());
  for (const Scenario& s : bank) out.push_back(scenario_to_json_line(s));
  return out;
}

TEST(GeneratorTest, SameSeedSameBytesWhateverTheThreadsOrTheCount) {
  const GeneratorOptions o;
  const std::vector<std::string> one = lines(generate_bank(o, 42, 8, 1));
  const std::vector<std::string> two = lines(generate_bank(o, 42, 8, 2));
  EXPECT_EQ(one, two);
  const std::vector<std::string> shorter = lines(generate_bank(o, 42, 3, 2));
  for (std::size_t k = 0; k < shorter.size(); ++k) EXPECT_EQ(shorter[k], one[k]);
  const std::vector<std::string> other = lines(generate_bank(o, 43, 3, 1));
  for (std::size_t k = 0; k < other.size(); ++k) EXPECT_NE(other[k], one[k]);
  // And the lines are valid bank lines that read back to the same bytes.
  for (const std::string& line : one)
    EXPECT_EQ(scenario_to_json_line(scenario_from_json_line(line, "g", 1)), line);
}

// With pos_sigma = 0 every debris is planted on the protected object's position at its collision
// time: screening the generated scenario finds a closest approach within 1 m for each.
TEST(GeneratorTest, PlantedDebrisHitTheProtectedObject) {
  GeneratorOptions o;
  o.n_debris = 4;
  for (std::int64_t index = 0; index < 5; ++index) {
    const Scenario s = generate_scenario(o, 7, index);
    ASSERT_EQ(s.objects.size(), 5u);
    std::vector<CartesianState> states;
    for (const ScenarioObject& obj : s.objects) states.push_back(obj.state);
    ConjunctionScreening screening;
    screening.screening_distance_m = 1.0;
    const std::vector<ClosestApproach> hits =
        find_conjunctions(ForceModel::parse(s.force_model), 0.0, states, s.duration_s, 0, screening);
    for (int k = 1; k <= 4; ++k) {
      // The hit happens at the time the scenario records as the debris' nominal TCA.
      const double tca = *s.objects[static_cast<std::size_t>(k)].nominal_tca_s;
      EXPECT_TRUE(std::any_of(hits.begin(), hits.end(), [&](const ClosestApproach& c) {
        return c.object == k && std::abs(c.tca_s - tca) < 1e-3;
      })) << "scenario " << index << " debris " << k;
    }
  }
}

// The speed ratio and the encounter angle at the planted collisions follow the stated laws:
// ratio ~ N(1, 0.05) (point-mass Earth: no redraws), angle uniform on [i_t, pi - i_t]. Moments
// within 5 standard errors (false-alarm rate ~1e-6 per check), all angles inside the bounds.
TEST(GeneratorTest, SpeedRatioAndEncounterAngleDistributions) {
  GeneratorOptions o;
  o.surface_impacts = 0;
  std::vector<double> ratios, angles;
  for (std::int64_t index = 0; index < 60; ++index) {
    const Scenario s = generate_scenario(o, 11, index);
    std::vector<CartesianState> states;
    for (const ScenarioObject& obj : s.objects) states.push_back(obj.state);
    ConjunctionScreening screening;
    screening.screening_distance_m = 1.0;
    PropagatorOptions po;
    po.detect_surface_impact = false;
    for (const ClosestApproach& c :
         find_conjunctions(ForceModel::parse(s.force_model), 0.0, states, s.duration_s, 0, screening, po)) {
      const Vec3& vp = c.primary.velocity_mps;
      const Vec3& vd = c.secondary.velocity_mps;
      ratios.push_back(vd.norm() / vp.norm());
      angles.push_back(std::acos(std::clamp(vp.dot(vd) / (vp.norm() * vd.norm()), -1.0, 1.0)));
    }
  }
  ASSERT_GE(ratios.size(), 170u);  // 180 planted
  const auto mean = [](const std::vector<double>& x) {
    double m = 0;
    for (double v : x) m += v;
    return m / x.size();
  };
  const double n = static_cast<double>(ratios.size());
  const double ratio_mean = mean(ratios);
  double var = 0;
  for (double r : ratios) var += (r - ratio_mean) * (r - ratio_mean);
  const double ratio_sd = std::sqrt(var / (n - 1));
  EXPECT_NEAR(ratio_mean, 1.0, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(ratio_sd, 0.05, 5 * 0.05 / std::sqrt(2 * (n - 1)));
  const double lo = o.i_t_rad, hi = std::numbers::pi - o.i_t_rad;
  for (double a : angles) {
    EXPECT_GE(a, lo - 1e-6);
    EXPECT_LE(a, hi + 1e-6);
  }
  EXPECT_NEAR(mean(angles), std::numbers::pi / 2, 5 * (hi - lo) / std::sqrt(12 * n));
}

TEST(GeneratorTest, SolidEarthKeepsPerigeesAboveTheFloor) {
  const GeneratorOptions o;  // surface_impacts = 1
  for (std::int64_t index = 0; index < 20; ++index) {
    const Scenario s = generate_scenario(o, 5, index);
    EXPECT_TRUE(s.surface_impacts);
    for (const ScenarioObject& obj : s.objects) {
      const KeplerianElements e = state_to_elements(obj.state, s.mu_m3ps2);
      EXPECT_GT(e.a_m * (1 - e.e), constants_by_name("egm96").radius_m) << s.id << " " << obj.name;
    }
  }
}

TEST(GeneratorTest, RandomisedModeDrawsItsOwnParameters) {
  GeneratorOptions o;
  o.set("randomised", "1");
  std::set<std::size_t> counts;
  for (std::int64_t index = 0; index < 30; ++index) {
    const Scenario s = generate_scenario(o, 3, index);
    counts.insert(s.objects.size() - 1);
    EXPECT_GE(s.duration_s, 0.5 * 86400);
    EXPECT_LE(s.duration_s, 2.0 * 86400);
    const auto& params = s.source.parameters;
    const auto value = [&params](const char* name) {
      return std::find_if(params.begin(), params.end(), [name](const auto& p) { return p.first == name; })
          ->second;
    };
    EXPECT_EQ(value("n_debris"), static_cast<double>(s.objects.size() - 1));
    EXPECT_LE(value("pos_sigma_m"), 3000.0);
    EXPECT_EQ(s.source.generator, kGeneratorName);
    EXPECT_EQ(s.source.index, index);
  }
  EXPECT_GE(counts.size(), 4u);  // debris counts 1..5 all but surely appear in 30 draws
}

TEST(GeneratorTest, ParametersAreCheckedByName) {
  GeneratorOptions o;
  o.set("n_debris", "5");
  o.set("force_model", "two-body");
  EXPECT_EQ(o.n_debris, 5.0);
  try {
    o.set("n_debrs", "5");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("unknown generator parameter 'n_debrs' (valid: n_debris, window_days"),
        std::string::npos)
        << e.what();
  }
  EXPECT_THROW(o.set("window_days", "soon"), std::invalid_argument);
  EXPECT_THROW(o.set("force_model", "j7"), std::invalid_argument);
  std::string why;
  o.n_debris = 2.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("n_debris"), std::string::npos);
  EXPECT_THROW(generate_scenario(o, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace cambench
