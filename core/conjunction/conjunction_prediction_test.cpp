// ConjunctionPredictor on its own: planted two-body encounters found at their time and miss, the
// reported covariances carried to TCA by the two-body state-transition matrix, the screening distance
// and the horizon respected.
#include "cambench/conjunction/conjunction_prediction.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cambench/astro/constants.h"
#include "cambench/astro/frames.h"
#include "cambench/astro/kepler.h"
#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

const double kMu = default_constants().mu_m3ps2;

ObservedObject observed(const CartesianState& state, double position_sigma_m, double velocity_sigma_mps,
                        double radius_m) {
  ObservedObject o;
  o.state = state;
  o.radius_m = radius_m;
  o.covariance.topLeftCorner<3, 3>() = Mat3::Identity() * position_sigma_m * position_sigma_m;
  o.covariance.bottomRightCorner<3, 3>() = Mat3::Identity() * velocity_sigma_mps * velocity_sigma_mps;
  return o;
}

struct Planted {
  ObservedObject protected_object;
  std::vector<ObservedObject> debris;
};

// A protected object on a near-circular 7000 km orbit and debris planted to pass it at (tca, miss).
Planted planted(const std::vector<std::pair<double, double>>& tca_and_miss) {
  Planted p;
  const CartesianState x = elements_to_state({7.0e6, 0.001, 0.9, 0.3, 0.2, 0.1}, kMu);
  p.protected_object = observed(x, 5.0, 0.005, 2.0);
  for (const auto& [tca, miss] : tca_and_miss)
    p.debris.push_back(observed(testing::planted_debris(x, tca, 1.7, miss, kMu), 50.0, 0.05, 0.5));
  return p;
}

ConjunctionPredictor predictor(double end_s, double screening_m = 2000.0) {
  PropagatorOptions options;
  options.rtol = 1e-11;
  return ConjunctionPredictor(ForceModel::parse("two-body"), options, PcModel{}, end_s, 0.0, screening_m);
}

TEST(ConjunctionPredictorTest, FindsEachPlantedEncounterAtItsTimeAndMiss) {
  const Planted p = planted({{3000.0, 150.0}, {5000.0, 800.0}});
  const std::vector<PredictedConjunction> out =
      predictor(6000.0).predict(0.0, p.protected_object, p.debris, {3.0, 3.0});
  ASSERT_EQ(out.size(), 2u);
  const double expected_tca[] = {3000.0, 5000.0}, expected_miss[] = {150.0, 800.0};
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(out[k].debris, static_cast<int>(k));
    ASSERT_TRUE(out[k].found) << k;
    EXPECT_NEAR(out[k].tca_s, expected_tca[k], 1e-3) << k;
    EXPECT_NEAR(out[k].miss_m, expected_miss[k], 1e-3) << k;
    EXPECT_NEAR(out[k].miss_rtn_m.norm(), out[k].miss_m, 1e-6) << k;
    // The states at TCA are the two-body solution's (an independent propagation).
    const CartesianState truth = kepler_propagate(p.debris[k].state, kMu, out[k].tca_s);
    EXPECT_LT((out[k].debris_at_tca.position_m - truth.position_m).norm(), 1e-2) << k;
    EXPECT_GT(out[k].pc, 0.0) << k;
    EXPECT_EQ(out[k].hbr_m, 3.0);
  }
  EXPECT_GT(out[0].pc, out[1].pc);  // the closer pass is the more dangerous
}

// The reported 6x6 covariance is carried to TCA with the two-body STM: the position error a velocity
// error makes over the time to go, and the Pc is that of the carried covariances.
TEST(ConjunctionPredictorTest, CarriesTheReportedCovarianceToTca) {
  const Planted p = planted({{3000.0, 150.0}});
  const ConjunctionPredictor predict = predictor(6000.0);
  const PredictedConjunction c = predict.predict(0.0, p.protected_object, p.debris, {3.0})[0];
  ASSERT_TRUE(c.found);
  const Mat6 phi = kepler_stm(p.debris[0].state, kMu, c.tca_s);
  const Mat3 carried = phi.topRows<3>() * p.debris[0].covariance * phi.topRows<3>().transpose();
  EXPECT_LT((c.cov_debris_m2 - carried).norm(), 1e-9 * carried.norm());
  EXPECT_GT(c.cov_debris_m2.trace(), 3 * 50.0 * 50.0);  // the velocity error has grown the position's
  const double by_hand = predict.score(c.protected_at_tca, c.cov_protected_m2, c.radius_protected_m,
                                       c.debris_at_tca, c.cov_debris_m2, c.radius_debris_m, c.hbr_m);
  EXPECT_EQ(c.pc, by_hand);
  // Predicted later, less time to go: a smaller carried covariance.
  const CartesianState p1 = kepler_propagate(p.protected_object.state, kMu, 2000.0);
  const CartesianState d1 = kepler_propagate(p.debris[0].state, kMu, 2000.0);
  const PredictedConjunction later =
      predict.predict(2000.0, observed(p1, 5.0, 0.005, 2.0), {observed(d1, 50.0, 0.05, 0.5)}, {3.0})[0];
  ASSERT_TRUE(later.found);
  EXPECT_NEAR(later.tca_s, c.tca_s, 1e-3);
  EXPECT_LT(later.cov_debris_m2.trace(), c.cov_debris_m2.trace());
}

TEST(ConjunctionPredictorTest, BeyondTheScreeningDistanceAndTheHorizonNothingIsScored) {
  const Planted p = planted({{3000.0, 1500.0}, {5000.0, 100.0}});
  // 1.5 km beyond a 1 km screening distance: found, but no Pc.
  const std::vector<PredictedConjunction> screened =
      predictor(6000.0, 1000.0).predict(0.0, p.protected_object, p.debris, {3.0, 3.0});
  ASSERT_TRUE(screened[0].found);
  EXPECT_EQ(screened[0].pc, 0.0);
  EXPECT_GT(screened[1].pc, 0.0);
  // A window that ends before the second encounter: that one's closest approach is not the planted
  // one (or none is found), and an empty debris list gives an empty answer.
  const std::vector<PredictedConjunction> short_window =
      predictor(4000.0).predict(0.0, p.protected_object, p.debris, {3.0, 3.0});
  EXPECT_TRUE(!short_window[1].found || short_window[1].miss_m > 1000.0);
  EXPECT_TRUE(predictor(4000.0).predict(0.0, p.protected_object, {}, {}).empty());
  // At or past the horizon nothing is ahead.
  const std::vector<PredictedConjunction> past =
      predictor(4000.0).predict(4000.0, p.protected_object, p.debris, {3.0, 3.0});
  EXPECT_FALSE(past[0].found);
  EXPECT_FALSE(past[1].found);
}

}  // namespace
}  // namespace cambench
