#include "cambench/scenarios/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "cambench/astro/constants.h"
#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"

namespace cambench {
namespace {

std::vector<std::string> lines(const std::vector<Scenario>& bank) {
  std::vector<std::string> out;
  out.reserve(bank.size());
  for (const Scenario& s : bank) out.push_back(scenario_to_json_line(s));
  return out;
}

// Scenarios are integrated in batches of 256 consecutive indices: 300 scenarios are two batches, so
// the two threads each make one.
TEST(GeneratorTest, SameSeedSameBytesWhateverTheThreadsOrTheCount) {
  const GeneratorOptions o;
  const std::vector<std::string> one = lines(generate_bank(o, 42, 300, 1));
  const std::vector<std::string> two = lines(generate_bank(o, 42, 300, 2));
  EXPECT_EQ(one, two);
  const std::vector<std::string> shorter = lines(generate_bank(o, 42, 3, 2));
  for (std::size_t k = 0; k < shorter.size(); ++k) EXPECT_EQ(shorter[k], one[k]);
  // A scenario alone is the bank's, in either batch.
  for (std::int64_t index : {5, 290}) {
    EXPECT_EQ(scenario_to_json_line(generate_scenario(o, 42, index)), one[static_cast<std::size_t>(index)]);
  }
  const std::vector<std::string> other = lines(generate_bank(o, 43, 3, 1));
  for (std::size_t k = 0; k < other.size(); ++k) EXPECT_NE(other[k], one[k]);
  // And the lines are valid bank lines that read back to the same bytes.
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(scenario_to_json_line(scenario_from_json_line(one[k], "g", 1)), one[k]);
  }
}

// With pos_sigma = 0 every debris is planted on the protected object's position at its collision
// time: screening the generated scenario finds a closest approach within 1 m for each.
TEST(GeneratorTest, PlantedDebrisHitTheProtectedObject) {
  GeneratorOptions o;
  o.n_debris = 4;
  const std::vector<Scenario> bank = generate_bank(o, 7, 5);
  for (std::size_t index = 0; index < bank.size(); ++index) {
    const Scenario& s = bank[index];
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
      EXPECT_TRUE(std::any_of(
          hits.begin(), hits.end(),
          [&](const ClosestApproach& c) { return c.object == k && std::abs(c.tca_s - tca) < 1e-3; }))
          << "scenario " << index << " debris " << k;
    }
  }
}

// Under two-body dynamics Kepler's solution is exact: carried analytically from the epoch, every
// planted debris of a whole batch (256 scenarios, shared integrations) meets the protected object at
// its collision time within 5 cm (measured: median 0.6 mm, largest 1.5 cm).
TEST(GeneratorTest, PlantedHitsAgreeWithKeplerUnderTwoBody) {
  GeneratorOptions o;
  o.set("force_model", "two-body");
  double worst_m = 0.0;
  for (const Scenario& s : generate_bank(o, 3, 256)) {
    for (std::size_t k = 1; k < s.objects.size(); ++k) {
      const double tc_s = *s.objects[k].nominal_tca_s;
      const Vec3 protected_m = kepler_propagate(s.objects.front().state, s.mu_m3ps2, tc_s).position_m;
      const Vec3 debris_m = kepler_propagate(s.objects[k].state, s.mu_m3ps2, tc_s).position_m;
      worst_m = std::max(worst_m, (debris_m - protected_m).norm());
    }
  }
  EXPECT_LT(worst_m, 0.05);
}

// The speed ratio and the encounter angle at the planted collisions follow the stated laws:
// ratio ~ N(1, 0.05) (point-mass Earth: no redraws), angle uniform on [i_t, pi - i_t]. Moments
// within 5 standard errors (false-alarm rate ~1e-6 per check), all angles inside the bounds.
TEST(GeneratorTest, SpeedRatioAndEncounterAngleDistributions) {
  GeneratorOptions o;
  o.surface_impacts = 0;
  std::vector<double> ratios, angles;
  for (const Scenario& s : generate_bank(o, 11, 60)) {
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
  for (const Scenario& s : generate_bank(o, 5, 20)) {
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
  const std::vector<Scenario> bank = generate_bank(o, 3, 30);
  for (std::int64_t index = 0; index < 30; ++index) {
    const Scenario& s = bank[static_cast<std::size_t>(index)];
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

// Objects share integrations; one that fails there is carried alone, and the error names it. With
// drag at 70 km every protected object falls within the day; the bank of two reports its first.
TEST(GeneratorTest, AFailedPropagationNamesTheScenarioAndObject) {
  GeneratorOptions o;
  o.set("force_model", "j2+drag");
  o.a_min_m = o.a_max_m = 6.4485e6;
  o.e_max = 0.0;
  try {
    (void)generate_bank(o, 1, 2);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "generator: scenario 0 PROTECTED: object 0 fell below the Earth's surface"),
              std::string::npos)
        << e.what();
  }
}

// A scenario that cannot be made fails the banks that include it and no other. With a fixed speed
// ratio the redraws cannot help, so the debris of a protected orbit below the floor cannot be planted.
TEST(GeneratorTest, AScenarioThatCannotBeMadeFailsOnlyTheBanksWithIt) {
  GeneratorOptions o;
  o.vel_ratio_sigma = 0.0;
  o.perigee_floor_m = 7.5e6;  // about half of the protected orbits (a ~ U(7000, 8000) km) lie below
  long long failing = -1;
  try {
    (void)generate_bank(o, 2, 40);
  } catch (const std::runtime_error& e) {
    ASSERT_EQ(std::sscanf(e.what(), "generator: scenario %lld DEBRIS", &failing), 1) << e.what();
    EXPECT_NE(std::string(e.what()).find("no orbit above the perigee floor in 1000 draws"), std::string::npos)
        << e.what();
  }
  ASSERT_GT(failing, 0);
  const std::vector<Scenario> before = generate_bank(o, 2, failing);
  ASSERT_EQ(before.size(), static_cast<std::size_t>(failing));
  EXPECT_THROW((void)generate_scenario(o, 2, failing), std::runtime_error);
  for (const Scenario& s : before) {
    const KeplerianElements e = state_to_elements(s.objects.front().state, s.mu_m3ps2);
    EXPECT_GT(e.a_m * (1 - e.e), 7.4e6) << s.id;  // their debris cleared the floor at the same radius
  }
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
