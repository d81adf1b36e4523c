#include "cambench/conjunction/collision_probability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cambench/astro/kepler.h"
#include "cambench/astro/propagator.h"
#include "cambench/base/random.h"

namespace cambench {
namespace {

constexpr double kPi = std::numbers::pi;

// Agreement to the reference's 7 significant digits: within half a unit of the 7th digit.
void expect_seven_digits(double value, double reference, const std::string& what) {
  const double half_unit = 0.5 * std::pow(10.0, std::floor(std::log10(reference)) - 6.0);
  EXPECT_NEAR(value, reference, half_unit) << what;
}

struct ChanCase {
  const char* name;
  double xm, ym, sx, sy, r, pc;
};
// docs/reference.md, "Encounter plane" (Orekit's tests, checked by 1-D integration).
const ChanCase kChanCases[] = {
    {"Chan01", 0, 10, 25, 50, 5, 9.741512e-3},          {"Chan02", 10, 0, 25, 50, 5, 9.181059e-3},
    {"Chan03", 0, 10, 25, 75, 5, 6.571204e-3},          {"Chan04", 10, 0, 25, 75, 5, 6.124960e-3},
    {"Chan05", 0, 1000, 1000, 3000, 10, 1.576577e-5},   {"Chan06", 1000, 0, 1000, 3000, 10, 1.010883e-5},
    {"Chan07", 0, 10000, 1000, 3000, 10, 6.443210e-8},  {"Chan08", 10000, 0, 1000, 3000, 10, 3.218558e-27},
    {"Chan09", 0, 10000, 1000, 10000, 10, 3.032615e-6}, {"Chan10", 10000, 0, 1000, 10000, 10, 9.655687e-28},
    {"Chan11", 0, 5000, 1000, 3000, 50, 1.038707e-4},   {"Chan12", 5000, 0, 1000, 3000, 50, 1.564388e-9},
};

TEST(CollisionProbabilityTest, CircleReproducesTheChanCases) {
  for (const ChanCase& c : kChanCases) {
    const PcResult r = pc_circle(EncounterPlane::from_sigmas(c.xm, c.ym, c.sx, c.sy, c.r));
    EXPECT_EQ(r.status, PcStatus::kOk) << c.name << " " << r.message;
    expect_seven_digits(r.pc, c.pc, c.name);
  }
}

// NASA CARA "Omitron case 1" (km, km/s, km^2 in the reference; converted to SI here).
Encounter omitron_case_1() {
  const CartesianState p{Vec3(378.39559, 4305.721887, 5752.767554) * 1e3,
                         Vec3(2.360800244, 5.580331936, -4.322349039) * 1e3};
  const CartesianState s{Vec3(374.5180598, 4307.560983, 5751.130418) * 1e3,
                         Vec3(-5.388125081, -3.946827739, 3.322820358) * 1e3};
  Mat3 c1, c2;
  c1 << 44.5757544811362, 81.6751751052616, -67.8687662707124, 81.6751751052616, 158.453402956163,
      -128.616921644857, -67.8687662707124, -128.616921644857, 105.490542562701;
  c2 << 2.31067077720423, 1.69905293875632, -1.4170164577661, 1.69905293875632, 1.24957388457206,
      -1.04174164279599, -1.4170164577661, -1.04174164279599, 0.869260558223714;
  return encounter_from_states(p, c1 * 1e6, s, c2 * 1e6, 20.0);
}

TEST(CollisionProbabilityTest, OmitronCase1) {
  const Encounter e = omitron_case_1();
  EXPECT_NEAR(pc_circle(e.plane).pc, 2.706023476569787e-05, 1e-10 * 2.706023476569787e-05);
  // 1.6e-10 apart: our interval probabilities avoid erf differences; the equal-area square agrees to 1e-10.
  EXPECT_NEAR(pc_square_circumscribing(e.plane).pc, 3.44534649703584e-05, 1e-9 * 3.44534649703584e-05);
  EXPECT_NEAR(pc_square_equal_area(e.plane).pc, 2.70601573490111e-05, 1e-10 * 2.70601573490111e-05);
  // The plane is normal to the relative velocity and the miss lies in it.
  EXPECT_NEAR(
      e.plane.miss_m(),
      (Vec3(374.5180598, 4307.560983, 5751.130418) - Vec3(378.39559, 4305.721887, 5752.767554)).norm() * 1e3,
      1.0);
  EXPECT_LT((e.axes * e.axes.transpose() - Mat3::Identity()).norm(), 1e-14);
}

TEST(CollisionProbabilityTest, CircumscribingSquareBoundsTheCircle) {
  for (const ChanCase& c : kChanCases) {
    const EncounterPlane plane = EncounterPlane::from_sigmas(c.xm, c.ym, c.sx, c.sy, c.r);
    const double circle = pc_circle(plane).pc;
    EXPECT_GE(pc_square_circumscribing(plane).pc, circle) << c.name;
    EXPECT_GE(circle, 0.0);
  }
}

// The circumscribing square contains the disk: its Pc bounds the circle's, on random planes too.
TEST(CollisionProbabilityTest, CircumscribingSquareBoundsTheCircleOnRandomPlanes) {
  Random rng(99);
  for (int trial = 0; trial < 500; ++trial) {
    const double sx = std::exp(rng.uniform() * 8.0), sy = std::exp(rng.uniform() * 8.0);
    const double angle = rng.uniform() * kPi;
    const double c = std::cos(angle), s = std::sin(angle);
    EncounterPlane p;
    p.miss_x_m = (rng.uniform() - 0.5) * 10.0 * sx;
    p.miss_y_m = (rng.uniform() - 0.5) * 10.0 * sy;
    p.cov_xx_m2 = c * c * sx * sx + s * s * sy * sy;
    p.cov_yy_m2 = s * s * sx * sx + c * c * sy * sy;
    p.cov_xy_m2 = c * s * (sx * sx - sy * sy);
    p.hbr_m = std::exp(rng.uniform() * 6.0);
    const double circle = pc_circle(p).pc;
    EXPECT_GE(circle, 0.0);
    EXPECT_LE(circle, 1.0);
    EXPECT_GE(pc_square_circumscribing(p).pc, circle * (1.0 - 1e-12)) << trial;
  }
}

TEST(CollisionProbabilityTest, CircleLimits) {
  // An enormous disk around the mean holds all of the probability.
  EXPECT_NEAR(pc_circle(EncounterPlane::from_sigmas(30, -40, 100, 300, 1e5)).pc, 1.0, 1e-14);
  // A tiny disk: density at the centre times the area (error O(R^2 / sigma^2) = 1e-12).
  for (const auto& [xm, ym, sx, sy] :
       std::vector<std::array<double, 4>>{{100, 200, 300, 500}, {0, 0, 10, 1e4}}) {
    const double r = 1e-6 * std::min(sx, sy);
    const double density = std::exp(-0.5 * (xm * xm / (sx * sx) + ym * ym / (sy * sy))) / (2 * kPi * sx * sy);
    const double pc = pc_circle(EncounterPlane::from_sigmas(xm, ym, sx, sy, r)).pc;
    EXPECT_NEAR(pc, density * kPi * r * r, 1e-10 * pc);
  }
}

// Aspect ratio 1e6 with the disk far out along the major axis: as sigma_y / R -> 0 the chord
// probability is 1 across the disk, so Pc -> Phi((R - xm)/sx) - Phi((-R - xm)/sx) (edge correction
// ~ (sigma_y/R)^2 = 1e-12 here).
TEST(CollisionProbabilityTest, ElongatedCovarianceReducesToOneDimension) {
  const double r = 10.0, sx = 10.0, sy = 1e-5;
  for (double xm : {0.0, 25.0, 50.0, 150.0}) {
    const double expected = normal_interval_probability((-r - xm) / sx, (r - xm) / sx);
    const PcResult result = pc_circle(EncounterPlane::from_sigmas(xm, 0.0, sx, sy, r));
    EXPECT_NEAR(result.pc, expected, 1e-10 * expected) << "xm = " << xm;
  }
  // The same covariance rotated by 30 degrees: the frame must not matter.
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  EncounterPlane rotated;
  rotated.miss_x_m = c * 25.0;
  rotated.miss_y_m = s * 25.0;
  rotated.cov_xx_m2 = c * c * sx * sx + s * s * sy * sy;
  rotated.cov_yy_m2 = s * s * sx * sx + c * c * sy * sy;
  rotated.cov_xy_m2 = c * s * (sx * sx - sy * sy);
  rotated.hbr_m = r;
  const double expected = normal_interval_probability((-r - 25.0) / sx, (r - 25.0) / sx);
  // The rotated entries carry round-off of 1e-16 x sx^2 into a variance of sy^2 = 1e-12 sx^2.
  EXPECT_NEAR(pc_circle(rotated).pc, expected, 1e-6 * expected);
}

// Isotropic covariance, disk far away: Pc = int_0^R (r/s^2) exp(-(r^2 + d^2)/(2 s^2)) I0(r d/s^2) dr,
// integrated here with Simpson's rule and Richardson extrapolation, down to ~1e-290.
double isotropic_reference(double d, double sigma, double radius) {
  const auto f = [&](double r) {
    return r / (sigma * sigma) * std::exp(-(r * r + d * d) / (2 * sigma * sigma)) *
           std::cyl_bessel_i(0.0, r * d / (sigma * sigma));
  };
  const auto simpson = [&](int n) {
    const double h = radius / n;
    double sum = f(0.0) + f(radius);
    for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * f(k * h);
    return sum * h / 3.0;
  };
  return (16.0 * simpson(40000) - simpson(20000)) / 15.0;
}

TEST(CollisionProbabilityTest, TinyProbabilitiesStayAccurate) {
  for (double d : {5.0, 15.0, 25.0, 33.0, 37.5}) {
    const double reference = isotropic_reference(d, 1.0, 1.0);
    const PcResult r = pc_circle(EncounterPlane::from_sigmas(d * 0.6, d * 0.8, 1.0, 1.0, 1.0));
    EXPECT_NEAR(r.pc, reference, 1e-10 * reference) << "d = " << d << ", reference " << reference;
    // Chan's series is exact for an isotropic covariance.
    EXPECT_NEAR(pc_chan(EncounterPlane::from_sigmas(d, 0.0, 1.0, 1.0, 1.0)).pc, reference, 1e-9 * reference)
        << d;
  }
  EXPECT_LT(isotropic_reference(37.5, 1.0, 1.0), 1e-280);
}

TEST(CollisionProbabilityTest, ChanApproximatesTheCircle) {
  for (const ChanCase& c : kChanCases) {
    const EncounterPlane plane = EncounterPlane::from_sigmas(c.xm, c.ym, c.sx, c.sy, c.r);
    const double chan = pc_chan(plane).pc;
    // The equal-area circle is a close stand-in when the disk is small against the sigmas.
    if (c.r < 0.1 * std::min(c.sx, c.sy)) {
      EXPECT_NEAR(chan, c.pc, 1e-2 * c.pc) << c.name;
    }
  }
}

// Outside its validity Chan's series says so instead of answering "ok"; where Pc is below
// the smallest double it is 0, at once; the work stays bounded.
TEST(CollisionProbabilityTest, ChanRefusesWhereItDoesNotHold) {
  for (const EncounterPlane& plane :
       {EncounterPlane::from_sigmas(1274, 0, 822, 8e-8, 10),   // circle: 0.0029
        EncounterPlane::from_sigmas(100, 50, 1, 1e-9, 10),     // ran for minutes
        EncounterPlane::from_sigmas(300, 0, 300, 100, 31)}) {  // R > 0.3 sigma_min
    const PcResult r = pc_chan(plane);
    EXPECT_EQ(r.status, PcStatus::kInvalid);
    EXPECT_TRUE(std::isnan(r.pc));
    EXPECT_NE(r.message.find("outside its validity"), std::string::npos) << r.message;
  }
  EXPECT_EQ(pc_chan(EncounterPlane::from_sigmas(300, 0, 300, 100, 29)).status, PcStatus::kOk);
  const PcResult far = pc_chan(EncounterPlane::from_sigmas(1e308, 0, 25, 50, 5));  // was -nan, "ok"
  EXPECT_EQ(far.status, PcStatus::kOk);
  EXPECT_EQ(far.pc, 0.0);
  // Isotropic: exact for any R, up to 141 sigma.
  EXPECT_NEAR(pc_chan(EncounterPlane::from_sigmas(0, 0, 1, 1, 3)).pc, -std::expm1(-4.5), 1e-12);
  EXPECT_EQ(pc_chan(EncounterPlane::from_sigmas(0, 0, 1, 1, 1000)).status, PcStatus::kInvalid);
}

TEST(CollisionProbabilityTest, MonteCarloIntervalHoldsTheCircle) {
  std::vector<EncounterPlane> planes;
  for (const ChanCase& c : kChanCases) {
    if (c.pc > 1e-5) planes.push_back(EncounterPlane::from_sigmas(c.xm, c.ym, c.sx, c.sy, c.r));
  }
  planes.push_back(omitron_case_1().plane);
  std::uint64_t seed = 7;
  for (const EncounterPlane& plane : planes) {
    MonteCarloOptions options;
    options.samples = 4'000'000;
    options.seed = seed++;
    const PcResult mc = pc_monte_carlo(plane, options);
    const double circle = pc_circle(plane).pc;
    EXPECT_LE(mc.interval_low, circle);
    EXPECT_GE(mc.interval_high, circle);
    EXPECT_EQ(mc.samples, options.samples);
  }
  // Seeded: the same seed gives the same estimate.
  MonteCarloOptions o;
  o.samples = 100000;
  EXPECT_EQ(pc_monte_carlo(planes[0], o).pc, pc_monte_carlo(planes[0], o).pc);
}

TEST(CollisionProbabilityTest, BadCovariancesAreRepairedOrRejected) {
  EncounterPlane singular{10.0, 0.0, 100.0, 10.0, 1.0, 5.0};  // determinant 0
  const PcResult repaired = pc_circle(singular);
  EXPECT_EQ(repaired.status, PcStatus::kCovarianceRepaired);
  EXPECT_NE(repaired.message.find("(0.0001 HBR)^2 = 2.5e-07 m^2"), std::string::npos) << repaired.message;
  EXPECT_TRUE(std::isfinite(repaired.pc));
  const PcResult negative = pc_circle({10.0, 0.0, -1.0, 0.0, -2.0, 5.0});
  EXPECT_EQ(negative.status, PcStatus::kInvalid);
  EXPECT_TRUE(std::isnan(negative.pc));
  EXPECT_EQ(pc_circle(EncounterPlane::from_sigmas(0, 0, 1, 1, 0.0)).status, PcStatus::kInvalid);
  EXPECT_EQ(pc_circle(EncounterPlane::from_sigmas(NAN, 0, 1, 1, 1.0)).status, PcStatus::kInvalid);
  EXPECT_EQ(pc_circle({10.0, 0.0, 0.0, 0.0, 0.0, 5.0}).status, PcStatus::kInvalid);
  EXPECT_EQ(to_string(PcStatus::kCovarianceRepaired), "covariance-repaired");
}

// The validation cases of CARA's RemediateCovariance2x2 (NASA CARA Analysis Tools): projected
// covariances [(1,1) (2,1) (2,2)] and HBR; cases 1 and 2 are positive definite, case 3 is remediated
// by eigenvalue clipping, case 4 cannot be. Each method reports the same status.
TEST(CollisionProbabilityTest, CarasRemediationCases) {
  struct Case {
    double xx, xy, yy, hbr;
    PcStatus status;
  };
  const Case cases[] = {
      {11.493179239816058, -0.769923146607295, 0.707747983192529, 0.020, PcStatus::kOk},
      {0.002280085895642, 0.001406387796577, 0.001118756581322, 0.020, PcStatus::kOk},
      {3.775449988240942e+12, 1.989896921166833e+12, 1.048799414199283e+12, 52.84,
       PcStatus::kCovarianceRepaired},
      {3.775449987954567e+03, 1.989896922635340e+12, 1.048799406668917e+12, 0.05284, PcStatus::kInvalid},
  };
  for (const Case& c : cases) {
    const EncounterPlane plane{30.0, 20.0, c.xx, c.xy, c.yy, c.hbr};
    for (const PcMethod m : {PcMethod::kCircle, PcMethod::kSquareEqualArea, PcMethod::kChan}) {
      const PcResult r = evaluate_pc(m, plane);
      // chan may also refuse for its own reason (R beyond 0.3 sigma_min of a clipped covariance).
      if (m == PcMethod::kChan && r.status == PcStatus::kInvalid && c.status != PcStatus::kInvalid) continue;
      EXPECT_EQ(r.status, c.status) << c.xx << " " << to_string(m) << ": " << r.message;
      EXPECT_EQ(std::isfinite(r.pc), c.status != PcStatus::kInvalid);
    }
  }
  // Case 3 after clipping is the 1-D integral along the major axis with a minor sigma of 1e-4 HBR.
  const Case& c3 = cases[2];
  const PcResult r3 = pc_circle({0.0, 0.0, c3.xx, c3.xy, c3.yy, c3.hbr});
  const double major = 0.5 * (c3.xx + c3.yy) + std::hypot(0.5 * (c3.xx - c3.yy), c3.xy);
  const PcResult principal = pc_circle({0.0, 0.0, major, 0.0, std::pow(1e-4 * c3.hbr, 2), c3.hbr});
  EXPECT_NEAR(r3.pc, principal.pc, 1e-9 * principal.pc);
}

// Variances near the top of double's range: no intermediate overflows, and a minor eigenvalue lost to
// round-off beside a huge major one is reported as such (CR_R = 1e308 once gave a -nan).
TEST(CollisionProbabilityTest, HugeVariancesGiveNumbersOrSayWhy) {
  // Along the axes: Pc falls as 1 / sigma_x once sigma_x >> R.
  const PcResult a = pc_circle({10.0, 0.0, 1e308, 0.0, 100.0, 5.0});
  const PcResult b = pc_circle({10.0, 0.0, 1e300, 0.0, 100.0, 5.0});
  EXPECT_EQ(a.status, PcStatus::kOk) << a.message;
  EXPECT_NEAR(a.pc / b.pc, 1e-4, 1e-12);
  // Rotated by 30 degrees: the 100 m^2 is below the round-off of 1e308 m^2, so it is clipped.
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  const EncounterPlane rotated{
      10.0, 0.0, 1e308 * c * c + 100 * s * s, (1e308 - 100) * c * s, 1e308 * s * s + 100 * c * c, 5.0};
  const PcResult r = pc_circle(rotated);
  EXPECT_EQ(r.status, PcStatus::kCovarianceRepaired);
  EXPECT_NE(r.message.find("lost to round-off"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isfinite(r.pc));
}

// The combined position covariance is checked before its projection: a matrix whose negative
// eigenvalue lies along the relative velocity projects to a positive definite plane and was reported
// ok. Small defects are clipped to 0 and said; large ones are refused.
TEST(CollisionProbabilityTest, CombinedCovarianceIsCheckedBeforeProjection) {
  const CartesianState primary{Vec3(7000e3, 0.0, 0.0), Vec3(0.0, 7500.0, 0.0)};
  const CartesianState secondary{Vec3(7000e3, 0.0, 50.0), Vec3(0.0, 0.0, 7500.0)};
  // Relative velocity along (0, -1, 1)/sqrt(2): put an eigenvalue lambda along it.
  const Vec3 along = Vec3(0.0, -1.0, 1.0).normalized();
  const auto with_eigenvalue = [&](double lambda) {
    return Mat3(Mat3::Identity() * 100.0 + (lambda - 100.0) * along * along.transpose());
  };
  const Mat3 zero = Mat3::Zero();
  const Encounter fine = encounter_from_states(primary, with_eigenvalue(100.0), secondary, zero, 5.0);
  EXPECT_EQ(fine.covariance_status, PcStatus::kOk);
  EXPECT_EQ(evaluate_pc(PcMethod::kCircle, fine).status, PcStatus::kOk);
  // Round-off (-1e-12 of the largest): nothing to say.
  EXPECT_EQ(encounter_from_states(primary, with_eigenvalue(-1e-10), secondary, zero, 5.0).covariance_status,
            PcStatus::kOk);
  const Encounter small = encounter_from_states(primary, with_eigenvalue(-1e-5), secondary, zero, 5.0);
  EXPECT_EQ(small.covariance_status, PcStatus::kCovarianceRepaired);
  const PcResult repaired = evaluate_pc(PcMethod::kCircle, small);
  EXPECT_EQ(repaired.status, PcStatus::kCovarianceRepaired);
  EXPECT_NE(repaired.message.find("negative ones clipped to 0"), std::string::npos) << repaired.message;
  EXPECT_NEAR(repaired.pc, evaluate_pc(PcMethod::kCircle, fine).pc, 1e-9);
  const Encounter bad = encounter_from_states(primary, with_eigenvalue(-10.0), secondary, zero, 5.0);
  EXPECT_EQ(bad.covariance_status, PcStatus::kInvalid);
  EXPECT_EQ(pc_circle(bad.plane).status, PcStatus::kOk);  // the projection alone looks fine
  const PcResult refused = evaluate_pc(PcMethod::kCircle, bad);
  EXPECT_EQ(refused.status, PcStatus::kInvalid);
  EXPECT_TRUE(std::isnan(refused.pc));
  EXPECT_NE(refused.message.find("too far from a covariance to clip"), std::string::npos) << refused.message;
}

// docs/reference.md: Chen-Bai, the ISS case.
TEST(CollisionProbabilityTest, ChenBaiIssCase) {
  const CartesianState p{Vec3(3126018.8, 5227146.1, -2891302.9), Vec3(-3298.0, 4758.7, 5054.3)};
  const CartesianState s{Vec3(3124368.5, 5226004.2, -2889944.6), Vec3(-7772.6, 1930.8, -2758.0)};
  const PcResult r = pc_chen_bai(p, Vec3(554.8968, 6185.655, 1943.3925), 100.0, s,
                                 Vec3(871.7616, 12306.207, 921.0618), 0.13);
  // The reference is quoted as Space Navigator's test checks it: to 7 decimal places.
  EXPECT_NEAR(r.pc, 4.749411e-5, 0.5e-7);
  // Identical states: every guarded denominator is 1e-6, and with these radii P = 1.
  EXPECT_NEAR(pc_chen_bai(p, Vec3(50, 50, 50), 100.0, p, Vec3(300, 300, 300), 0.1).pc, 1.0, 1e-12);
}

// collision.env (Space Navigator): protected a = 7800 km, e = 0.001, i = 1 deg; debris the same orbit
// at i = 90 deg, both at perigee at the epoch; two-body, mu = 3.986008e14. Over the window
// [-0.05, +0.05] day they meet at the epoch and at the two apogee passes: P = 0.052722 each.
TEST(CollisionProbabilityTest, ChenBaiCollisionEnv) {
  Constants c = constants_by_name("egm96");
  c.mu_m3ps2 = 398600800000000.0;
  const CartesianState p0 = elements_to_state({7800000, 0.001, 0.017453292519943295, 0, 0, 0}, c.mu_m3ps2);
  const CartesianState d0 = elements_to_state({7800000, 0.001, 1.5707963267948966, 0, 0, 0}, c.mu_m3ps2);
  const double half_window = 0.05 * 86400.0;
  Propagator back(ForceModel(c), 0.0, {p0, d0});
  back.propagate_to(-half_window);
  ConjunctionScreening screening;
  screening.end_margin_s = 0.0;
  const std::vector<ClosestApproach> found =
      find_conjunctions(ForceModel(c), -half_window, back.states(), half_window, 0, screening);
  ASSERT_EQ(found.size(), 3u);
  std::vector<double> pcs;
  for (const ClosestApproach& ca : found) {
    pcs.push_back(
        pc_chen_bai(ca.primary, Vec3(50, 50, 50), 100.0, ca.secondary, Vec3(300, 300, 300), 0.1).pc);
    EXPECT_NEAR(pcs.back(), 0.052722, 0.5e-6);
  }
  EXPECT_NEAR(combine_probabilities(pcs), 0.14997, 0.5e-5);
}

TEST(CollisionProbabilityTest, CombiningProbabilities) {
  const std::vector<double> p = {0.1, 0.2, 0.3};
  EXPECT_NEAR(combine_probabilities(p), 1.0 - 0.9 * 0.8 * 0.7, 1e-15);
  const std::vector<double> tiny(1000, 1e-20);
  EXPECT_NEAR(combine_probabilities(tiny), 1e-17, 1e-30);
  const std::vector<double> certain = {0.5, 1.0};
  EXPECT_EQ(combine_probabilities(certain), 1.0);
  // Nothing to combine is exactly +0 (a table must not print -0).
  EXPECT_FALSE(std::signbit(combine_probabilities(std::vector<double>{})));
  EXPECT_FALSE(std::signbit(combine_probabilities(std::vector<double>{0.0, 0.0})));
}

TEST(CollisionProbabilityTest, NormalIntervalProbabilityTails) {
  EXPECT_NEAR(normal_interval_probability(10.0, INFINITY), 7.619853024160527e-24, 1e-37);
  EXPECT_NEAR(normal_interval_probability(-INFINITY, -20.0), 2.753624118606233e-89, 1e-101);
  EXPECT_NEAR(normal_interval_probability(-1.0, 1.0), 0.6826894921370859, 1e-15);
  // A short interval far in the tail: density x width to first order.
  const double a = 30.0, w = 1e-9;
  EXPECT_NEAR(normal_interval_probability(a, a + w), std::exp(-0.5 * a * a) / std::sqrt(2 * kPi) * w,
              1e-6 * std::exp(-0.5 * a * a) * w);
  EXPECT_EQ(normal_interval_probability(2.0, 1.0), 0.0);
}

}  // namespace
}  // namespace cambench
