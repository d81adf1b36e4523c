// Closest-approach events against a brute-force scan of independent analytic (Kepler) trajectories,
// for both ways the propagator moves two-body objects: CVODE and the closed form (KeplerOrbit).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

constexpr double kDay = 86400.0;
const Constants& egm96() { return constants_by_name("egm96"); }
double mu() { return egm96().mu_m3ps2; }

// The distance at t between two objects carried by Kepler's solution through the elements.
double kepler_distance_m(const CartesianState& a0, const CartesianState& b0, double t) {
  return (kepler_propagate(a0, mu(), t).position_m - kepler_propagate(b0, mu(), t).position_m).norm();
}

// Time of minimum distance by brute force: a 1 s scan around the guess, then a 1 us scan around the best.
double brute_force_tca(const CartesianState& a0, const CartesianState& b0, double guess) {
  const auto distance = [&](double t) { return kepler_distance_m(a0, b0, t); };
  double best = guess;
  for (int k = -200; k <= 200; ++k) {
    if (distance(guess + k) < distance(best)) best = guess + k;
  }
  double fine = best;
  for (double step : {1e-2, 1e-4, 1e-6}) {
    const double centre = fine;
    for (int k = -100; k <= 100; ++k) {
      const double t = centre + k * step;
      if (distance(t) < distance(fine)) fine = t;
    }
  }
  return fine;
}

using Method = PropagatorOptions::Method;

class ClosestApproachTest : public ::testing::TestWithParam<Method> {
 protected:
  PropagatorOptions options() const {
    PropagatorOptions o;
    o.method = GetParam();
    return o;
  }
  bool analytic() const { return GetParam() == Method::kAutomatic; }
  // TCAs: CVODE's root finder to a millisecond, the closed form to the brute force's microsecond.
  double tca_tolerance_s() const { return analytic() ? 2e-6 : 1e-3; }
};

INSTANTIATE_TEST_SUITE_P(BothMethods, ClosestApproachTest,
                         ::testing::Values(Method::kNumerical, Method::kAutomatic), [](const auto& info) {
                           return info.param == Method::kNumerical ? "Cvode" : "ClosedForm";
                         });

TEST_P(ClosestApproachTest, PlantedConjunctionMatchesBruteForce) {
  const CartesianState p0 = elements_to_state({7.0e6, 0.001, 0.9, 0.2, 0.3, 0.4}, mu());
  const double tc = 31415.9;
  const CartesianState d0 = testing::planted_debris(p0, tc, 2.0, 300.0, mu());
  const std::vector<ClosestApproach> found =
      find_conjunctions(ForceModel(egm96()), 0.0, {p0, d0}, kDay, 0, {}, options());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].object, 1);
  const double reference = brute_force_tca(p0, d0, tc);
  EXPECT_NEAR(found[0].tca_s, reference, tca_tolerance_s());
  EXPECT_NEAR(found[0].tca_s, tc, 1e-3);
  EXPECT_NEAR(found[0].miss_m, 300.0, 1.0);
  // The miss to the millimetre (CVODE) or to round-off (the closed form).
  EXPECT_NEAR(found[0].miss_m, kepler_distance_m(p0, d0, reference), analytic() ? 1e-5 : 1e-3);
  EXPECT_GT(found[0].relative_speed_mps, 1e4);
}

TEST_P(ClosestApproachTest, SeveralDebrisAreFoundInTimeOrder) {
  const CartesianState p0 = elements_to_state({7.4e6, 0.002, 1.4, 2.0, 0.1, 5.0}, mu());
  const std::vector<double> times = {70000.0, 12000.0, 45000.0};
  std::vector<CartesianState> states = {p0};
  for (std::size_t k = 0; k < times.size(); ++k)
    states.push_back(testing::planted_debris(p0, times[k], 0.8 + k, 50.0 * (k + 1), mu()));
  const std::vector<ClosestApproach> found =
      find_conjunctions(ForceModel(egm96()), 0.0, states, kDay, 0, {}, options());
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].object, 2);
  EXPECT_EQ(found[1].object, 3);
  EXPECT_EQ(found[2].object, 1);
  for (const ClosestApproach& ca : found) {
    const double tc = times[static_cast<std::size_t>(ca.object - 1)];
    const CartesianState& d0 = states[static_cast<std::size_t>(ca.object)];
    const double reference = brute_force_tca(p0, d0, tc);
    EXPECT_NEAR(ca.tca_s, reference, tca_tolerance_s());
    EXPECT_NEAR(ca.miss_m, 50.0 * ca.object, 1.0);
    EXPECT_NEAR(ca.miss_m, kepler_distance_m(p0, d0, reference), analytic() ? 1e-5 : 1e-3);
  }
}

// A minimum exactly at the window's end, and one just past it, are kept (screened to t_end + margin).
TEST_P(ClosestApproachTest, WindowEdgeIsNotLost) {
  const CartesianState p0 = elements_to_state({6.9e6, 0.0, 0.5, 0.0, 0.0, 0.0}, mu());
  for (double tc : {kDay, kDay + 300.0}) {
    const CartesianState d0 = testing::planted_debris(p0, tc, 1.5, 100.0, mu());
    const std::vector<ClosestApproach> found =
        find_conjunctions(ForceModel(egm96()), 0.0, {p0, d0}, kDay, 0, {}, options());
    ASSERT_EQ(found.size(), 1u) << "tc = " << tc;
    EXPECT_NEAR(found[0].tca_s, tc, 1e-3);
  }
}

// A minimum exactly at a stop point (a decision epoch) is reported once, not twice or never.
TEST_P(ClosestApproachTest, MinimumAtAStopPointIsReportedOnce) {
  const CartesianState p0 = elements_to_state({7.1e6, 0.001, 0.3, 0.0, 1.0, 0.0}, mu());
  const double tc = 20000.0;
  const CartesianState d0 = testing::planted_debris(p0, tc, 2.5, 10.0, mu());
  Propagator prop(ForceModel(egm96()), 0.0, {p0, d0}, options());
  EXPECT_EQ(prop.analytic(), analytic());
  prop.watch_closest_approaches(0);
  std::vector<ClosestApproach> all;
  for (int k = 1; k <= 40; ++k) {
    for (const ClosestApproach& ca : prop.propagate_to(1000.0 * k)) {
      if (ca.miss_m < 2000.0) all.push_back(ca);
    }
  }
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(all[0].tca_s, tc, 1e-3);
}

// Root functions survive the re-initialisation at a burn: the maneuvered encounter is still found,
// and its miss distance changes as the burn predicts.
TEST_P(ClosestApproachTest, EventsAfterABurn) {
  const CartesianState p0 = elements_to_state({7.0e6, 0.001, 0.9, 0.2, 0.3, 0.4}, mu());
  const double tc = 40000.0;
  const CartesianState d0 = testing::planted_debris(p0, tc, 2.0, 0.0, mu());
  Propagator prop(ForceModel(egm96()), 0.0, {p0, d0}, options());
  EXPECT_EQ(prop.analytic(), analytic());
  prop.watch_closest_approaches(0);
  prop.propagate_to(30000.0);
  const Vec3 dv = 0.1 * prop.state(0).velocity_mps.normalized();
  prop.apply_burn(0, dv);
  std::vector<ClosestApproach> events = prop.propagate_to(kDay);
  const auto hit =
      std::find_if(events.begin(), events.end(), [](const ClosestApproach& c) { return c.miss_m < 5000.0; });
  ASSERT_NE(hit, events.end());
  CartesianState p_burn = kepler_propagate(p0, mu(), 30000.0);
  p_burn.velocity_mps += dv;
  const CartesianState p_maneuvered0 = kepler_propagate(p_burn, mu(), -30000.0);
  const double reference = brute_force_tca(p_maneuvered0, d0, tc);
  EXPECT_NEAR(hit->tca_s, reference, tca_tolerance_s());
  const double expected_miss = kepler_distance_m(p_maneuvered0, d0, reference);
  EXPECT_NEAR(hit->miss_m, expected_miss, analytic() ? 1e-5 : 0.5);
  EXPECT_GT(hit->miss_m, 100.0);  // 0.1 m/s along-track 10,000 s earlier moves the protected object away
}

}  // namespace
}  // namespace cambench
