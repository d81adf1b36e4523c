// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels of the 3x3 Cholesky
// test below (in the sanitizer build); the code is Eigen's (see policies/burn_evaluator.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/conjunction/collision_probability.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cambench/base/format.h"
#include "cambench/base/random.h"
#include "cambench/base/spec_string.h"
#include "cambench/conjunction/covariance.h"
#include "quadrature.h"

namespace cambench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSqrt2 = std::numbers::sqrt2;
constexpr double kInvSqrt2Pi = 0.3989422804014326779399460599343819;

// Upper tail Q(t) = P(Z > t).
// pc_circle's relative tolerance.
constexpr double kCircleTolerance = 1e-13;

double upper_tail(double t) { return 0.5 * std::erfc(t / kSqrt2); }
double normal_density(double t) { return kInvSqrt2Pi * std::exp(-0.5 * t * t); }

PcResult invalid(const std::string& why) {
  PcResult r;
  r.message = why;
  return r;
}

// The plane's covariance in principal axes: sigma_u >= sigma_v, and the miss in those axes.
struct Principal {
  double u0, v0, sigma_u, sigma_v, hbr;
  PcStatus status = PcStatus::kOk;
  std::string message;
};

// Validates the plane and diagonalises its covariance. One that is not positive definite (a failed
// Cholesky pivot) has its eigenvalues below (kPlaneClipFactor * HBR)^2 raised to that, as CARA's
// Pc2D does; CARA retries larger factors when round-off in the rebuilt matrix fails the pivots
// again, which cannot happen here: the clipped eigenvalues are used directly.
bool to_principal(const EncounterPlane& p, Principal* out, PcResult* failure) {
  const double values[] = {p.miss_x_m, p.miss_y_m, p.cov_xx_m2, p.cov_xy_m2, p.cov_yy_m2, p.hbr_m};
  for (double v : values) {
    if (!std::isfinite(v)) {
      *failure = invalid("encounter plane has a non-finite value");
      return false;
    }
  }
  if (!(p.hbr_m > 0.0)) {
    *failure = invalid("hard-body radius must be positive, got " + format_double(p.hbr_m) + " m");
    return false;
  }
  // Scaled so that no product overflows: variances of 1e308 m^2 still give finite eigenvalues.
  const double scale = std::max({std::abs(p.cov_xx_m2), std::abs(p.cov_xy_m2), std::abs(p.cov_yy_m2)});
  if (!(scale > 0.0)) {
    *failure = invalid("covariance is zero");
    return false;
  }
  const double a = p.cov_xx_m2 / scale, b = p.cov_xy_m2 / scale, c = p.cov_yy_m2 / scale;
  const double mean = 0.5 * (a + c);
  const double radius = std::hypot(0.5 * (a - c), b);
  double major = scale * (mean + radius);
  if (!(major > 0.0)) {
    *failure = invalid("covariance has no positive eigenvalue (" + format_double(major) +
                       " m^2 is the largest): not remediable");
    return false;
  }
  // The minor eigenvalue from the determinant: mean - radius cancels for elongated covariances.
  double minor = scale * ((a * c - b * b) / (mean + radius));  // det / major, scaled back
  out->status = PcStatus::kOk;
  if (minor < -kMaxClippedEigenvalueRatio * major) {
    *failure =
        invalid("conjunction-plane covariance not positive definite (eigenvalues " + format_double(major) +
                ", " + format_double(minor) + " m^2): too far from a covariance to clip (more than " +
                format_double(kMaxClippedEigenvalueRatio) + " of the largest)");
    return false;
  }
  // Positive definite: both Cholesky pivots positive (CARA's test), and the determinant above its own
  // round-off, else the minor eigenvalue is noise (a variance of 1e308 m^2 rotated beside 100 m^2).
  const double det = a * c - b * b;
  const double det_round_off = 8.0 * std::numeric_limits<double>::epsilon() * (std::abs(a * c) + b * b);
  const bool positive_definite = a > 0.0 && c - b * (b / a) > 0.0 && det > det_round_off;
  if (!positive_definite) {
    const double clip_m2 = (kPlaneClipFactor * p.hbr_m) * (kPlaneClipFactor * p.hbr_m);
    std::ostringstream msg;
    msg << "conjunction-plane covariance not positive definite (eigenvalues " << format_double(major) << ", "
        << format_double(minor) << " m^2"
        << (std::abs(det) <= det_round_off ? ", the minor one lost to round-off" : "")
        << "): eigenvalues below (" << format_double(kPlaneClipFactor)
        << " HBR)^2 = " << format_double(clip_m2) << " m^2 set to it (CARA's eigenvalue clipping)";
    out->status = PcStatus::kCovarianceRepaired;
    out->message = msg.str();
    minor = clip_m2;
    major = std::max(major, clip_m2);
  }
  const double angle = 0.5 * std::atan2(2.0 * b, a - c);  // direction of the major axis
  const double cu = std::cos(angle), su = std::sin(angle);
  out->u0 = cu * p.miss_x_m + su * p.miss_y_m;
  out->v0 = -su * p.miss_x_m + cu * p.miss_y_m;
  out->sigma_u = std::sqrt(major);
  out->sigma_v = std::sqrt(minor);
  out->hbr = p.hbr_m;
  return true;
}

PcResult ok_result(double pc, const Principal& q) {
  PcResult r;
  r.pc = pc;
  r.status = q.status;
  r.message = q.message;
  return r;
}

// Square of half-side `half` aligned with the principal axes.
PcResult square(const EncounterPlane& plane, double half_side_over_hbr) {
  Principal q;
  PcResult failure;
  if (!to_principal(plane, &q, &failure)) return failure;
  const double h = half_side_over_hbr * q.hbr;
  const double pu = normal_interval_probability((-h - q.u0) / q.sigma_u, (h - q.u0) / q.sigma_u);
  const double pv = normal_interval_probability((-h - q.v0) / q.sigma_v, (h - q.v0) / q.sigma_v);
  return ok_result(pu * pv, q);
}

// P(Poisson(mu) >= m) without cancellation: a tail sum below the mean, 1 - head above it.
double poisson_upper_tail(int m, double mu) {
  if (m <= 0) return 1.0;
  if (mu == 0.0) return 0.0;
  const auto log_pmf = [mu](int k) { return -mu + k * std::log(mu) - std::lgamma(k + 1.0); };
  if (mu < m) {
    double term = std::exp(log_pmf(m)), sum = 0.0;
    for (int k = m; term > 1e-18 * sum || sum == 0.0; ++k) {
      sum += term;
      term *= mu / (k + 1.0);
      if (term == 0.0) break;
    }
    return sum;
  }
  double head = 0.0;
  for (int k = 0; k < m; ++k) head += std::exp(log_pmf(k));
  return std::max(0.0, 1.0 - head);
}

}  // namespace

EncounterPlane EncounterPlane::from_sigmas(double miss_x_m, double miss_y_m, double sigma_x_m,
                                           double sigma_y_m, double hbr_m) {
  return {miss_x_m, miss_y_m, sigma_x_m * sigma_x_m, 0.0, sigma_y_m * sigma_y_m, hbr_m};
}

double EncounterPlane::miss_m() const { return std::hypot(miss_x_m, miss_y_m); }

CombinedCovarianceCheck check_combined_covariance(const Mat3& combined) {
  CombinedCovarianceCheck check;
  check.covariance = combined;
  // Positive definite ones (every covariance the environment estimates) skip the eigensolver.
  if (combined.llt().info() == Eigen::Success) return check;
  const ClippedCovariance clipped = clip_eigenvalues(combined, 0.0);
  check.eigenvalues = clipped.before;
  if (!clipped.before.negative_beyond_round_off()) return check;
  const std::string what = "combined position covariance not positive semi-definite (eigenvalues " +
                           format_double(clipped.before.smallest) + " to " +
                           format_double(clipped.before.largest) + " m^2)";
  if (clipped.before.remediable()) {
    check.covariance = clipped.covariance;
    check.status = PcStatus::kCovarianceRepaired;
    check.message = what + ": negative ones clipped to 0";
  } else {
    check.status = PcStatus::kInvalid;
    check.message = what + ": too far from a covariance to clip (more than " +
                    format_double(kMaxClippedEigenvalueRatio) + " of the largest)";
  }
  return check;
}

Encounter encounter_from_states(const CartesianState& primary, const Mat3& cov_primary_m2,
                                const CartesianState& secondary, const Mat3& cov_secondary_m2, double hbr_m) {
  if (!primary.is_finite() || !secondary.is_finite() || !cov_primary_m2.allFinite() ||
      !cov_secondary_m2.allFinite()) {
    throw std::invalid_argument("encounter: states and covariances must be finite");
  }
  const Vec3 dr = secondary.position_m - primary.position_m;
  const Vec3 dv = secondary.velocity_mps - primary.velocity_mps;
  const double speed = dv.norm();
  if (!(speed > 0.0)) throw std::invalid_argument("encounter: zero relative velocity, no encounter plane");
  const Vec3 z = dv / speed;
  Vec3 x = dr - dr.dot(z) * z;
  // CARA's convention (Pc2D): the states are taken to be at TCA, so the whole separation |dr| is the
  // miss, laid along x. Off TCA by dt it differs from the projected miss by a factor
  // 1 / cos(angle(dr, plane)); the reference values of docs/reference.md are computed this way.
  if (x.norm() == 0.0) {
    // Zero miss: any direction normal to z will do; take the one closest to the primary's radial.
    x = primary.position_m - primary.position_m.dot(z) * z;
    if (x.norm() == 0.0) x = z.unitOrthogonal();
  }
  x.normalize();
  const Vec3 y = z.cross(x);
  Encounter e;
  e.axes.row(0) = x.transpose();
  e.axes.row(1) = y.transpose();
  e.axes.row(2) = z.transpose();
  e.relative_speed_mps = speed;
  const Mat3 sum = cov_primary_m2 + cov_secondary_m2;
  if (!sum.allFinite()) throw std::invalid_argument("encounter: the combined covariance overflows");
  CombinedCovarianceCheck check = check_combined_covariance(sum);
  const Mat3& combined = check.covariance;
  e.covariance_status = check.status;
  e.covariance_message = std::move(check.message);
  const Eigen::Matrix<double, 2, 3> plane_axes = e.axes.topRows<2>();
  // Projected on a scaled copy: the products of a rotation with variances near 1e308 m^2 overflow.
  const double scale = std::max(combined.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const Eigen::Matrix2d c = scale * (plane_axes * (combined / scale) * plane_axes.transpose());
  e.plane.miss_x_m = dr.norm();
  e.plane.miss_y_m = 0.0;
  e.plane.cov_xx_m2 = c(0, 0);
  e.plane.cov_xy_m2 = 0.5 * (c(0, 1) + c(1, 0));
  e.plane.cov_yy_m2 = c(1, 1);
  e.plane.hbr_m = hbr_m;
  return e;
}

std::string_view to_string(PcStatus status) {
  switch (status) {
    case PcStatus::kOk:
      return "ok";
    case PcStatus::kCovarianceRepaired:
      return "covariance-repaired";
    case PcStatus::kInvalid:
      return "invalid";
  }
  return "invalid";
}

constexpr int kSeriesTerms = 40;
// 1 / (2k+1)!, k = 0 .. kSeriesTerms - 1.
constexpr std::array<double, kSeriesTerms> kInverseOddFactorials = [] {
  std::array<double, kSeriesTerms> t{};
  long double factorial = 1.0L;
  for (int k = 0; k < kSeriesTerms; ++k) {
    if (k > 0) factorial *= (2.0L * k) * (2.0L * k + 1.0L);
    t[static_cast<std::size_t>(k)] = static_cast<double>(1.0L / factorial);
  }
  return t;
}();

double normal_interval_probability(double a, double b) {
  if (!(b > a)) return 0.0;
  const double width = b - a;
  const double scale = std::max({1.0, std::abs(a), std::abs(b)});
  // A short interval (the density changes by less than e^0.5 across it), where a difference of tail
  // probabilities would cancel: the Taylor series of the density about the midpoint m,
  //   int_{m-h}^{m+h} phi = 2 phi(m) sum_k He_2k(m) h^(2k+1) / (2k+1)!,  He the Hermite polynomials.
  if (width * scale < 0.5) {
    const double m = 0.5 * (a + b), h = 0.5 * width;
    double he_prev = 1.0, he = m;  // He_0, He_1
    double sum = h, power = h;
    const double h2 = h * h;
    for (int k = 1; k < kSeriesTerms; ++k) {
      // He_{2k} from He_{2k-2}, He_{2k-1}: He_{n+1} = m He_n - n He_{n-1}.
      const double he_even = m * he - (2 * k - 1) * he_prev;
      const double he_odd = m * he_even - (2 * k) * he;
      power *= h2;
      // A table of 1 / (2k+1)! keeps the division off the loop's chain (circle's hot spot).
      const double term = he_even * power * kInverseOddFactorials[k];
      sum += term;
      he_prev = he_even;
      he = he_odd;
      if (std::abs(term) <= 1e-17 * std::abs(sum)) break;
    }
    return 2.0 * normal_density(m) * sum;
  }
  if (a >= 0.0) return upper_tail(a) - upper_tail(b);
  if (b <= 0.0) return upper_tail(-b) - upper_tail(-a);
  return 1.0 - upper_tail(-a) - upper_tail(b);
}

namespace {

// sin and cos at the nodes of the 15-point rules on [-pi/2, 0] and [0, pi/2] (centre first), for
// pc_circle's common case.
struct HalfRangeTrig {
  double sin[2][15], cos[2][15];
};

const HalfRangeTrig& half_range_trig() {
  static const HalfRangeTrig trig = [] {
    HalfRangeTrig t;
    const double ends[2][2] = {{-kPi / 2, 0.0}, {0.0, kPi / 2}};
    for (int side = 0; side < 2; ++side) {
      double theta[15];
      double left[7], right[7];
      detail::gauss_kronrod_15_nodes(ends[side][0], ends[side][1], &theta[0], left, right);
      for (int j = 0; j < 7; ++j) {
        theta[1 + j] = left[j];
        theta[8 + j] = right[j];
      }
      for (int j = 0; j < 15; ++j) {
        t.sin[side][j] = std::sin(theta[j]);
        t.cos[side][j] = std::cos(theta[j]);
      }
    }
    return t;
  }();
  return trig;
}

}  // namespace

PcResult pc_circle(const EncounterPlane& plane) {
  Principal q;
  PcResult failure;
  if (!to_principal(plane, &q, &failure)) return failure;
  const double R = q.hbr;
  // Chords of the disk at u = R sin(theta): the substitution removes the square-root end points.
  const auto chord = [&q, R](double sin_theta, double cos_theta) {
    const double u = R * sin_theta;
    const double h = R * cos_theta;
    if (!(h > 0.0)) return 0.0;
    const double outer = normal_density((u - q.u0) / q.sigma_u) / q.sigma_u;
    if (outer == 0.0) return 0.0;
    return h * outer * normal_interval_probability((-h - q.v0) / q.sigma_v, (h - q.v0) / q.sigma_v);
  };
  const auto integrand = [&chord](double theta) { return chord(std::sin(theta), std::cos(theta)); };
  // The common case, a disk within both sigmas: the first pass below is one rule on each half, at
  // nodes whose sines and cosines are the same every time (computed once: they were a fifth of the
  // work). Same values, same sums: the same result wherever this pass meets the tolerance.
  if (!(q.sigma_v < R)) {
    const HalfRangeTrig& trig = half_range_trig();
    double value = 0.0, error = 0.0;
    for (int side = 0; side < 2; ++side) {
      double left[7], right[7];
      for (int j = 0; j < 7; ++j) {
        left[j] = chord(trig.sin[side][1 + j], trig.cos[side][1 + j]);
        right[j] = chord(trig.sin[side][8 + j], trig.cos[side][8 + j]);
      }
      const detail::QuadratureResult piece = detail::gauss_kronrod_15_from_values(
          chord(trig.sin[side][0], trig.cos[side][0]), left, right, 0.5 * (kPi / 2));
      value += piece.value;
      error += piece.error;
    }
    if (error <= kCircleTolerance * std::abs(value) || error == 0.0)
      return ok_result(std::clamp(value, 0.0, 1.0), q);
  }
  // Break points where the integrand changes character: the centre (two rules over the halves meet the
  // tolerance for a smooth integrand in 30 evaluations, one rule then needs 45), the outer Gaussian's
  // peak and shoulders when it is narrower than the disk, and the chords where the inner probability
  // switches when the minor axis is.
  std::vector<double> breaks = {0.0};
  const auto theta_of = [R](double u) { return std::asin(std::clamp(u / R, -1.0, 1.0)); };
  if (q.sigma_u < R) {
    // A ladder out to 15 sigma: the rule's nodes never sit on an interval's ends, so each band of the
    // Gaussian must have an interval of its own (beyond 15 sigma lies 1e-50 of its mass).
    for (double k : {-15.0, -10.0, -6.0, -3.0, -1.0, 0.0, 1.0, 3.0, 6.0, 10.0, 15.0}) {
      breaks.push_back(theta_of(q.u0 + k * q.sigma_u));
    }
  }
  if (q.sigma_v < R) {
    // A disk beyond a narrow minor axis puts all the probability on the longest chords, near
    // theta = 0, in a peak that may fall between the rule's nodes: a ladder of break points finds it.
    for (int decade = 1; decade <= 8; ++decade) {
      const double t = std::pow(10.0, -decade);
      breaks.push_back(t);
      breaks.push_back(-t);
    }
  }
  if (q.sigma_v < R && std::abs(q.v0) < R) {
    const double edge = std::acos(std::abs(q.v0) / R);
    breaks.push_back(edge);
    breaks.push_back(-edge);
  }
  const detail::QuadratureResult r =
      detail::integrate_adaptive(integrand, -kPi / 2, kPi / 2, breaks, kCircleTolerance);
  PcResult out = ok_result(std::clamp(r.value, 0.0, 1.0), q);
  if (!r.converged) {
    out.message += (out.message.empty() ? "" : "; ") +
                   std::string("quadrature did not reach its tolerance (error ") + format_double(r.error) +
                   ")";
  }
  return out;
}

PcResult pc_square_circumscribing(const EncounterPlane& plane) { return square(plane, 1.0); }
PcResult pc_square_equal_area(const EncounterPlane& plane) { return square(plane, 0.5 * std::sqrt(kPi)); }

PcResult pc_chan(const EncounterPlane& plane) {
  Principal q;
  PcResult failure;
  if (!to_principal(plane, &q, &failure)) return failure;
  // Scaled to unit variance, the disk becomes an ellipse of area pi R^2 / (sigma_u sigma_v); Chan uses
  // the circle of that area, radius^2 = u. Then Pc = sum_m Pois(m; v/2) P(Pois(u/2) >= m + 1).
  // Outside its validity the equal-area circle misstates Pc: by 3 % at R = 0.3 sigma_min, 10-30 % at
  // R = sigma_min, and to any extent for R >> sigma_min (1 instead of 0.003 for an aspect ratio of 1e10).
  // It is exact for an isotropic covariance. Refused there rather than reported as ok.
  const bool isotropic = q.sigma_u <= q.sigma_v * (1.0 + 1e-9);
  if (!isotropic && q.hbr > kChanMaxHbrOverSigma * q.sigma_v) {
    return invalid("outside its validity (R = " + format_double(q.hbr / q.sigma_v) +
                   " sigma_min; Chan's series holds for R <= " + format_double(kChanMaxHbrOverSigma) +
                   " sigma_min or an isotropic covariance): use circle");
  }
  const double u = q.hbr * q.hbr / (q.sigma_u * q.sigma_v);
  const double v = (q.u0 / q.sigma_u) * (q.u0 / q.sigma_u) + (q.v0 / q.sigma_v) * (q.v0 / q.sigma_v);
  const double lambda = 0.5 * v, mu = 0.5 * u;
  // Bounded work: the tail sums cost O(m) each once mu > m, and the series runs to m ~ lambda.
  if (mu > 1e4) return invalid("R is more than 141 sigma (the series would not end): use circle");
  // In the scaled plane the disk lies beyond sqrt(v) - sqrt(u) sigma of the centre: past 38.6 sigma
  // Pc is below the smallest double.
  if (!std::isfinite(v) ||
      (std::sqrt(v) > std::sqrt(u) && 0.5 * std::pow(std::sqrt(v) - std::sqrt(u), 2) > 745.0))
    return ok_result(0.0, q);
  double sum = 0.0;
  for (int m = 0; m < 100000; ++m) {
    const double weight = lambda == 0.0 ? (m == 0 ? 1.0 : 0.0)
                                        : std::exp(-lambda + m * std::log(lambda) - std::lgamma(m + 1.0));
    const double term = weight * poisson_upper_tail(m + 1, mu);
    sum += term;
    if (m > lambda && term <= 1e-17 * sum) break;
    if (m > lambda && sum == 0.0 && weight < 1e-300) break;
  }
  return ok_result(std::min(sum, 1.0), q);
}

bool MonteCarloOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (samples < 1 || samples > kMaxMonteCarloSamples) return fail("samples: must be in [1, 1e10]");
  if (!(confidence > 0.0 && confidence < 1.0)) return fail("confidence: must be in (0, 1)");
  return true;
}

PcResult pc_monte_carlo(const EncounterPlane& plane, const MonteCarloOptions& options) {
  Principal q;
  PcResult failure;
  if (!to_principal(plane, &q, &failure)) return failure;
  if (std::string why; !options.IsValid(&why)) return invalid("monte-carlo: " + why);
  Random rng(options.seed);
  const double r2 = q.hbr * q.hbr;
  std::int64_t hits = 0;
  for (std::int64_t k = 0; k < options.samples; ++k) {
    const double du = q.u0 + q.sigma_u * rng.normal();
    const double dv = q.v0 + q.sigma_v * rng.normal();
    if (du * du + dv * dv <= r2) ++hits;
  }
  const double n = static_cast<double>(options.samples);
  const double p = static_cast<double>(hits) / n;
  // Wilson score interval; z from the two-sided confidence by bisection on erfc.
  const double alpha = 1.0 - options.confidence;
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / kSqrt2) > alpha ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double spread = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  PcResult r = ok_result(p, q);
  r.interval_low = std::max(0.0, centre - spread);
  r.interval_high = std::min(1.0, centre + spread);
  r.samples = options.samples;
  return r;
}

PcResult pc_chen_bai(const CartesianState& primary, const Vec3& s1, double radius1,
                     const CartesianState& secondary, const Vec3& s2, double radius2) {
  if (!primary.is_finite() || !secondary.is_finite() || !s1.allFinite() || !s2.allFinite() ||
      !std::isfinite(radius1) || !std::isfinite(radius2)) {
    return invalid("chen-bai: non-finite input");
  }
  // Space Navigator guards every zero denominator with 1e-6 (so identical states give P = 1).
  const auto guarded = [](double x) { return x == 0.0 ? x + 1e-6 : x; };
  const Vec3& v1 = primary.velocity_mps;
  const Vec3& v2 = secondary.velocity_mps;
  const Vec3 dr = secondary.position_m - primary.position_m;
  const double v1n = v1.norm(), v2n = v2.norm();
  if (!(v1n > 0.0)) return invalid("chen-bai: the primary's speed is zero");
  const double nu = v2n / v1n;
  // cos and sin of the angle between the velocities, without trigonometric calls.
  const double speeds = v1n * v2n;
  const double cos_psi = v1.dot(v2) / speeds, sin_psi = v1.cross(v2).norm() / speeds;
  const double d = guarded(v1n * v2n * sin_psi * sin_psi);
  const double t1 = (nu * dr.dot(v1) - cos_psi * dr.dot(v2)) / d;
  const double t2 = (cos_psi * dr.dot(v1) - dr.dot(v2) / nu) / d;
  const double k = guarded(1.0 + nu * nu - 2.0 * nu * cos_psi);
  const double mu_x = (dr + v2 * t2 - v1 * t1).norm();
  const double mu_y = v2n * sin_psi * std::abs(t2 - t1) / std::sqrt(k);
  const double sx2 = guarded(s1.x() * s1.x() + s2.x() * s2.x());
  const double sy2 =
      guarded((std::pow(s1.y() * nu * sin_psi, 2) + std::pow((1.0 - nu * cos_psi) * s1.z(), 2) +
               std::pow(s2.y() * sin_psi, 2) + std::pow((nu - cos_psi) * s2.z(), 2)) /
              k);
  const double radius = radius1 + radius2;
  const double pc = std::exp(-0.5 * (mu_x * mu_x / sx2 + mu_y * mu_y / sy2)) *
                    -std::expm1(-radius * radius / (2.0 * std::sqrt(sx2) * std::sqrt(sy2)));
  PcResult r;
  r.pc = pc;
  r.status = PcStatus::kOk;
  return r;
}

double combine_probabilities(std::span<const double> probabilities) {
  double log_miss = 0.0;
  for (double p : probabilities) {
    if (p >= 1.0) return 1.0;
    log_miss += std::log1p(-p);
  }
  return 0.0 - std::expm1(log_miss);  // 0 - 0 is +0: no conjunction prints as 0, not -0
}

std::string_view to_string(PcMethod method) {
  switch (method) {
    case PcMethod::kCircle:
      return "circle";
    case PcMethod::kSquareEqualArea:
      return "square-equal-area";
    case PcMethod::kSquareCircumscribing:
      return "square-circumscribing";
    case PcMethod::kChan:
      return "chan";
    case PcMethod::kMonteCarlo:
      return "monte-carlo";
    case PcMethod::kChenBai:
      return "chen-bai";
  }
  return "unknown";
}

std::vector<std::string> pc_method_names(bool episodes_only) {
  std::vector<std::string> names;
  for (PcMethod m : kPcMethods) {
    if (!episodes_only || usable_in_episodes(m)) names.emplace_back(to_string(m));
  }
  return names;
}

PcMethod pc_method_by_name(std::string_view name) {
  for (PcMethod m : kPcMethods) {
    if (to_string(m) == name) return m;
  }
  throw std::invalid_argument("unknown Pc method " + quoted_value(name) +
                              " (valid: " + join_names(pc_method_names()) + ")");
}

bool usable_in_episodes(PcMethod method) { return method != PcMethod::kMonteCarlo; }

PcResult evaluate_pc(PcMethod method, const EncounterPlane& plane, const ChenBaiInput* chen_bai,
                     const MonteCarloOptions& monte_carlo) {
  switch (method) {
    case PcMethod::kCircle:
      return pc_circle(plane);
    case PcMethod::kSquareEqualArea:
      return pc_square_equal_area(plane);
    case PcMethod::kSquareCircumscribing:
      return pc_square_circumscribing(plane);
    case PcMethod::kChan:
      return pc_chan(plane);
    case PcMethod::kMonteCarlo:
      return pc_monte_carlo(plane, monte_carlo);
    case PcMethod::kChenBai:
      if (!chen_bai) return invalid("chen-bai needs both objects' states, sigmas and radii");
      return pc_chen_bai(chen_bai->primary, chen_bai->sigma_primary_ntw_m, chen_bai->radius_primary_m,
                         chen_bai->secondary, chen_bai->sigma_secondary_ntw_m, chen_bai->radius_secondary_m);
  }
  return invalid("unknown Pc method");
}

PcResult evaluate_pc(PcMethod method, const Encounter& encounter, const ChenBaiInput* chen_bai,
                     const MonteCarloOptions& monte_carlo) {
  // chen-bai takes per-object sigmas, not the combined matrix: the check does not concern it.
  if (encounter.covariance_status == PcStatus::kInvalid && method != PcMethod::kChenBai)
    return invalid(encounter.covariance_message);
  PcResult r = evaluate_pc(method, encounter.plane, chen_bai, monte_carlo);
  if (encounter.covariance_status == PcStatus::kOk || method == PcMethod::kChenBai ||
      r.status == PcStatus::kInvalid)
    return r;
  r.status = PcStatus::kCovarianceRepaired;
  r.message =
      r.message.empty() ? encounter.covariance_message : encounter.covariance_message + "; " + r.message;
  return r;
}

}  // namespace cambench
