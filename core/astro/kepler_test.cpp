#include "cambench/astro/kepler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMuSpaceNavigator = 3.986008e14;

// docs/reference.md, "Propagation and elements (Space Navigator tests)".
TEST(KeplerTest, SpaceNavigatorElementsToState) {
  const KeplerianElements el{7.8e6, 0.001, kPi / 180.0, 0.0, 0.0, 0.0};
  const CartesianState s = elements_to_state(el, kMuSpaceNavigator);
  EXPECT_NEAR(s.position_m.x(), 7792200.0, 1e-6);
  EXPECT_NEAR(s.position_m.y(), 0.0, 1e-6);
  EXPECT_NEAR(s.position_m.z(), 0.0, 1e-6);
  EXPECT_NEAR(s.velocity_mps.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.velocity_mps.y(), 7154.675252184611, 1e-9);
  EXPECT_NEAR(s.velocity_mps.z(), 124.88532106719391, 1e-9);
}

TEST(KeplerTest, SpaceNavigatorBurnElements) {
  CartesianState s = elements_to_state({7.8e6, 0.001, kPi / 180.0, 0.0, 0.0, 0.0}, kMuSpaceNavigator);
  const Vec3 dv(1.0, 1.0, 1.0);
  s.velocity_mps += dv;
  const KeplerianElements el = state_to_elements(s, kMuSpaceNavigator);
  EXPECT_NEAR(el.a_m, 7802223.307087888, 1e-6);
  EXPECT_NEAR(el.e, 0.0012922495763325007, 1e-15);
  EXPECT_NEAR(el.i_rad, 0.017590560250921223, 1e-14);
  EXPECT_NEAR(el.raan_rad, 0.0, 1e-14);
  EXPECT_NEAR(el.argp_rad, 6.174706362516025, 1e-11);
  EXPECT_NEAR(el.mean_anomaly_rad, 0.10819939983993268, 1e-11);
  EXPECT_NEAR(dv.norm(), std::sqrt(3.0), 1e-15);
}

TEST(KeplerTest, KeplerEquationResidualIsTiny) {
  for (double e : {0.0, 1e-9, 0.01, 0.3, 0.7, 0.95, 0.999, 0.999999}) {
    for (int k = -400; k <= 400; ++k) {
      const double m = 0.0157 * k;
      const double E = eccentric_from_mean(m, e);
      ASSERT_TRUE(std::isfinite(E));
      EXPECT_NEAR(E - e * std::sin(E), m, 4e-15 * std::max(1.0, std::abs(m))) << "e=" << e << " M=" << m;
    }
  }
}

TEST(KeplerTest, AnomalyConversionsAreInverse) {
  for (double e : {0.0, 0.001, 0.2, 0.9}) {
    for (int k = -62; k < 62; ++k) {
      const double nu = 0.05 * k;
      EXPECT_NEAR(true_from_mean(mean_from_true(nu, e), e), nu, 1e-12) << "e=" << e;
      EXPECT_NEAR(true_from_eccentric(eccentric_from_true(nu, e), e), nu, 1e-13);
    }
  }
  // Anomalies keep their revolution: 7 turns in, 7 turns out.
  EXPECT_NEAR(true_from_mean(7.0 * 2.0 * kPi + 0.3, 0.1), 7.0 * 2.0 * kPi + true_from_mean(0.3, 0.1), 1e-12);
}

TEST(KeplerTest, WrapAngles) {
  EXPECT_DOUBLE_EQ(wrap_two_pi(-1e-18), 0.0);
  EXPECT_NEAR(wrap_two_pi(-0.5), 2.0 * kPi - 0.5, 1e-15);
  EXPECT_NEAR(wrap_two_pi(7.0), 7.0 - 2.0 * kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(3.5), 3.5 - 2.0 * kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(-3.0), -3.0, 1e-15);
}

// Round trips over thousands of orbits, deliberately including e = 0, i = 0 and i = pi.
TEST(KeplerTest, RoundTripsIncludingDegenerateOrbits) {
  testing::TestRandom rng(20231002);
  const double mu = 3.986004418e14;
  double worst_position_m = 0.0, worst_velocity_mps = 0.0;
  for (int trial = 0; trial < 6000; ++trial) {
    KeplerianElements el = testing::random_leo(rng, 0.9);
    el.a_m = rng.uniform(6.6e6, 4.5e7);
    switch (trial % 6) {
      case 0:
        el.e = 0.0;
        break;
      case 1:
        el.i_rad = 0.0;
        break;
      case 2:
        el.i_rad = kPi;
        break;
      case 3:
        el.e = 0.0;
        el.i_rad = (trial % 12 == 3) ? 0.0 : kPi;
        break;
      case 4:
        el.e = 1e-13;
        el.i_rad = 1e-13;
        break;
      default:
        break;
    }
    const CartesianState s = elements_to_state(el, mu);
    const KeplerianElements back = state_to_elements(s, mu);
    for (double value : {back.a_m, back.e, back.i_rad, back.raan_rad, back.argp_rad, back.mean_anomaly_rad}) {
      ASSERT_TRUE(std::isfinite(value)) << "trial " << trial;
    }
    for (double angle : {back.raan_rad, back.argp_rad, back.mean_anomaly_rad}) {
      ASSERT_GE(angle, 0.0);
      ASSERT_LT(angle, 2.0 * kPi);
    }
    const CartesianState again = elements_to_state(back, mu);
    worst_position_m = std::max(worst_position_m, (again.position_m - s.position_m).norm());
    worst_velocity_mps = std::max(worst_velocity_mps, (again.velocity_mps - s.velocity_mps).norm());
    EXPECT_NEAR(back.a_m, el.a_m, 1e-9 * el.a_m);
    EXPECT_NEAR(back.e, el.e, 1e-11);
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-11);
  }
  EXPECT_LT(worst_position_m, 1e-6);
  EXPECT_LT(worst_velocity_mps, 1e-9);
}

TEST(KeplerTest, DegenerateAnglesFollowTheConvention) {
  const double mu = 3.986004418e14;
  const KeplerianElements circular_equatorial{7.0e6, 0.0, 0.0, 1.0, 2.0, 0.5};
  const KeplerianElements back = state_to_elements(elements_to_state(circular_equatorial, mu), mu);
  EXPECT_EQ(back.raan_rad, 0.0);
  EXPECT_EQ(back.argp_rad, 0.0);
  EXPECT_LT(back.e, 1e-14);
  // True longitude RAAN + argp + M is what is defined: 3.5 rad.
  EXPECT_NEAR(wrap_two_pi(back.raan_rad + back.argp_rad + back.mean_anomaly_rad), 3.5, 1e-12);
  // Retrograde equatorial: the in-plane angle runs the other way round the z axis.
  const KeplerianElements retro{7.0e6, 0.0, kPi, 0.0, 0.0, 0.5};
  const CartesianState s = elements_to_state(retro, mu);
  EXPECT_NEAR(std::atan2(s.position_m.y(), s.position_m.x()), -0.5, 1e-12);
  const KeplerianElements back_retro = state_to_elements(s, mu);
  EXPECT_NEAR(back_retro.i_rad, kPi, 1e-15);
  EXPECT_NEAR(wrap_two_pi(back_retro.argp_rad + back_retro.mean_anomaly_rad), 0.5, 1e-12);
}

TEST(KeplerTest, RandomStatesRoundTrip) {
  testing::TestRandom rng(7);
  const double mu = 3.986004418e14;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 r(rng.uniform(-8e6, 8e6), rng.uniform(-8e6, 8e6), rng.uniform(-8e6, 8e6));
    if (r.norm() < 6.6e6) continue;
    const double v_circ = std::sqrt(mu / r.norm());
    const Vec3 v(rng.uniform(-v_circ, v_circ), rng.uniform(-v_circ, v_circ), rng.uniform(-v_circ, v_circ));
    const CartesianState s{r, v};
    if (0.5 * v.squaredNorm() - mu / r.norm() >= 0.0 || r.cross(v).norm() < 1e3) continue;
    // The elements' domain of design §6 (as the element round trip above): e < 0.9. Above it the mean
    // anomaly itself is ill-conditioned near perigee (dE/dM = 1 / (1 - e cos E)).
    if (state_to_elements(s, mu).e > 0.9) continue;
    const CartesianState again = elements_to_state(state_to_elements(s, mu), mu);
    EXPECT_LT((again.position_m - r).norm(), 1e-6);
    EXPECT_LT((again.velocity_mps - v).norm(), 1e-9);
  }
}

TEST(KeplerTest, RejectsWhatIsNotAnOrbit) {
  const double mu = 3.986004418e14;
  const Vec3 r(7e6, 0, 0);
  const double v_escape = std::sqrt(2.0 * mu / 7e6);
  EXPECT_THROW(state_to_elements({r, Vec3(0, 1.01 * v_escape, 0)}, mu), std::invalid_argument);
  EXPECT_THROW(state_to_elements({r, Vec3(100.0, 0, 0)}, mu), std::invalid_argument);  // rectilinear
  EXPECT_THROW(state_to_elements({r, Vec3(0, NAN, 0)}, mu), std::invalid_argument);
  EXPECT_THROW(elements_to_state({7e6, 1.0, 0, 0, 0, 0}, mu), std::invalid_argument);
  EXPECT_THROW(elements_to_state({-7e6, 0.1, 0, 0, 0, 0}, mu), std::invalid_argument);
  EXPECT_TRUE(orbit_problem({7e6, 0.01, 0, 0, 0, 0}, 6378136.3) == std::nullopt);
  const auto low = orbit_problem({6.5e6, 0.05, 0, 0, 0, 0}, 6378136.3);
  ASSERT_TRUE(low.has_value());
  EXPECT_NE(low->find("below the Earth's surface"), std::string::npos);
  EXPECT_TRUE(orbit_problem({7e6, 1.2, 0, 0, 0, 0}, 6378136.3).has_value());
}

TEST(KeplerTest, KeplerPropagationIsPeriodic) {
  const double mu = 3.986004418e14;
  const KeplerianElements el{7.2e6, 0.05, 0.9, 1.0, 2.0, 3.0};
  const double period = 2.0 * kPi * std::sqrt(std::pow(el.a_m, 3) / mu);
  const CartesianState s = elements_to_state(el, mu);
  const CartesianState after = kepler_propagate(s, mu, 5.0 * period);
  EXPECT_LT((after.position_m - s.position_m).norm(), 1e-6);
}

// The closed form (f and g from one state) against the route through the elements, on orbits where
// the elements are singular (e = 0, i = 0) too, over many revolutions and backwards: micrometres
// (1e-12 of the orbit's size) apart, round-off of the two routes.
TEST(KeplerTest, KeplerOrbitAgreesWithTheElementsRoute) {
  const double mu = 3.986004418e14;
  const std::vector<KeplerianElements> orbits = {{7.0e6, 0.0, 0.9, 0.2, 0.0, 0.4},
                                                 {7.2e6, 0.001, 0.0, 0.0, 1.0, 2.0},
                                                 {6.9e6, 0.0, 0.0, 0.0, 0.0, 5.0},
                                                 {2.6e7, 0.7, 1.1, 4.0, 3.0, 0.1},
                                                 {4.2e7, 0.95, 0.3, 1.0, 2.0, 3.1}};
  for (const KeplerianElements& el : orbits) {
    const CartesianState s0 = elements_to_state(el, mu);
    const KeplerOrbit orbit(s0, mu);
    EXPECT_NEAR(orbit.semi_major_axis_m() / el.a_m, 1.0, 1e-14);
    EXPECT_NEAR(orbit.eccentricity(), el.e, 1e-12);
    for (double dt : {0.0, 1.0, 1234.5, -5000.0, 86400.0, 10 * 86400.0, -3 * 86400.0}) {
      const CartesianState expected = elements_to_state(kepler_advance(el, mu, dt), mu);
      const CartesianState got = orbit.state_after(dt);
      const double scale = el.a_m * (1.0 + el.e);
      EXPECT_LT((got.position_m - expected.position_m).norm(), 1e-12 * scale) << el.a_m << " dt " << dt;
      EXPECT_LT((got.velocity_mps - expected.velocity_mps).norm(), 1e-12 * expected.velocity_mps.norm());
    }
    // Exactly periodic and reversible.
    EXPECT_LT((orbit.state_after(7.0 * orbit.period_s()).position_m - s0.position_m).norm(), 1e-6);
    const KeplerOrbit later(orbit.state_after(5000.0), mu);
    EXPECT_LT((later.state_after(-5000.0).position_m - s0.position_m).norm(), 1e-6);
  }
  EXPECT_THROW(KeplerOrbit({Vec3(7e6, 0, 0), Vec3(0, 11e3, 0)}, mu), std::invalid_argument);  // escaping
  EXPECT_THROW(KeplerOrbit({Vec3(7e6, 0, 0), Vec3(0, std::nan(""), 0)}, mu), std::invalid_argument);
  EXPECT_THROW(KeplerOrbit({Vec3(7e6, 0, 0), Vec3(0, 7.5e3, 0)}, mu).state_after(INFINITY),
               std::invalid_argument);
}

}  // namespace
}  // namespace cambench
