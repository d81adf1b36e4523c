// FinalPcRisk against sampling: draw the truth at TCA from the error the observation reports, score
// each draw as an episode would (the reward's Pc method with the covariances reported at TCA), and
// compare the share above a level and the mean excess over the threshold with the ellipse model.
#include "cambench/policies/final_pc_risk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cambench/astro/constants.h"
#include "cambench/astro/frames.h"
#include "cambench/astro/kepler.h"
#include "cambench/base/random.h"

namespace cambench {
namespace {

struct Case {
  PredictedConjunction conjunction;
  EnvironmentOptions options;
};

// A crossing encounter at 7000 km: the debris `miss_rtn_m` from the protected object (protected RTN),
// crossing at `angle_rad`, with the covariances the paper's observation reports at bias scale `f`.
Case crossing(const Vec3& miss_rtn_m, double f, double hbr_m, double angle_rad = 1.2) {
  Case c;
  c.options = EnvironmentOptions::preset_by_name("paper");
  const double mu = default_constants().mu_m3ps2;
  const CartesianState p = elements_to_state({7.0e6, 0.001, 0.9, 0.3, 0.2, 0.1}, mu);
  const Vec3 r_hat = p.position_m.normalized();
  CartesianState d;
  d.position_m = p.position_m + rtn_to_inertial(miss_rtn_m, p);
  d.velocity_mps = Eigen::AngleAxisd(angle_rad, r_hat) * p.velocity_mps;
  PredictedConjunction& pc = c.conjunction;
  pc.found = true;
  pc.debris = 0;
  pc.tca_s = 1000.0;
  pc.protected_at_tca = p;
  pc.debris_at_tca = d;
  pc.radius_protected_m = hbr_m;
  pc.radius_debris_m = 0.0;
  pc.hbr_m = hbr_m;
  const EnvironmentOptions& o = c.options;
  const Vec3 debris_var = (f * o.bias_position_sigma_m).cwiseAbs2() + o.noise_position_sigma_m.cwiseAbs2();
  pc.cov_debris_m2 = covariance_rtn_to_inertial(debris_var.asDiagonal(), d);
  pc.cov_protected_m2 = Mat3::Identity() * o.own_position_sigma_m * o.own_position_sigma_m;
  return c;
}

struct Sampled {
  double exceedance = 0.0;             // share of draws whose final Pc exceeds the level
  double excess = 0.0;                 // mean of max(0, Pc - t) / t
  double standard_error = 0.0;         // of the exceedance
  double excess_standard_error = 0.0;  // of the mean excess
};

// The truth drawn around the prediction (shifted by `shift_m`), each draw put at its own TCA (its
// relative position made normal to the relative velocity) and scored with the final covariances.
Sampled sample(const Case& c, double level, double threshold, const Vec3& shift_m, int draws) {
  const PredictedConjunction& k = c.conjunction;
  const EnvironmentOptions& o = c.options;
  const Vec3 final_var =
      (o.f_min * o.bias_position_sigma_m).cwiseAbs2() + o.noise_position_sigma_m.cwiseAbs2();
  const Mat3 final_debris = covariance_rtn_to_inertial(final_var.asDiagonal(), k.debris_at_tca);
  const Mat3 final_protected = Mat3::Identity() * o.own_position_sigma_m * o.own_position_sigma_m;
  const Eigen::LLT<Mat3> error((k.cov_debris_m2 + k.cov_protected_m2).eval());
  const Vec3 z = (k.debris_at_tca.velocity_mps - k.protected_at_tca.velocity_mps).normalized();
  Random rng(20261217);
  Sampled s;
  int above = 0;
  double square_sum = 0.0;
  for (int n = 0; n < draws; ++n) {
    const Vec3 e(rng.normal(), rng.normal(), rng.normal());
    Vec3 relative =
        k.debris_at_tca.position_m - k.protected_at_tca.position_m - shift_m + error.matrixL() * e;
    relative -= relative.dot(z) * z;
    CartesianState debris = k.debris_at_tca;
    debris.position_m = k.protected_at_tca.position_m + relative;
    const double pc = o.pc.evaluate(k.protected_at_tca, final_protected, k.radius_protected_m, debris,
                                    final_debris, k.radius_debris_m, k.hbr_m)
                          .pc;
    above += pc > level;
    const double excess = std::max(0.0, pc - threshold) / threshold;
    s.excess += excess;
    square_sum += excess * excess;
  }
  s.exceedance = static_cast<double>(above) / draws;
  s.excess /= draws;
  s.excess_standard_error = std::sqrt(std::max(0.0, square_sum / draws - s.excess * s.excess) / draws);
  s.standard_error = std::sqrt(s.exceedance * (1.0 - s.exceedance) / draws);
  return s;
}

TEST(FinalPcRiskTest, ExceedanceAndExcessMatchSampling) {
  constexpr double t = 1e-4;
  constexpr int kDraws = 20000;
  struct Row {
    Vec3 miss_rtn_m;
    double f;
    double hbr_m;
  };
  // Near and far predicted misses, early (f = 1) and late (f = 0.3) covariances, small and large bodies.
  for (const Row& row : {Row{{150.0, 0.0, 200.0}, 1.0, 20.0}, Row{{600.0, 0.0, 900.0}, 1.0, 20.0},
                         Row{{60.0, 0.0, 80.0}, 0.3, 10.0}, Row{{300.0, 0.0, -1500.0}, 1.0, 38.0},
                         Row{{30.0, 0.0, 40.0}, 0.3, 5.0}}) {
    const Case c = crossing(row.miss_rtn_m, row.f, row.hbr_m);
    const FinalPcRisk risk(c.conjunction, c.options, t);
    ASSERT_TRUE(risk.active());
    ASSERT_GE(risk.level_count(), 2);
    for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(40.0, -30.0, 20.0)}) {
      const Sampled s = sample(c, t, t, shift, kDraws);
      const double p = risk.exceedance(shift);
      SCOPED_TRACE(::testing::Message()
                   << "miss " << row.miss_rtn_m.transpose() << " f " << row.f << " hbr " << row.hbr_m
                   << " shift " << shift.transpose() << ": model " << p << " sampled " << s.exceedance
                   << " excess model " << risk.expected_excess(shift) << " sampled " << s.excess);
      // The danger region is an ellipse only approximately: within 10 % and 4 standard errors.
      EXPECT_NEAR(p, s.exceedance, 0.1 * s.exceedance + 4.0 * s.standard_error + 1e-4);
      // The tail between levels half a decade apart taken as a power law: within 10 % and 4 standard errors.
      EXPECT_NEAR(risk.expected_excess(shift), s.excess,
                  0.1 * s.excess + 4.0 * s.excess_standard_error + 1e-3);
    }
  }
}

// The boundary quadrature FinalPcRisk uses against pc_circle's adaptive one, over random planes:
// errors narrow and wide against the disk, elongated up to 30:1, means inside, near and far outside.
TEST(FinalPcRiskTest, PolarMassMatchesTheAdaptiveDiskIntegral) {
  Random rng(7);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double sigma_x = std::pow(10.0, 2.0 * rng.uniform() - 1.3);  // 0.05 to 5 disk radii
    const double sigma_y = sigma_x * (1.0 + 29.0 * rng.uniform());
    const double extent = 1.0 + 6.0 * sigma_y;
    const Eigen::Vector2d mean(2.0 * extent * (rng.uniform() - 0.5), 2.0 * extent * (rng.uniform() - 0.5));
    const double angle = std::numbers::pi * rng.uniform(), c = std::cos(angle), s = std::sin(angle);
    EncounterPlane p;  // the same problem in rotated axes
    p.miss_x_m = c * mean.x() - s * mean.y();
    p.miss_y_m = s * mean.x() + c * mean.y();
    p.cov_xx_m2 = c * c * sigma_x * sigma_x + s * s * sigma_y * sigma_y;
    p.cov_yy_m2 = s * s * sigma_x * sigma_x + c * c * sigma_y * sigma_y;
    p.cov_xy_m2 = c * s * (sigma_x * sigma_x - sigma_y * sigma_y);
    p.hbr_m = 1.0;
    const double reference = pc_circle(p).pc;
    const double polar = gaussian_mass_in_unit_disk(mean, Eigen::Vector2d(sigma_x, sigma_y));
    ASSERT_NEAR(polar, reference, 1e-6 * reference + 1e-12)
        << "mean " << mean.transpose() << " sigma " << sigma_x << ", " << sigma_y;
    if (reference > 1e-6) worst = std::max(worst, std::abs(polar - reference) / reference);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(FinalPcRiskTest, TheDangerEllipseIsTheLevelSetOnItsAxes) {
  const Case c = crossing({100.0, 0.0, 100.0}, 1.0, 20.0);
  const FinalPcRisk risk(c.conjunction, c.options, 1e-4);
  ASSERT_TRUE(risk.active());
  // Levels t, sqrt(10) t, ... below the direct hit's Pc, each inside the one before.
  EXPECT_DOUBLE_EQ(risk.level(0), 1e-4);
  for (int k = 1; k < risk.level_count(); ++k) {
    EXPECT_NEAR(risk.level(k), std::sqrt(10.0) * risk.level(k - 1), 1e-15 * risk.level(k));
    EXPECT_LT(risk.danger_semi_axes_m(k).maxCoeff(), risk.danger_semi_axes_m(k - 1).maxCoeff());
  }
  EXPECT_LT(risk.level(risk.level_count() - 1), risk.direct_hit_pc());
  // The exceedance falls as the protected object moves away, and vanishes far away.
  const Vec3 away = rtn_to_inertial(Vec3(-1.0, 0.0, -1.0).normalized(), c.conjunction.protected_at_tca);
  double previous = risk.exceedance();
  for (double d : {200.0, 500.0, 1000.0, 3000.0}) {
    const double p = risk.exceedance(d * away);
    EXPECT_LT(p, previous) << d;
    previous = p;
  }
  EXPECT_LT(previous, 1e-6);
  EXPECT_EQ(risk.expected_excess(1e6 * away), 0.0);
}

// The levels past the first are found when asked for: the same numbers, bit for bit, whichever order
// they are asked in.
TEST(FinalPcRiskTest, LevelsFoundWhenAskedForAreTheSameBits) {
  const Case c = crossing({100.0, 0.0, 100.0}, 1.0, 20.0);
  const FinalPcRisk all_first(c.conjunction, c.options, 1e-4);
  const int count = all_first.level_count();
  ASSERT_GE(count, 3);
  const Vec3 away = rtn_to_inertial(Vec3(0.0, 0.0, 1.0), c.conjunction.protected_at_tca);
  for (double d : {0.0, 50.0, 300.0, 3000.0}) {
    const FinalPcRisk on_demand(c.conjunction, c.options, 1e-4);
    EXPECT_EQ(on_demand.expected_excess(d * away), all_first.expected_excess(d * away)) << d;
    EXPECT_EQ(on_demand.exceedance(d * away, count - 1), all_first.exceedance(d * away, count - 1)) << d;
    EXPECT_EQ(on_demand.level_count(), count);
    for (int k = 0; k < count; ++k) {
      EXPECT_EQ(on_demand.level(k), all_first.level(k));
      EXPECT_EQ(on_demand.danger_semi_axes_m(k), all_first.danger_semi_axes_m(k));
    }
  }
  EXPECT_THROW(all_first.level(count), std::out_of_range);
}

TEST(FinalPcRiskTest, InactiveWhereTheObservationCannotMislead) {
  Case c = crossing({100.0, 0.0, 100.0}, 1.0, 20.0);
  c.options.noise = false;  // the observation is the truth: the predicted Pc is the final one
  const FinalPcRisk exact(c.conjunction, c.options, 1e-4);
  EXPECT_FALSE(exact.active());
  EXPECT_EQ(exact.exceedance(), 0.0);
  EXPECT_EQ(exact.expected_excess(), 0.0);

  const Case tiny = crossing({100.0, 0.0, 100.0}, 1.0, 0.01);  // even a direct hit scores below 1e-4
  const FinalPcRisk harmless(tiny.conjunction, tiny.options, 1e-4);
  EXPECT_FALSE(harmless.active());
  EXPECT_LT(harmless.direct_hit_pc(), 1e-4);

  Case parallel = crossing({100.0, 0.0, 100.0}, 1.0, 20.0);
  parallel.conjunction.debris_at_tca.velocity_mps = parallel.conjunction.protected_at_tca.velocity_mps;
  EXPECT_FALSE(FinalPcRisk(parallel.conjunction, parallel.options, 1e-4).active());
}

}  // namespace
}  // namespace cambench
