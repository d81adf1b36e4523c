// GCC 12 reports a false -W(maybe-)uninitialized inside Eigen's AVX-512 kernels of the 6x6
// eigensolver below; the code is Eigen's (see policies/burn_evaluator.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"  // the same, as the sanitizer build reports it
#endif

#include "cambench/conjunction/covariance.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cambench/base/format.h"

namespace cambench {
namespace {

template <int N>
std::optional<CovarianceEntryProblem> entry_problem(const Eigen::Matrix<double, N, N>& c) {
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j <= i; ++j) {
      if (!std::isfinite(c(i, j))) return CovarianceEntryProblem{i, j, "not finite"};
    }
  }
  for (int i = 0; i < N; ++i) {
    if (c(i, i) < 0.0)
      return CovarianceEntryProblem{i, i, "a variance cannot be negative (" + format_double(c(i, i)) + ")"};
  }
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < i; ++j) {
      if (c(i, j) == 0.0) continue;
      // Divided one root at a time: the product of two variances may overflow.
      const double rho = c(i, j) / std::sqrt(c(i, i)) / std::sqrt(c(j, j));
      if (!(std::abs(rho) <= 1.0 + kMaxCorrelationExcess)) {
        return CovarianceEntryProblem{i, j,
                                      "gives a correlation of " + format_double(rho) +
                                          " with these variances; a covariance needs one within [-1, 1]"};
      }
    }
  }
  return std::nullopt;
}

template <int N>
EigenvalueRange range_of(const Eigen::Matrix<double, N, N>& symmetric) {
  const double scale = symmetric.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return {0.0, 0.0};
  const Eigen::Matrix<double, N, N> scaled = symmetric / scale;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> solver(scaled, Eigen::EigenvaluesOnly);
  return {scale * solver.eigenvalues()(0), scale * solver.eigenvalues()(N - 1)};
}

}  // namespace

bool EigenvalueRange::negative_beyond_round_off() const {
  return smallest < -kNegativeEigenvalueRoundOff * std::max(largest, 0.0) ||
         (smallest < 0.0 && !(largest > 0.0));
}

bool EigenvalueRange::remediable() const {
  return largest > 0.0 && smallest >= -kMaxClippedEigenvalueRatio * largest;
}

std::optional<CovarianceEntryProblem> covariance_entry_problem(const Mat6& covariance) {
  return entry_problem(covariance);
}
std::optional<CovarianceEntryProblem> covariance_entry_problem(const Mat3& covariance) {
  return entry_problem(covariance);
}

EigenvalueRange eigenvalue_range(const Mat6& symmetric) { return range_of(symmetric); }
EigenvalueRange eigenvalue_range(const Mat3& symmetric) { return range_of(symmetric); }

ClippedCovariance clip_eigenvalues(const Mat3& symmetric, double floor) {
  ClippedCovariance out;
  out.covariance = symmetric;
  const double scale = symmetric.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return out;
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(symmetric / scale);
  Vec3 values = scale * solver.eigenvalues();
  out.before = {values(0), values(2)};
  if (!(values(0) < floor)) return out;
  values = values.cwiseMax(floor);
  out.covariance = solver.eigenvectors() * values.asDiagonal() * solver.eigenvectors().transpose();
  out.clipped = true;
  return out;
}

}  // namespace cambench
