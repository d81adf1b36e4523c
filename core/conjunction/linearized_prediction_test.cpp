// ReferenceTrajectory and LinearizedConjunctionPredictor against direct CVODE integrations: the grid's
// interpolation, a deviated state carried by the STM and read curvilinearly, and J2 encounters
// found where ConjunctionPredictor finds them.
#include "cambench/conjunction/linearized_prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cambench/astro/frames.h"
#include "cambench/astro/kepler.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

const ForceModel kJ2 = ForceModel::parse("j2");
const double kMu = kJ2.constants().mu_m3ps2;

CartesianState integrated(const CartesianState& start, double t_s, double rtol = 1e-12) {
  Propagator p(kJ2, 0.0, {start}, PropagatorOptions::for_rtol(rtol));
  p.propagate_to(t_s);
  return p.state(0);
}

TEST(ReferenceTrajectoryTest, InterpolatesBetweenItsGridToMillimetres) {
  // Against a second integration at the same tolerance (which differs by about a millimetre itself).
  const CartesianState x = elements_to_state({7.1e6, 0.002, 1.0, 0.4, 0.3, 0.2}, kMu);
  const ReferenceTrajectory ref(kJ2, PropagatorOptions::for_rtol(1e-12), 0.0, x, 20000.0, 120.0);
  EXPECT_DOUBLE_EQ(ref.start_s(), 0.0);
  EXPECT_GE(ref.end_s(), 20000.0);
  for (double t : {37.0, 5000.5, 12345.6, 19999.0}) {
    const CartesianState a = ref.state_at(t);
    const CartesianState b = integrated(x, t);
    EXPECT_LT((a.position_m - b.position_m).norm(), 5e-3) << t;
    EXPECT_LT((a.velocity_mps - b.velocity_mps).norm(), 5e-6) << t;
  }
}

// A velocity error along-track drifts the object along its orbit: 0.1 m/s is 23 km in 19 hours, whose
// chord lies about 50 m inside the orbit. The curvilinear reading keeps the deviated state on it.
TEST(ReferenceTrajectoryTest, CarriesADeviationAlongTheOrbit) {
  const CartesianState x = elements_to_state({7.2e6, 0.002, 0.9, 0.3, 0.2, 0.1}, kMu);
  const double t_end = 69552.0;
  const ReferenceTrajectory ref(kJ2, PropagatorOptions::for_rtol(1e-12), 0.0, x, t_end, 120.0);
  const Mat3 rtn = rtn_basis(x.position_m, x.velocity_mps);
  PropagatorOptions with_stm = PropagatorOptions::for_rtol(1e-12);
  with_stm.compute_stm = true;
  Propagator stm(kJ2, 0.0, {x}, with_stm);
  stm.propagate_to(t_end);
  for (double dv : {0.01, 0.1, 0.5}) {
    CartesianState y = x;
    y.velocity_mps += rtn * Vec3(0.5 * dv, dv, 0.5 * dv);
    y.position_m += rtn * Vec3(300.0 * dv, 600.0 * dv, 300.0 * dv);
    CartesianState predicted;
    Vec3 acceleration;
    ref.predict(t_end, ref.deviation(0.0, y, kMu), &predicted, &acceleration);
    const CartesianState truth = integrated(y, t_end);
    const CartesianState reference = integrated(x, t_end);
    const Mat3 at_end = rtn_basis(reference.position_m, reference.velocity_mps);
    const Vec3 error = at_end.transpose() * (predicted.position_m - truth.position_m);
    const Vec3 moved = at_end.transpose() * (truth.position_m - reference.position_m);
    const Vec3 chord = at_end.transpose() * ((stm.stm(0) * (y.as_vector() - x.as_vector())).head<3>() -
                                             (truth.position_m - reference.position_m));
    std::printf(
        "deviation %.2f m/s: moved %.0f m along-track; error R, T, N %.3f %.3f %.3f m (Cartesian "
        "reading %.3f %.3f %.3f m)\n",
        dv, moved.y(), error.x(), error.y(), error.z(), chord.x(), chord.y(), chord.z());
    // Second order in the deviation (measured: 6 cm, 63 cm, 21 cm in R, T, N at 0.1 m/s; 1.6, 16 and
    // 5 m at 0.5 m/s), where the Cartesian reading is 53 m off radially at 0.1 m/s and 1.3 km at 0.5.
    const double scale = (dv / 0.1) * (dv / 0.1);
    EXPECT_GT(std::abs(moved.y()), 20000.0 * dv / 0.1);
    EXPECT_LT(std::abs(error.x()), 0.1 * scale + 0.01) << dv;
    EXPECT_LT(std::abs(error.y()), 1.0 * scale + 0.02) << dv;
    EXPECT_LT(std::abs(error.z()), 0.3 * scale + 0.01) << dv;
  }
}

// Encounters of J2 orbits predicted from deviated states: where and how close the exact integration
// of the deviated states says (the grid spacing, the bracket and the Newton steps checked together).
TEST(LinearizedConjunctionPredictorTest, FindsTheEncountersTheExactPredictionFinds) {
  const CartesianState p0 = elements_to_state({7.0e6, 0.001, 0.9, 0.3, 0.2, 0.1}, kMu);
  ObservedObject protected_object;
  protected_object.state = p0;
  protected_object.radius_m = 5.0;
  protected_object.covariance = Mat6::Identity();
  std::vector<ObservedObject> debris;
  std::vector<double> hbr;
  for (const auto& [tca, miss] : std::vector<std::pair<double, double>>{{30000.0, 200.0}, {61000.0, 900.0}}) {
    ObservedObject d;
    d.state = testing::planted_debris(p0, tca, 1.7, miss, kMu);
    d.radius_m = 1.0;
    d.covariance.topLeftCorner<3, 3>() = Mat3::Identity() * 1e4;
    d.covariance.bottomRightCorner<3, 3>() = Mat3::Identity() * 1e-4;
    debris.push_back(d);
    hbr.push_back(6.0);
  }
  PropagatorOptions tight = PropagatorOptions::for_rtol(1e-12);
  const ConjunctionPredictor exact(kJ2, tight, PcModel{}, 80000.0, 600.0, 5000.0);
  LinearizedConjunctionPredictor fast(exact, 2);
  EXPECT_FALSE(fast.covers(0, 0.0, p0));
  fast.anchor(0, 0.0, protected_object.state);
  for (int k = 0; k < 2; ++k) fast.anchor(k + 1, 0.0, debris[static_cast<std::size_t>(k)].state);
  EXPECT_EQ(fast.anchors_made(), 3);
  // Observed a little off the anchors (tens of metres, centimetres per second).
  ObservedObject seen_protected = protected_object;
  seen_protected.state.velocity_mps += Vec3(0.002, -0.001, 0.001);
  std::vector<ObservedObject> seen = debris;
  seen[0].state.position_m += Vec3(20.0, -30.0, 10.0);
  seen[0].state.velocity_mps += Vec3(0.03, 0.02, -0.01);
  seen[1].state.velocity_mps += Vec3(-0.02, 0.04, 0.01);
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(
        fast.covers(k, 0.0, k == 0 ? seen_protected.state : seen[static_cast<std::size_t>(k - 1)].state));
  const std::vector<PredictedConjunction> a = fast.predict(0.0, seen_protected, seen, hbr);
  const std::vector<PredictedConjunction> b = exact.predict(0.0, seen_protected, seen, hbr);
  ASSERT_EQ(a.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(a[k].found && b[k].found) << k;
    EXPECT_NEAR(a[k].tca_s, b[k].tca_s, 1e-3) << k;
    EXPECT_NEAR(a[k].miss_m, b[k].miss_m, 0.5) << k;
    EXPECT_NEAR(a[k].pc, b[k].pc, 1e-3 * b[k].pc) << k;
  }
  // Past the bounds: no prediction from these references.
  CartesianState far = debris[0].state;
  far.velocity_mps.x() += 1.0;
  EXPECT_FALSE(fast.covers(1, 0.0, far));
  seen[0].state = far;
  EXPECT_THROW(fast.predict(0.0, seen_protected, seen, hbr), std::logic_error);
}

TEST(LinearizationOptionsTest, RefusesValuesOutsideTheirRanges) {
  std::string why;
  EXPECT_TRUE(LinearizationOptions{}.IsValid(&why)) << why;
  LinearizationOptions o;
  o.grid_spacing_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("grid_spacing_s"), std::string::npos);
  o = {};
  o.max_velocity_deviation_mps = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.max_span_s = 1e12;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace cambench
