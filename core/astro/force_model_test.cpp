#include "cambench/astro/force_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cambench/testing/test_support.h"

namespace cambench {
namespace {

const Constants& egm96() { return constants_by_name("egm96"); }

TEST(ForceModelTest, ParsesTermsAndCanonicalSpec) {
  EXPECT_EQ(ForceModel::parse("two-body").zonal_degree(), 0);
  EXPECT_EQ(ForceModel::parse("j2").zonal_degree(), 2);
  EXPECT_EQ(ForceModel::parse("zonal").zonal_degree(), 6);
  EXPECT_EQ(ForceModel::parse("zonal(degree=4)").zonal_degree(), 4);
  const ForceModel m = ForceModel::parse("j2+drag(cd=2.5,area_to_mass=0.02)");
  EXPECT_TRUE(m.has_drag());
  EXPECT_DOUBLE_EQ(m.default_drag().cd, 2.5);
  EXPECT_EQ(m.spec(), "j2+drag(cd=2.5,area_to_mass=0.02)");
  EXPECT_EQ(ForceModel::parse(m.spec()).spec(), m.spec());
  EXPECT_EQ(ForceModel::parse("drag").zonal_degree(), 0);
}

TEST(ForceModelTest, BadSpecsNameTheProblem) {
  const auto message = [](const char* spec) {
    try {
      ForceModel::parse(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("j3").find("unknown force model term 'j3' (valid: two-body, j2, zonal, drag)"),
            std::string::npos);
  EXPECT_NE(message("j2+zonal").find("more than one gravity term"), std::string::npos);
  EXPECT_NE(message("zonal(degree=9)").find("degree must be 2..6"), std::string::npos);
  EXPECT_NE(message("drag(area=1)").find("valid: cd, area_to_mass"), std::string::npos);
  EXPECT_NE(message("drag(cd=-1)").find("non-negative"), std::string::npos);
  EXPECT_NE(message("j2+").find("force model"), std::string::npos);
}

TEST(ForceModelTest, PointMassIsNewtonian) {
  const ForceModel m(egm96());
  const Vec3 r(7e6, -1e6, 2e6);
  const Vec3 expected = -egm96().mu_m3ps2 / std::pow(r.norm(), 3) * r;
  EXPECT_LT((m.acceleration(r, Vec3::Zero()) - expected).norm(), 1e-15 * expected.norm());
}

TEST(ForceModelTest, J2MatchesTheTextbookFormula) {
  const ForceModel m = ForceModel::parse("j2", egm96());
  testing::TestRandom rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 r(rng.uniform(-9e6, 9e6), rng.uniform(-9e6, 9e6), rng.uniform(-9e6, 9e6));
    if (r.norm() < 6.5e6) continue;
    const Vec3 expected =
        testing::textbook_j2_acceleration(r, egm96().mu_m3ps2, egm96().radius_m, egm96().j(2));
    EXPECT_LT((m.acceleration(r, Vec3::Zero()) - expected).norm(), 1e-14 * expected.norm());
  }
}

// The zonal acceleration must be the gradient of U = mu/r (1 - sum J_n (R/r)^n P_n(z/r)), with the
// Legendre polynomials written out in closed form (independent of the recursion in the model).
// Returned: the perturbing part -mu/r sum J_n (R/r)^n P_n, computed without cancellation.
double perturbing_potential(const Vec3& r, const Constants& c, int degree) {
  const double rn = r.norm(), s = r.z() / rn, q = c.radius_m / rn;
  const double p[7] = {1.0,
                       s,
                       (3 * s * s - 1) / 2,
                       (5 * std::pow(s, 3) - 3 * s) / 2,
                       (35 * std::pow(s, 4) - 30 * s * s + 3) / 8,
                       (63 * std::pow(s, 5) - 70 * std::pow(s, 3) + 15 * s) / 8,
                       (231 * std::pow(s, 6) - 315 * std::pow(s, 4) + 105 * s * s - 5) / 16};
  double sum = 0.0;
  for (int n = 2; n <= degree; ++n) sum += c.j(n) * std::pow(q, n) * p[n];
  return -c.mu_m3ps2 / rn * sum;
}

TEST(ForceModelTest, ZonalAccelerationIsTheGradientOfThePotential) {
  testing::TestRandom rng(5);
  for (int degree : {2, 3, 4, 5, 6}) {
    const ForceModel m(egm96(), degree);
    for (int trial = 0; trial < 50; ++trial) {
      const Vec3 r(rng.uniform(-8e6, 8e6), rng.uniform(-8e6, 8e6), rng.uniform(-8e6, 8e6));
      if (r.norm() < 6.5e6) continue;
      // Compare only the non-central part: the gradient of the perturbing potential (Richardson-extrapolated
      // central differences, step 10 m), against the model minus the point-mass term.
      const auto perturbing = [&](const Vec3& x) { return perturbing_potential(x, egm96(), degree); };
      Vec3 grad;
      for (int k = 0; k < 3; ++k) {
        const auto diff = [&](double h) {
          Vec3 e = Vec3::Zero();
          e[k] = h;
          return (perturbing(r + e) - perturbing(r - e)) / (2 * h);
        };
        grad[k] = (4.0 * diff(5.0) - diff(10.0)) / 3.0;
      }
      const Vec3 model = m.acceleration(r, Vec3::Zero()) + egm96().mu_m3ps2 / std::pow(r.norm(), 3) * r;
      EXPECT_LT((model - grad).norm(), 1e-7 * grad.norm()) << "degree " << degree;
    }
  }
}

TEST(ForceModelTest, AtmosphereTableValues) {
  EXPECT_DOUBLE_EQ(atmosphere_density_kgpm3(0.0), 1.225);
  EXPECT_DOUBLE_EQ(atmosphere_density_kgpm3(400e3), 3.725e-12);
  EXPECT_NEAR(atmosphere_density_kgpm3(425e3), 3.725e-12 * std::exp(-25.0 / 58.515), 1e-25);
  EXPECT_NEAR(atmosphere_density_kgpm3(1200e3), 3.019e-15 * std::exp(-200.0 / 268.0), 1e-28);
}

TEST(ForceModelTest, DragOpposesTheAirspeed) {
  const ForceModel with = ForceModel::parse("two-body+drag(cd=2.2,area_to_mass=0.05)", egm96());
  const ForceModel without(egm96());
  const Vec3 r(6778136.3, 0, 0), v(0, 7668.0, 0);
  const Vec3 a_drag = with.acceleration(r, v) - without.acceleration(r, v);
  const Vec3 v_rel = v - Vec3(0, 0, egm96().rotation_radps).cross(r);
  const double expected = 0.5 * 2.2 * 0.05 * atmosphere_density_kgpm3(400e3) * v_rel.squaredNorm();
  EXPECT_NEAR(a_drag.norm(), expected, 1e-12 * expected);
  EXPECT_NEAR(a_drag.normalized().dot(v_rel.normalized()), -1.0, 1e-12);
}

TEST(ForceModelTest, JacobianMatchesFiniteDifferences) {
  for (const char* spec : {"two-body", "j2", "zonal", "j2+drag(cd=2.2,area_to_mass=0.05)"}) {
    const ForceModel m = ForceModel::parse(spec, egm96());
    const Vec3 r(5.1e6, 3.2e6, 3.3e6), v(-4.0e3, 3.1e3, 4.9e3);
    const DragProperties drag = m.default_drag();
    Vec3 a;
    Mat3 da_dr, da_dv;
    m.acceleration_jacobian(r, v, drag, &a, &da_dr, &da_dv);
    EXPECT_LT((a - m.acceleration(r, v)).norm(), 1e-15 * a.norm());
    for (int k = 0; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = 1.0;
      const Vec3 fd_r = (m.acceleration(r + e, v, drag) - m.acceleration(r - e, v, drag)) / 2.0;
      EXPECT_LT((da_dr.col(k) - fd_r).norm(), 1e-7 * da_dr.norm()) << spec;
      // Drag is ~1e-9 of the acceleration, so its velocity derivative needs large, Richardson-extrapolated
      // steps to rise above round-off (none for gravity, which does not depend on v: the columns are 0).
      const auto fd_v = [&](double hv) {
        return Vec3((m.acceleration(r, v + hv * e, drag) - m.acceleration(r, v - hv * e, drag)) / (2 * hv));
      };
      const Vec3 fd = (4.0 * fd_v(10.0) - fd_v(20.0)) / 3.0;
      if (m.has_drag()) {
        EXPECT_LT((da_dv.col(k) - fd).norm(), 1e-5 * da_dv.norm()) << spec;
      } else {
        EXPECT_EQ(da_dv.col(k).norm(), 0.0) << spec;
      }
    }
  }
}

}  // namespace
}  // namespace cambench
