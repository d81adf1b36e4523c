// The fast feature predictions (features=fast) against the exact prediction integrated at a tight
// tolerance (1e-12) from the same observations, on a randomised bank of its own (master seed
// 20261219), every half hour of 12 episodes: the same debris found, Pc within 1 % where it exceeds
// 1e-6, the TCA within 1 % of the sigma along the relative velocity, the miss within 15 % of the
// smallest sigma of the encounter plane (measured: 7 % coasting, 12 % with burns; the exact prediction
// at the default prediction_rtol, printed beside it, is farther off: 88 % and 105 %).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cambench/base/random.h"
#include "cambench/env/environment.h"
#include "cambench/scenarios/generator.h"

namespace cambench {
namespace {

struct Errors {
  double miss_over_sigma = 0.0;  // |miss vector difference| in the encounter plane / smallest sigma there
  double tca_over_sigma = 0.0;   // |TCA difference| x relative speed / sigma along the relative velocity
  double pc_relative = 0.0;      // where the exact Pc > 1e-6
  long compared = 0;
  long pc_compared = 0;
  long found_differs = 0;
  std::vector<double> plane_sigma_m;  // of every encounter compared
};

// The combined position covariance of an encounter projected on the plane normal to the relative
// velocity (smallest sigma there) and on the relative velocity.
void encounter_sigmas(const PredictedConjunction& p, double* plane_min_m, double* along_m) {
  const Mat3 c = p.cov_protected_m2 + p.cov_debris_m2;
  const Vec3 u = (p.debris_at_tca.velocity_mps - p.protected_at_tca.velocity_mps).normalized();
  const Vec3 a = u.unitOrthogonal();
  const Vec3 b = u.cross(a);
  Eigen::Matrix<double, 3, 2> plane;
  plane << a, b;
  const Eigen::Matrix2d c2 = plane.transpose() * c * plane;
  *plane_min_m = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(c2).eigenvalues()(0));
  *along_m = std::sqrt(u.dot(c * u));
}

void compare(const std::vector<PredictedConjunction>& fast, const std::vector<PredictedConjunction>& exact,
             Errors* e) {
  ASSERT_EQ(fast.size(), exact.size());
  for (std::size_t k = 0; k < fast.size(); ++k) {
    const PredictedConjunction& f = fast[k];
    const PredictedConjunction& x = exact[k];
    if (f.found != x.found) {
      ++e->found_differs;
      continue;
    }
    if (!x.found) continue;
    double plane_m = 0.0, along_m = 0.0;
    encounter_sigmas(x, &plane_m, &along_m);
    const Vec3 u = (x.debris_at_tca.velocity_mps - x.protected_at_tca.velocity_mps);
    const Vec3 d_miss = (f.debris_at_tca.position_m - f.protected_at_tca.position_m) -
                        (x.debris_at_tca.position_m - x.protected_at_tca.position_m);
    const Vec3 d_plane = d_miss - d_miss.dot(u.normalized()) * u.normalized();
    e->miss_over_sigma = std::max(e->miss_over_sigma, d_plane.norm() / plane_m);
    e->tca_over_sigma = std::max(e->tca_over_sigma, std::abs(f.tca_s - x.tca_s) * u.norm() / along_m);
    ++e->compared;
    e->plane_sigma_m.push_back(plane_m);
    if (x.pc > 1e-6) {
      e->pc_relative = std::max(e->pc_relative, std::abs(f.pc - x.pc) / x.pc);
      ++e->pc_compared;
    }
  }
}

// Episodes of the bank with decisions every `wait_s`; with burns, a random burn of the paper's grid at
// a third of the decisions (the protected object's reference is then anchored again).
struct BankErrors {
  Errors fast;           // features=fast against the tight integration
  Errors default_exact;  // the exact prediction at the default prediction_rtol (1e-9) against it
};

BankErrors run_bank(const std::vector<Scenario>& bank, double wait_s, bool burns) {
  EnvironmentOptions options = EnvironmentOptions::preset_by_name("paper");
  options.feature_prediction = EnvironmentOptions::FeaturePrediction::kFast;
  BankErrors e;
  Random rng(derive_seed(20261219, 1, 0));
  for (std::size_t i = 0; i < bank.size(); ++i) {
    Environment env(options);
    env.reset(bank[i], 1000 + i);
    const ConjunctionPredictor& p = env.predictor();
    PropagatorOptions tight = PropagatorOptions::for_rtol(1e-12);
    tight.detect_surface_impact = p.propagator_options().detect_surface_impact;
    const ConjunctionPredictor exact(p.force_model(), tight, p.pc_model(), bank[i].duration_s,
                                     options.end_margin_s, options.screening_distance_m);
    while (!env.done()) {
      const Observation& obs = env.observation();
      const std::vector<PredictedConjunction> tight_prediction =
          exact.predict(obs.time_s, obs.protected_object, obs.debris, obs.hbr_m);
      compare(env.feature_predictions(obs), tight_prediction, &e.fast);
      compare(env.predict(obs), tight_prediction, &e.default_exact);
      Action a;
      if (burns && rng.uniform() < 1.0 / 3.0) a = discrete_action(static_cast<int>(rng.uniform() * 625.0));
      a.wait_s = wait_s;
      env.step(a);
    }
  }
  return e;
}

const std::vector<Scenario>& held_out_bank() {
  static const std::vector<Scenario> bank = [] {
    GeneratorOptions g;
    g.randomised = 1;
    return generate_bank(g, 20261219, 12, 2);
  }();
  return bank;
}

void print(const char* what, Errors e) {
  std::sort(e.plane_sigma_m.begin(), e.plane_sigma_m.end());
  const double median_sigma_m = e.plane_sigma_m.empty() ? 0.0 : e.plane_sigma_m[e.plane_sigma_m.size() / 2];
  std::printf(
      "%s: compared %ld encounters (%ld with Pc > 1e-6): miss %.3g sigma, TCA %.3g sigma, Pc %.3g, "
      "found differs %ld; smallest plane sigma: median %.1f m\n",
      what, e.compared, e.pc_compared, e.miss_over_sigma, e.tca_over_sigma, e.pc_relative, e.found_differs,
      median_sigma_m);
}

void expect_within_bounds(const BankErrors& errors) {
  print("features=fast", errors.fast);
  print("exact at prediction_rtol 1e-9", errors.default_exact);
  const Errors& e = errors.fast;
  EXPECT_GT(e.compared, 100);
  EXPECT_GT(e.pc_compared, 10);
  EXPECT_EQ(e.found_differs, 0);
  EXPECT_LT(e.miss_over_sigma, 0.15);
  EXPECT_LT(e.tca_over_sigma, 0.01);
  EXPECT_LT(e.pc_relative, 0.01);
}

TEST(FastFeaturesTest, CoastingEpisodesStayNearTheExactPrediction) {
  expect_within_bounds(run_bank(held_out_bank(), 1800.0, false));
}

TEST(FastFeaturesTest, EpisodesWithBurnsStayNearTheExactPrediction) {
  expect_within_bounds(run_bank(held_out_bank(), 1800.0, true));
}

}  // namespace
}  // namespace cambench
