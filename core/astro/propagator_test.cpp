#include "cambench/astro/propagator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cambench/astro/kepler.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

constexpr double kDay = 86400.0;
constexpr double kPi = std::numbers::pi;

const Constants& egm96() { return constants_by_name("egm96"); }
double mu() { return egm96().mu_m3ps2; }

using Method = PropagatorOptions::Method;
// Point-mass dynamics move in closed form by default: tests of CVODE itself ask for it.
PropagatorOptions numerical(PropagatorOptions o = {}) {
  o.method = Method::kNumerical;
  return o;
}
PropagatorOptions with_method(Method method) {
  PropagatorOptions o;
  o.method = method;
  return o;
}
constexpr Method kBothMethods[] = {Method::kNumerical, Method::kAutomatic};
const char* name_of(Method m) { return m == Method::kNumerical ? "CVODE" : "closed form"; }

TEST(PropagatorOptionsTest, ValidatesEveryField) {
  std::string why;
  EXPECT_TRUE(PropagatorOptions{}.IsValid(&why));
  PropagatorOptions o;
  o.rtol = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rtol"), std::string::npos);
  o = {};
  o.atol_position_m = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.max_order = 13;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(Propagator(ForceModel(egm96()), 0.0, {{Vec3(7e6, 0, 0), Vec3(0, 7.5e3, 0)}}, o),
               std::invalid_argument);
  EXPECT_THROW(Propagator(ForceModel(egm96()), 0.0, {}), std::invalid_argument);
}

// A failed integration says where it failed, not where the call began (it once said "at t = 0 s"
// of a failure at 5.3e7 s).
TEST(PropagatorTest, AFailureNamesTheEpochItFailedAt) {
  PropagatorOptions o = numerical();
  o.max_steps_per_call = 50;  // CV_TOO_MUCH_WORK after 50 steps of a day-long call
  Propagator p(ForceModel(egm96()), 1000.0, {{Vec3(7e6, 0, 0), Vec3(0, 7.5e3, 0)}}, o);
  try {
    p.propagate_to(1000.0 + kDay);
    FAIL();
  } catch (const PropagationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("CV_TOO_MUCH_WORK"), std::string::npos) << what;
    EXPECT_EQ(what.find("at t = 1000 s"), std::string::npos) << what;
    EXPECT_NE(what.find("(integrating from t = 1000 s)"), std::string::npos) << what;
  }
}

// Two-body, 1 day from LEO states vs the solution through the elements: CVODE at the default
// tolerance within 1 m, the closed form to round-off.
TEST(PropagatorTest, TwoBodyMatchesKeplerOverOneDay) {
  for (Method method : kBothMethods) {
    const bool closed_form = method == Method::kAutomatic;
    testing::TestRandom rng(42);
    for (int trial = 0; trial < 8; ++trial) {
      const KeplerianElements el = testing::random_leo(rng, trial % 2 ? 0.1 : 0.002);
      const CartesianState s0 = elements_to_state(el, mu());
      Propagator p(ForceModel(egm96()), 0.0, {s0}, with_method(method));
      EXPECT_EQ(p.analytic(), closed_form);
      p.propagate_to(kDay);
      const CartesianState expected = elements_to_state(kepler_advance(el, mu(), kDay), mu());
      EXPECT_LT((p.state(0).position_m - expected.position_m).norm(), closed_form ? 1e-5 : 1.0)
          << name_of(method) << " trial " << trial;
      EXPECT_LT((p.state(0).velocity_mps - expected.velocity_mps).norm(), closed_form ? 1e-8 : 1e-3);
    }
  }
}

// The closed form and CVODE (tight) find the same minima of distance, in the same order, for near-
// circular LEO pairs and an eccentric orbit (e = 0.7, sampled densely only near its perigee), over
// two days: two independent root searches on two independent motions.
TEST(PropagatorTest, ClosedFormFindsTheMinimaCvodeFinds) {
  testing::TestRandom rng(5);
  std::vector<CartesianState> states;
  for (int k = 0; k < 4; ++k) states.push_back(elements_to_state(testing::random_leo(rng, 0.01), mu()));
  states.push_back(elements_to_state({2.4e7, 0.7, 0.5, 1.0, 2.0, 3.0}, mu()));  // perigee 7,200 km
  PropagatorOptions tight = numerical(PropagatorOptions::for_rtol(1e-13));
  Propagator cvode(ForceModel(egm96()), 0.0, states, tight);
  Propagator closed(ForceModel(egm96()), 0.0, states);
  ASSERT_TRUE(closed.analytic());
  cvode.watch_closest_approaches(0);
  closed.watch_closest_approaches(0);
  const std::vector<ClosestApproach> a = cvode.propagate_to(2 * kDay);
  const std::vector<ClosestApproach> b = closed.propagate_to(2 * kDay);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 100u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].object, b[k].object) << k;
    EXPECT_NEAR(a[k].tca_s, b[k].tca_s, 1e-3) << k;
    EXPECT_NEAR(a[k].miss_m, b[k].miss_m, 0.05) << k;
  }
}

// Objects moved by an ephemeris (Kepler's closed form here, SGP4 in imported scenarios) meet the
// integrated primary at the minima CVODE finds when it integrates them itself.
TEST(PropagatorTest, EphemerisObjectsHaveTheMinimaOfIntegratedOnes) {
  testing::TestRandom rng(11);
  const CartesianState p0 = elements_to_state(testing::random_leo(rng, 0.01), mu());
  std::vector<CartesianState> debris;
  for (int k = 0; k < 3; ++k)
    debris.push_back(testing::planted_debris(p0, 20000.0 * (k + 1), 0.5 + k, 300.0 * (k + 1), mu()));
  const PropagatorOptions tight = numerical(PropagatorOptions::for_rtol(1e-13));
  std::vector<CartesianState> all = {p0};
  all.insert(all.end(), debris.begin(), debris.end());
  Propagator integrated(ForceModel(egm96()), 0.0, all, tight);
  Propagator mixed(ForceModel(egm96()), 0.0, {p0}, tight);
  for (const CartesianState& d : debris) {
    mixed.add_ephemeris_object([d](double t) { return kepler_propagate(d, mu(), t); });
  }
  EXPECT_EQ(mixed.object_count(), 4);
  integrated.watch_closest_approaches(0);
  mixed.watch_closest_approaches(0);
  const std::vector<ClosestApproach> a = integrated.propagate_to(kDay);
  const std::vector<ClosestApproach> b = mixed.propagate_to(kDay);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 30u);
  int planted = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].object, b[k].object) << k;
    EXPECT_NEAR(a[k].tca_s, b[k].tca_s, 1e-4) << k;
    // The ephemeris is exact; CVODE carries the debris of `integrated` in a shared state vector, whose
    // error over a day at rtol 1e-13 is a few millimetres (3.5 mm seen in the sanitizer build).
    EXPECT_NEAR(a[k].miss_m, b[k].miss_m, 0.01) << k;
    planted += a[k].miss_m < 1000.0 ? 1 : 0;
  }
  EXPECT_EQ(planted, 3);
  // The ephemeris' states are the propagator's states at every epoch it reaches.
  EXPECT_LT((mixed.state(2).position_m - kepler_propagate(debris[1], mu(), kDay).position_m).norm(), 1e-9);
  EXPECT_THROW(mixed.apply_burn(1, Vec3(0.1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(mixed.watch_closest_approaches(3), std::out_of_range);
  // Closed-form motion takes none.
  Propagator closed(ForceModel(egm96()), 0.0, {p0});
  EXPECT_THROW(closed.add_ephemeris_object([](double) { return CartesianState{}; }), std::logic_error);
}

TEST(PropagatorTest, AnEphemerisWithoutAStateFailsThePropagationWithItsReason) {
  const CartesianState p0 = elements_to_state({7.0e6, 0.001, 1.0, 0.0, 0.0, 0.0}, mu());
  Propagator mixed(ForceModel(egm96()), 0.0, {p0}, numerical());
  const CartesianState d = elements_to_state({7.2e6, 0.001, 0.5, 0.0, 0.0, 0.0}, mu());
  mixed.add_ephemeris_object([d](double t) {
    if (t > 1000.0) throw std::runtime_error("SGP4: decayed");
    return kepler_propagate(d, mu(), t);
  });
  mixed.watch_closest_approaches(0);
  try {
    (void)mixed.propagate_to(5000.0);
    ADD_FAILURE() << "no error";
  } catch (const PropagationError& e) {
    EXPECT_NE(std::string(e.what()).find("SGP4: decayed"), std::string::npos) << e.what();
  }
  Propagator refused(ForceModel(egm96()), 0.0, {p0}, numerical());
  EXPECT_THROW(refused.add_ephemeris_object([](double) -> CartesianState { throw std::runtime_error("no"); }),
               PropagationError);
  EXPECT_EQ(refused.object_count(), 1);
}

// The closed form is chosen for point-mass dynamics only, and never when the STM is wanted or an
// object is not on a closed orbit.
TEST(PropagatorTest, ClosedFormIsChosenWhereItIsExact) {
  const CartesianState leo{Vec3(7e6, 0, 0), Vec3(0, 7.5e3, 0)};
  EXPECT_TRUE(Propagator(ForceModel(egm96()), 0.0, {leo}).analytic());
  EXPECT_FALSE(Propagator(ForceModel(egm96()), 0.0, {leo}, numerical()).analytic());
  EXPECT_FALSE(Propagator(ForceModel::parse("j2", egm96()), 0.0, {leo}).analytic());
  EXPECT_FALSE(Propagator(ForceModel::parse("two-body+drag", egm96()), 0.0, {leo}).analytic());
  PropagatorOptions stm;
  stm.compute_stm = true;
  EXPECT_FALSE(Propagator(ForceModel(egm96()), 0.0, {leo}, stm).analytic());
  const CartesianState escaping{Vec3(7e6, 0, 0), Vec3(0, 11.5e3, 0)};
  Propagator open(ForceModel(egm96()), 0.0, {leo, escaping});
  EXPECT_FALSE(open.analytic());
  open.propagate_to(600.0);  // CVODE carries an open orbit
  EXPECT_GT(open.state(1).position_m.norm(), 7e6);
  // A burn onto an escape orbit in closed form is an error that names it.
  Propagator p(ForceModel(egm96()), 0.0, {leo});
  EXPECT_THROW(p.apply_burn(0, Vec3(0, 4e3, 0)), PropagationError);
  const PropagatorStats stats = p.stats();
  EXPECT_TRUE(stats.analytic);
}

TEST(PropagatorTest, TwoBodyConservesEnergyAndAngularMomentum) {
  const CartesianState s0 = elements_to_state({7.0e6, 0.01, 0.9, 0.3, 0.2, 0.1}, mu());
  const auto energy = [](const CartesianState& s) {
    return 0.5 * s.velocity_mps.squaredNorm() - mu() / s.position_m.norm();
  };
  const Vec3 h0 = s0.position_m.cross(s0.velocity_mps);
  const double e0 = energy(s0);
  std::vector<double> grid;
  for (int k = 1; k <= 288; ++k) grid.push_back(300.0 * k);
  for (Method method : kBothMethods) {
    double worst_energy = 0.0, worst_h = 0.0;
    Propagator p(ForceModel(egm96()), 0.0, {s0}, with_method(method));
    p.sample(grid, [&](double, const std::vector<CartesianState>& s) {
      worst_energy = std::max(worst_energy, std::abs(energy(s[0]) / e0 - 1.0));
      worst_h = std::max(worst_h, (s[0].position_m.cross(s[0].velocity_mps) - h0).norm() / h0.norm());
    });
    const double bound = method == Method::kNumerical ? 1e-9 : 1e-14;
    EXPECT_LT(worst_energy, bound) << name_of(method);
    EXPECT_LT(worst_h, bound) << name_of(method);
    EXPECT_DOUBLE_EQ(p.time_s(), kDay);
  }
}

// J2 over one day against a fixed-step RK4 integration (independent code, step 1 s).
TEST(PropagatorTest, J2MatchesAnIndependentIntegration) {
  const CartesianState s0 = elements_to_state({6.9e6, 0.005, 1.2, 0.4, 0.6, 2.0}, mu());
  Propagator p(ForceModel::parse("j2", egm96()), 0.0, {s0});
  p.propagate_to(kDay);
  const CartesianState reference = testing::rk4_j2(s0, mu(), egm96().radius_m, egm96().j(2), kDay, 1.0);
  EXPECT_LT((p.state(0).position_m - reference.position_m).norm(), 1.0);
}

// Secular drift of RAAN and argp under J2 against the first-order analytic rates, within 1 %.
TEST(PropagatorTest, J2SecularRatesMatchTheory) {
  const KeplerianElements el{7.5e6, 0.05, 50.0 * kPi / 180.0, 0.5, 1.0, 0.0};
  const double n = std::sqrt(mu() / std::pow(el.a_m, 3));
  const double p_semi = el.a_m * (1 - el.e * el.e);
  const double k = n * egm96().j(2) * std::pow(egm96().radius_m / p_semi, 2);
  const double raan_rate = -1.5 * k * std::cos(el.i_rad);
  const double argp_rate = 0.75 * k * (5.0 * std::pow(std::cos(el.i_rad), 2) - 1.0);

  // Least-squares slope of the unwrapped osculating angles over 10 days (short-period terms average out).
  std::vector<double> grid;
  for (int i = 1; i <= 14400; ++i) grid.push_back(60.0 * i);
  std::vector<double> t, raan, argp;
  Propagator prop(ForceModel::parse("j2", egm96()), 0.0, {elements_to_state(el, mu())});
  prop.sample(grid, [&](double ti, const std::vector<CartesianState>& s) {
    const KeplerianElements e = state_to_elements(s[0], mu());
    const auto unwrap = [](std::vector<double>& v, double x) {
      if (!v.empty()) x = v.back() + wrap_pi(x - v.back());
      v.push_back(x);
    };
    t.push_back(ti);
    unwrap(raan, e.raan_rad);
    unwrap(argp, e.argp_rad);
  });
  const auto slope = [&](const std::vector<double>& y) {
    double mt = 0, my = 0;
    for (std::size_t i = 0; i < t.size(); ++i) mt += t[i], my += y[i];
    mt /= t.size(), my /= t.size();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      num += (t[i] - mt) * (y[i] - my), den += (t[i] - mt) * (t[i] - mt);
    return num / den;
  };
  EXPECT_NEAR(slope(raan) / raan_rate, 1.0, 0.01);
  EXPECT_NEAR(slope(argp) / argp_rate, 1.0, 0.01);
}

// A burn half-way through the day, against the analytic two-body answer: < 0.1 m after 1 day.
TEST(PropagatorTest, BurnMidArcMatchesAnalyticTwoBody) {
  const CartesianState s0 = elements_to_state({7.1e6, 0.002, 0.7, 1.0, 0.5, 0.25}, mu());
  const Vec3 dv(0.3, -0.7, 1.1);
  const double t_burn = 43210.5;
  // The reference tolerance is tighter than the default, so the comparison tests the burn, not rtol.
  PropagatorOptions tight = numerical();
  tight.rtol = 1e-12;
  tight.atol_position_m = 1e-6;
  tight.atol_velocity_mps = 1e-9;
  Propagator p(ForceModel(egm96()), 0.0, {s0}, tight);
  p.propagate_to(t_burn);
  EXPECT_EQ(p.time_s(), t_burn);
  p.apply_burn(0, dv);
  p.propagate_to(kDay);
  CartesianState expected = kepler_propagate(s0, mu(), t_burn);
  expected.velocity_mps += dv;
  expected = kepler_propagate(expected, mu(), kDay - t_burn);
  EXPECT_LT((p.state(0).position_m - expected.position_m).norm(), 0.1);

  // And at the default tolerance, it stays within the 1 m budget of the two-body test.
  Propagator q(ForceModel(egm96()), 0.0, {s0}, numerical());
  q.propagate_to(t_burn);
  q.apply_burn(0, dv);
  q.propagate_to(kDay);
  EXPECT_LT((q.state(0).position_m - expected.position_m).norm(), 1.0);

  // In closed form, to round-off.
  Propagator closed(ForceModel(egm96()), 0.0, {s0});
  closed.propagate_to(t_burn);
  closed.apply_burn(0, dv);
  closed.propagate_to(kDay);
  EXPECT_LT((closed.state(0).position_m - expected.position_m).norm(), 1e-5);
}

// docs/reference.md: the Space Navigator burn of (1, 1, 1) m/s.
TEST(PropagatorTest, SpaceNavigatorBurnVector) {
  const double mu_sn = 3.986008e14;
  Constants c = egm96();
  c.mu_m3ps2 = mu_sn;
  const CartesianState s0 = elements_to_state({7.8e6, 0.001, kPi / 180.0, 0.0, 0.0, 0.0}, mu_sn);
  Propagator p(ForceModel(c), 6600.0 * kDay, {s0});
  p.apply_burn(0, Vec3(1.0, 1.0, 1.0));
  const KeplerianElements el = state_to_elements(p.state(0), mu_sn);
  EXPECT_NEAR(el.a_m, 7802223.307087888, 1e-6);
  EXPECT_NEAR(el.e, 0.0012922495763325007, 1e-15);
  EXPECT_NEAR(el.i_rad, 0.017590560250921223, 1e-14);
  EXPECT_NEAR(el.argp_rad, 6.174706362516025, 1e-11);
  EXPECT_NEAR(el.mean_anomaly_rad, 0.10819939983993268, 1e-11);
}

TEST(PropagatorTest, BackwardsAndForwardsAgree) {
  const CartesianState s0 = elements_to_state({7.3e6, 0.01, 0.3, 2.0, 1.0, 4.0}, mu());
  Propagator p(ForceModel::parse("j2", egm96()), 1000.0, {s0});
  p.propagate_to(1000.0 - 0.5 * kDay);
  const CartesianState back = p.state(0);
  p.propagate_to(1000.0);
  EXPECT_LT((p.state(0).position_m - s0.position_m).norm(), 0.5);
  // Going back directly from a fresh start gives the same state as the first leg.
  Propagator q(ForceModel::parse("j2", egm96()), 1000.0, {s0});
  q.propagate_to(1000.0 - 0.5 * kDay);
  EXPECT_LT((q.state(0).position_m - back.position_m).norm(), 1e-9);
}

TEST(PropagatorTest, SamplingAgreesWithStoppingAndEndsExactly) {
  const CartesianState s0 = elements_to_state({7.0e6, 0.02, 0.5, 0.0, 0.0, 0.0}, mu());
  std::vector<double> grid;
  for (int k = 1; k <= 100; ++k) grid.push_back(37.3 * k);
  for (Method method : kBothMethods) {
    std::vector<CartesianState> sampled;
    Propagator p(ForceModel(egm96()), 0.0, {s0}, with_method(method));
    p.sample(grid, [&](double, const std::vector<CartesianState>& s) { sampled.push_back(s[0]); });
    ASSERT_EQ(sampled.size(), grid.size());
    EXPECT_EQ(p.time_s(), grid.back());
    for (std::size_t k = 0; k < grid.size(); ++k) {
      const CartesianState exact = kepler_propagate(s0, mu(), grid[k]);
      EXPECT_LT((sampled[k].position_m - exact.position_m).norm(), method == Method::kNumerical ? 1e-3 : 1e-6)
          << name_of(method) << " t = " << grid[k];
    }
    const std::vector<double> bad = {5000.0, 4000.0};  // not monotone from the current epoch
    EXPECT_THROW(p.sample(bad, nullptr), std::invalid_argument);
  }
}

TEST(PropagatorTest, InterpolatedLandingAgreesWithExactLanding) {
  const CartesianState s0 = elements_to_state({7.0e6, 0.02, 0.5, 0.3, 0.2, 0.1}, mu());
  Propagator exact(ForceModel::parse("j2", egm96()), 0.0, {s0});
  Propagator interpolated(ForceModel::parse("j2", egm96()), 0.0, {s0});
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    exact.propagate_to(864.0 * k);
    interpolated.propagate_to(864.0 * k, Propagator::Landing::kInterpolated);
    EXPECT_EQ(interpolated.time_s(), 864.0 * k);
    worst = std::max(worst, (exact.state(0).position_m - interpolated.state(0).position_m).norm());
  }
  EXPECT_LT(worst, 0.1);
  // A burn after an interpolated landing restarts from the interpolated state at that epoch.
  interpolated.apply_burn(0, Vec3(0.1, 0.0, 0.0));
  exact.apply_burn(0, Vec3(0.1, 0.0, 0.0));
  interpolated.propagate_to(2.0 * kDay);
  exact.propagate_to(2.0 * kDay);
  EXPECT_LT((exact.state(0).position_m - interpolated.state(0).position_m).norm(), 0.5);
}

// An exact landing at an epoch CVODE has already stepped past (after an interpolated landing just
// before it) is answered from the step's interpolant instead of failing on a stop time behind it.
TEST(PropagatorTest, ExactLandingInsideAStepAlreadyTaken) {
  const CartesianState s0 = elements_to_state({7.0e6, 0.02, 0.5, 0.3, 0.2, 0.1}, mu());
  Propagator reference(ForceModel::parse("j2", egm96()), 0.0, {s0});
  Propagator p(ForceModel::parse("j2", egm96()), 0.0, {s0});
  p.propagate_to(863.9999999999999, Propagator::Landing::kInterpolated);
  p.propagate_to(864.0);
  reference.propagate_to(864.0);
  EXPECT_EQ(p.time_s(), 864.0);
  EXPECT_LT((p.state(0).position_m - reference.state(0).position_m).norm(), 1e-3);
  p.propagate_to(1000.0);  // and it goes on from there
  EXPECT_EQ(p.time_s(), 1000.0);
}

TEST(PropagatorTest, SeveralObjectsInOneStateEachStayAccurate) {
  testing::TestRandom rng(9);
  std::vector<KeplerianElements> elements;
  std::vector<CartesianState> states;
  for (int k = 0; k < 4; ++k) {
    elements.push_back(testing::random_leo(rng, 0.05));
    states.push_back(elements_to_state(elements.back(), mu()));
  }
  Propagator p(ForceModel(egm96()), 0.0, states, numerical());
  p.propagate_to(kDay);
  for (int k = 0; k < 4; ++k) {
    const CartesianState expected = elements_to_state(kepler_advance(elements[k], mu(), kDay), mu());
    EXPECT_LT((p.state(k).position_m - expected.position_m).norm(), 1.0) << "object " << k;
  }
}

// An eccentric orbit among 47 circular ones: SUNDIALS' norm over the whole state dilutes its error
// test (15 cm after a day against Kepler, 3 cm alone); the worst object's norm holds it to about its
// accuracy alone.
TEST(PropagatorTest, WorstObjectNormKeepsEachObjectAsAccurateAsAlone) {
  const KeplerianElements eccentric{8.0e6, 0.1, 0.9, 0.3, 0.5, 0.1};
  std::vector<CartesianState> states{elements_to_state(eccentric, mu())};
  for (int k = 0; k < 47; ++k) {
    states.push_back(elements_to_state({7.0e6 + k * 1e3, 0.0, 0.2 + 0.05 * k, 0.1 * k, 0.0, 0.13 * k}, mu()));
  }
  const Vec3 exact = elements_to_state(kepler_advance(eccentric, mu(), kDay), mu()).position_m;
  const auto error_m = [&](const std::vector<CartesianState>& start, PropagatorOptions::ErrorNorm norm) {
    PropagatorOptions o = numerical();
    o.error_norm = norm;
    Propagator p(ForceModel(egm96()), 0.0, start, o);
    p.propagate_to(kDay);
    return (p.state(0).position_m - exact).norm();
  };
  using Norm = PropagatorOptions::ErrorNorm;
  const double alone = error_m({states.front()}, Norm::kWholeState);
  const double worst = error_m(states, Norm::kWorstObject);
  EXPECT_LT(worst, 2.0 * alone);
  EXPECT_GT(error_m(states, Norm::kWholeState), 2.0 * worst);
  EXPECT_EQ(error_m({states.front()}, Norm::kWorstObject), alone);  // one object: the same norm
}

TEST(PropagatorTest, NewtonIterationAlsoWorks) {
  PropagatorOptions o = numerical();
  o.iteration = PropagatorOptions::Iteration::kNewton;
  const KeplerianElements el{7.0e6, 0.01, 0.5, 0.0, 0.0, 0.0};
  Propagator p(ForceModel(egm96()), 0.0, {elements_to_state(el, mu())}, o);
  p.propagate_to(kDay);
  const CartesianState expected = elements_to_state(kepler_advance(el, mu(), kDay), mu());
  EXPECT_LT((p.state(0).position_m - expected.position_m).norm(), 1.0);
}

// The state-transition matrix from the variational equations against central differences of whole
// propagations, for each of the six initial-state directions.
// The analytic two-body STM by differences (kepler_stm) agrees with CVODE's variational equations.
TEST(PropagatorTest, KeplerStmMatchesTheVariationalEquations) {
  const CartesianState s0 = elements_to_state({7.2e6, 0.05, 1.1, 0.4, 0.3, 2.0}, mu());
  PropagatorOptions options;
  options.compute_stm = true;
  Propagator p(ForceModel::parse("two-body", egm96()), 0.0, {s0}, options);
  for (double dt : {600.0, 20000.0, 86400.0}) {
    p.propagate_to(dt);
    const Mat6 numeric = p.stm(0);
    const Mat6 analytic = kepler_stm(s0, mu(), dt);
    EXPECT_LT((numeric - analytic).norm(), 1e-5 * numeric.norm()) << dt;
  }
}

TEST(PropagatorTest, StateTransitionMatrixMatchesFiniteDifferences) {
  for (const char* spec : {"two-body", "j2", "zonal+drag(cd=2.2,area_to_mass=0.02)"}) {
    const ForceModel model = ForceModel::parse(spec, egm96());
    const CartesianState s0 = elements_to_state({6.9e6, 0.01, 0.8, 0.2, 0.3, 0.4}, mu());
    PropagatorOptions tight;
    tight.rtol = 1e-12;
    tight.atol_position_m = 1e-6;
    tight.atol_velocity_mps = 1e-9;
    PropagatorOptions with_stm = tight;
    with_stm.compute_stm = true;
    const double duration = 6000.0;
    Propagator p(model, 0.0, {s0}, with_stm);
    p.propagate_to(duration);
    const Mat6 phi = p.stm(0);
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 10.0 : 0.01;
      const auto run = [&](double sign) {
        Vec6 x = s0.as_vector();
        x[j] += sign * h;
        Propagator q(model, 0.0, {CartesianState::from_vector(x)}, tight);
        q.propagate_to(duration);
        return q.state(0).as_vector();
      };
      const Vec6 column = (run(1.0) - run(-1.0)) / (2.0 * h);
      EXPECT_LT((phi.col(j) - column).norm(), 1e-5 * column.norm()) << spec << " column " << j;
    }
    // The STM is symplectic for conservative forces: det = 1.
    if (!model.has_drag()) {
      EXPECT_NEAR(phi.determinant(), 1.0, 1e-6) << spec;
    }
    p.reset_stm();
    EXPECT_LT((p.stm(0) - Mat6::Identity()).norm(), 1e-15);
  }
  Propagator no_stm(ForceModel(egm96()), 0.0, {{Vec3(7e6, 0, 0), Vec3(0, 7.5e3, 0)}});
  EXPECT_THROW(no_stm.stm(0), std::logic_error);
}

TEST(PropagatorTest, FallingIntoTheEarthIsAnError) {
  // Perigee 300 km below the surface.
  const KeplerianElements el{6.5e6, 0.065, 0.5, 0.0, 0.0, kPi * 0.9};
  // Both ways find the same epoch: the first crossing of the surface.
  std::vector<std::string> messages;
  for (Method method : kBothMethods) {
    Propagator p(ForceModel(egm96()), 0.0, {elements_to_state(el, mu())}, with_method(method));
    try {
      p.propagate_to(kDay);
      FAIL() << "expected a PropagationError";
    } catch (const PropagationError& e) {
      EXPECT_NE(std::string(e.what()).find("below the Earth's surface"), std::string::npos) << e.what();
      messages.emplace_back(e.what());
    }
    EXPECT_THROW(
        Propagator(ForceModel(egm96()), 0.0, {{Vec3(6e6, 0, 0), Vec3(0, 7.5e3, 0)}}, with_method(method)),
        PropagationError);
  }
  ASSERT_EQ(messages.size(), 2u);
  const auto epoch = [](const std::string& m) { return std::stod(m.substr(m.rfind("at t = ") + 7)); };
  EXPECT_NEAR(epoch(messages[0]), epoch(messages[1]), 1e-3) << messages[0] << "\n" << messages[1];
}

TEST(PropagatorTest, PointMassEarthHasNoSurface) {
  // The orbit of FallingIntoTheEarthIsAnError, with impacts off: it passes its perigee inside the Earth
  // and comes back out, as under Space Navigator's dynamics, matching Kepler.
  const KeplerianElements el{6.5e6, 0.065, 0.5, 0.0, 0.0, kPi * 0.9};
  for (Method method : kBothMethods) {
    PropagatorOptions o = with_method(method);
    o.detect_surface_impact = false;
    Propagator p(ForceModel(egm96()), 0.0, {elements_to_state(el, mu())}, o);
    p.watch_closest_approaches(0);
    p.propagate_to(kDay);
    const CartesianState expected = elements_to_state(kepler_advance(el, mu(), kDay), mu());
    EXPECT_LT((p.state(0).position_m - expected.position_m).norm(),
              method == Method::kNumerical ? 1.0 : 1e-5);
  }
}

TEST(PropagatorTest, TinyStepsAreExact) {
  const CartesianState s0 = elements_to_state({7.0e6, 0.01, 0.5, 0.0, 0.0, 0.0}, mu());
  Propagator p(ForceModel(egm96()), 0.0, {s0}, numerical());
  p.propagate_to(1e-12);
  p.propagate_to(100.0);
  EXPECT_LT((p.state(0).position_m - kepler_propagate(s0, mu(), 100.0).position_m).norm(), 1e-3);
  // Tiny steps once CVODE is running, forwards and after a burn, in both landing modes.
  p.propagate_to(100.0 + 1e-10);
  p.propagate_to(100.0 + 2e-10, Propagator::Landing::kInterpolated);
  p.apply_burn(0, Vec3(0.0, 0.0, 0.0));
  p.propagate_to(100.0 + 3e-10);
  p.propagate_to(200.0);
  EXPECT_EQ(p.time_s(), 200.0);
  EXPECT_LT((p.state(0).position_m - kepler_propagate(s0, mu(), 200.0).position_m).norm(), 1e-3);
}

}  // namespace
}  // namespace cambench
