// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels of the small fixed-size
// products below (Eigen/src/Core/arch/AVX512/PacketMath.h); the code is Eigen's, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "cambench/policies/final_pc_risk.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "cambench/astro/frames.h"

namespace cambench {

namespace {

// Levels t, r t, r^2 t, ...: half a decade apart.
const double kLevelRatio = std::sqrt(10.0);

// The whitened ellipse's largest semi-axis (1 / smallest sigma) taken by the boundary integral:
// errors at least a quarter of the disk's radius wide.
constexpr double kMaxSemiAxis = 4.0;
constexpr int kTablePoints = 256;
struct CircleTable {
  std::array<double, kTablePoints> cos{}, sin{};
  CircleTable() {
    for (int k = 0; k < kTablePoints; ++k) {
      cos[static_cast<std::size_t>(k)] = std::cos(2.0 * std::numbers::pi * k / kTablePoints);
      sin[static_cast<std::size_t>(k)] = std::sin(2.0 * std::numbers::pi * k / kTablePoints);
    }
  }
};
const CircleTable kCircle;

// P(|u| <= 1) for u ~ N(m, diag(sx^2, sy^2)). Whitened (z = (u - m) / sigma), the disk is an
// ellipse D and z a standard normal, whose mass in D is a line integral over D's boundary in polar
// angle about the mean, P = (1 / 2 pi) \oint (1 - exp(-r^2 / 2)) d theta (the radial part is
// closed-form). Parametrised by the ellipse's own angle psi the integrand is smooth and periodic,
// so the trapezoidal rule converges geometrically: within 1e-6 relative of pc_circle's adaptive
// quadrature over 20,000 random planes (FinalPcRiskTest.PolarMassMatchesTheAdaptiveDiskIntegral), at
// a fraction of its cost for the thousand evaluations a planning decision asks. Errors narrower than
// a quarter of the disk's radius go to pc_circle.
double mass_in_unit_disk(const Eigen::Vector2d& m, const Eigen::Vector2d& sigma) {
  const double a = 1.0 / sigma.x(), b = 1.0 / sigma.y();  // the ellipse's semi-axes
  const auto adaptive = [&] {
    EncounterPlane plane;
    plane.miss_x_m = m.x();
    plane.miss_y_m = m.y();
    plane.cov_xx_m2 = sigma.x() * sigma.x();
    plane.cov_yy_m2 = sigma.y() * sigma.y();
    plane.hbr_m = 1.0;
    return pc_circle(plane).pc;
  };
  // An error much narrower than the disk: the boundary's few relevant points would need many more
  // nodes; the adaptive quadrature resolves them.
  if (!(std::max(a, b) <= kMaxSemiAxis)) return adaptive();
  const double cx = -m.x() / sigma.x(), cy = -m.y() / sigma.y();  // and centre, the mean at 0
  const bool inside = (cx / a) * (cx / a) + (cy / b) * (cy / b) < 1.0;
  // Beyond 40 sigma of the mean the mass is below what a double holds.
  const double centre_distance = std::hypot(cx, cy);
  if (!inside && centre_distance - std::max(a, b) > 40.0) return 0.0;
  // Two forms of the same integral: (1 - exp(-r^2 / 2)) d theta has no singularity where the
  // boundary passes near the mean (the 1 / r^2 of d theta cancels), but for a far ellipse it is a
  // difference of terms near 1; exp(-r^2 / 2) d theta has no cancellation there, and there the
  // boundary is far from the mean. The first serves unless the boundary stays 2 sigma away.
  // Nodes: the integrand's features are about 1 / (semi-axis * max(1, r)) wide in psi, r the
  // boundary's distance from the mean (the tail's Gaussian narrows along a far boundary): 32 per unit
  // of that (64, 128 or 256), from one table of 256; past 256 (features above 8) the adaptive
  // quadrature takes over.
  double nearest_r2 = std::numeric_limits<double>::infinity();
  if (!inside) {
    for (int k = 0; k < kTablePoints; ++k) {
      const double zx = cx + a * kCircle.cos[static_cast<std::size_t>(k)],
                   zy = cy + b * kCircle.sin[static_cast<std::size_t>(k)];
      nearest_r2 = std::min(nearest_r2, zx * zx + zy * zy);
    }
  }
  const double features = std::max(a, b) * (inside ? 1.0 : std::max(1.0, 0.5 * std::sqrt(nearest_r2)));
  if (!inside && nearest_r2 > 81.0) return 0.0;  // the boundary beyond 9 sigma: below 3e-18
  if (features > 2.0 * kMaxSemiAxis) return adaptive();
  const int stride = features <= 2.0 ? 4 : features <= 4.0 ? 2 : 1;  // 64, 128 or 256 nodes, evenly spaced
  const int points = kTablePoints / stride;
  const bool smooth_form = inside || nearest_r2 < 4.0;
  double sum = 0.0;
  for (int k = 0; k < kTablePoints; k += stride) {
    const double cp = kCircle.cos[static_cast<std::size_t>(k)], sp = kCircle.sin[static_cast<std::size_t>(k)];
    const double zx = cx + a * cp, zy = cy + b * sp;  // the boundary point
    const double r2 = zx * zx + zy * zy;
    const double cross = zx * b * cp + zy * a * sp;  // z x dz/dpsi = |z|^2 d theta / d psi
    if (smooth_form)
      sum += r2 > 1e-300 ? -std::expm1(-0.5 * r2) / r2 * cross : 0.5 * cross;
    else
      sum -= std::exp(-0.5 * r2) / r2 * cross;
  }
  const double p = sum / points;
  return std::clamp(p, 0.0, 1.0);
}

// Along a principal axis the final Pc falls monotonically from its direct-hit value (a Gaussian
// smoothing of a disk) and its logarithm almost linearly in r^2: the distance at which it falls to
// `level`, by regula falsi (Illinois) on u = r^2 from the Gaussian's own estimate, to a millimetre.
template <typename PcAt>
double distance_to_level(const PcAt& pc_at, double direct_hit_pc, double level, double variance) {
  const auto h = [&](double u) { return std::log(std::max(pc_at(std::sqrt(u)), 1e-300)) - std::log(level); };
  double u_low = 0.0, h_low = std::log(direct_hit_pc) - std::log(level);
  double u_high = std::max(2.0 * variance * h_low, 1e-6), h_high = h(u_high);
  for (int k = 0; k < 60 && h_high > 0.0; ++k) {
    u_low = u_high;
    h_low = h_high;
    u_high *= 2.0;
    h_high = h(u_high);
  }
  int side = 0;
  double root = 0.5 * (u_low + u_high);
  for (int k = 0; k < 60 && std::sqrt(u_high) - std::sqrt(u_low) > 1e-3; ++k) {
    const double u = (u_low * h_high - u_high * h_low) / (h_high - h_low);
    const double hu = h(u);
    root = u;
    if (std::abs(hu) < 1e-9) break;  // the level to a part in a billion
    if (hu > 0.0) {
      u_low = u;
      h_low = hu;
      if (side == 1) h_high *= 0.5;
      side = 1;
    } else {
      u_high = u;
      h_high = hu;
      if (side == -1) h_low *= 0.5;
      side = -1;
    }
  }
  return std::sqrt(std::clamp(root, u_low, u_high));
}

}  // namespace

double gaussian_mass_in_unit_disk(const Eigen::Vector2d& mean, const Eigen::Vector2d& sigma) {
  return mass_in_unit_disk(mean, sigma);
}

FinalPcRisk::FinalPcRisk(const PredictedConjunction& c, const EnvironmentOptions& o, double threshold)
    : threshold_(threshold), pc_model_(o.pc) {
  levels_complete_ = true;  // until there is a first level to go on from
  if (!o.noise || !c.found || !(threshold > 0.0)) return;
  Encounter error;
  try {
    error = encounter_from_states(c.protected_at_tca, c.cov_protected_m2, c.debris_at_tca, c.cov_debris_m2,
                                  c.hbr_m);
  } catch (const std::invalid_argument&) {
    return;  // no relative velocity: no encounter plane
  }
  if (error.covariance_status == PcStatus::kInvalid) return;
  plane_axes_ = error.axes.topRows<2>();
  relative_position_m_ = c.debris_at_tca.position_m - c.protected_at_tca.position_m;
  protected_at_tca_ = c.protected_at_tca;
  debris_at_tca_ = c.debris_at_tca;
  radius_protected_m_ = c.radius_protected_m;
  radius_debris_m_ = c.radius_debris_m;
  hbr_m_ = c.hbr_m;

  // What the episode will score the encounter with at TCA; with chen-bai its fixed sigmas only
  // orient the danger ellipse, the Pc itself being chen-bai's.
  const EnvironmentOptions::TcaCovariances final = o.covariances_at_tca(c.protected_at_tca, c.debris_at_tca);
  final_protected_m2_ = final.protected_m2;
  final_debris_m2_ = final.debris_m2;
  const Eigen::Matrix2d final_plane =
      plane_axes_ * (final.protected_m2 + final.debris_m2) * plane_axes_.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> principal(final_plane);
  final_axes_ = principal.eigenvectors();
  final_variances_m2_ = principal.eigenvalues();
  error_plane_m2_ = Eigen::Matrix2d{{error.plane.cov_xx_m2, error.plane.cov_xy_m2},
                                    {error.plane.cov_xy_m2, error.plane.cov_yy_m2}};

  direct_hit_pc_ = final_pc(0, 0.0);
  if (!(direct_hit_pc_ > threshold)) return;  // even a direct hit scores at most the threshold
  levels_complete_ = false;
  active_ = add_level();
}

double FinalPcRisk::final_pc(int axis, double r_m) const {
  CartesianState debris = debris_at_tca_;
  debris.position_m = protected_at_tca_.position_m + r_m * (plane_axes_.transpose() * final_axes_.col(axis));
  return pc_model_
      .evaluate(protected_at_tca_, final_protected_m2_, radius_protected_m_, debris, final_debris_m2_,
                radius_debris_m_, hbr_m_)
      .pc;
}

bool FinalPcRisk::add_level() const {
  if (levels_complete_) return false;
  // Levels t, r t, r^2 t, ... below the direct hit's Pc (at most 32).
  const double pc = levels_.empty() ? threshold_ : levels_.back().pc * kLevelRatio;
  if (!(pc < direct_hit_pc_ && levels_.size() < 32)) {
    levels_complete_ = true;
    return false;
  }
  Level l;
  l.pc = pc;
  for (int axis = 0; axis < 2; ++axis) {
    const double variance = std::max(final_variances_m2_[axis], 1e-12);
    const auto pc_at = [&](double r_m) { return final_pc(axis, r_m); };
    l.semi_axes_m[axis] = distance_to_level(pc_at, direct_hit_pc_, pc, variance);
  }
  if (!(l.semi_axes_m.minCoeff() > 0.0)) {
    levels_complete_ = true;
    return false;
  }
  l.to_unit_disk = l.semi_axes_m.cwiseInverse().asDiagonal() * final_axes_.transpose();
  l.error_in_disk = l.to_unit_disk * error_plane_m2_ * l.to_unit_disk.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> error_axes(l.error_in_disk);
  l.to_error_axes = error_axes.eigenvectors().transpose();
  l.error_sigma = error_axes.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  levels_.push_back(l);
  return true;
}

bool FinalPcRisk::has_level(int k) const {
  while (static_cast<int>(levels_.size()) <= k) {
    if (!add_level()) return false;
  }
  return true;
}

const FinalPcRisk::Level& FinalPcRisk::level_at(int k) const {
  if (k < 0 || !has_level(k)) throw std::out_of_range("FinalPcRisk: no level " + std::to_string(k));
  return levels_[static_cast<std::size_t>(k)];
}

int FinalPcRisk::level_count() const {
  while (add_level()) {
  }
  return static_cast<int>(levels_.size());
}

double FinalPcRisk::exceedance(const Vec3& shift_m, int level) const {
  if (!active_) return 0.0;
  const Level& l = level_at(level);
  // Where the truth is expected in the plane, in the coordinates where the danger region is the unit disk.
  const Eigen::Vector2d miss = l.to_unit_disk * (plane_axes_ * (relative_position_m_ - shift_m));
  const double p = mass_in_unit_disk(l.to_error_axes * miss, l.error_sigma);
  return std::isfinite(p) ? std::clamp(p, 0.0, 1.0) : 1.0;
}

double FinalPcRisk::expected_excess(const Vec3& shift_m) const {
  if (!active_) return 0.0;
  // E[(P - t)+] = integral over s from t to the direct hit's Pc of P(final Pc > s). Between two
  // levels the tail is taken as a power law through both (exact for a power-law tail, where the
  // trapezoidal rule overestimates a convex one by tens of per cent); the last interval, to the
  // direct hit's Pc where the tail ends, is a trapezoid.
  double p = exceedance(shift_m, 0);
  // The rest of the integral is at most p (Pc_hit - s): stop once that is negligible, against the
  // integral so far or against the reward (1e-9 of a threshold).
  const auto negligible = [&](double p_k, double s_k, double so_far) {
    return p_k * (direct_hit_pc_ - s_k) <= std::max(1e-4 * so_far, 1e-9 * threshold_);
  };
  if (negligible(p, level(0), 0.0)) return 0.0;
  double integral = 0.0;
  for (int k = 0; has_level(k) && p > 0.0; ++k) {
    const double s_low = level(k);
    if (k > 0 && negligible(p, s_low, integral)) break;
    if (!has_level(k + 1)) {
      integral += 0.5 * p * (direct_hit_pc_ - s_low);
      break;
    }
    const double s_high = level(k + 1), p_high = exceedance(shift_m, k + 1);
    const double ratio = s_high / s_low;
    if (p_high > 0.0) {
      const double one_minus_slope = 1.0 - std::log(p / p_high) / std::log(ratio);
      integral += std::abs(one_minus_slope) < 1e-9
                      ? p * s_low * std::log(ratio)
                      : p * s_low * (std::pow(ratio, one_minus_slope) - 1.0) / one_minus_slope;
    } else {
      integral += 0.5 * p * (s_high - s_low);
    }
    p = p_high;
  }
  return integral / threshold_;
}

}  // namespace cambench
