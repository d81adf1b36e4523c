// What makes a matrix a covariance, following CARA's practice (Hall et al. 2017, "Operational
// performance of collision probability with non-positive-definite covariances"): what cannot be one
// (a negative variance, a correlation outside [-1, 1]) is refused, a matrix that is one but for small
// negative eigenvalues is remediated by eigenvalue clipping, and every remediation is said.
#pragma once

#include <optional>
#include <string>

#include "cambench/base/types.h"

namespace cambench {

// A correlation may pass 1 by this much (values rounded for printing); beyond, the matrix is refused.
inline constexpr double kMaxCorrelationExcess = 1e-6;
// Eigenvalues below -this fraction of the largest one are a defect, not round-off, and get clipped.
inline constexpr double kNegativeEigenvalueRoundOff = 1e-10;
// ... up to this fraction: clipping is for matrices that are covariances but for rounding (a
// correlation of 1 + 1e-6 gives -5e-7). Beyond it the matrix is no covariance and is refused; CARA's
// own validation case 4 (-3.6 of the largest) is, case 3 (-9e-10) is remediated.
inline constexpr double kMaxClippedEigenvalueRatio = 1e-6;

// The first entry that no covariance can hold: a non-finite value, a negative variance (row == col) or
// a correlation C(i,j) / sqrt(C(i,i) C(j,j)) beyond 1 + kMaxCorrelationExcess in magnitude (also a
// non-zero C(i,j) beside a zero variance). Only the lower triangle is read.
struct CovarianceEntryProblem {
  int row = 0;
  int col = 0;
  std::string what;
};
std::optional<CovarianceEntryProblem> covariance_entry_problem(const Mat6& covariance);
std::optional<CovarianceEntryProblem> covariance_entry_problem(const Mat3& covariance);

// Smallest and largest eigenvalue of a symmetric matrix, computed on a scaled copy so that no
// intermediate product overflows (a variance of 1e308 m^2 still gives finite eigenvalues).
struct EigenvalueRange {
  double smallest = 0.0;
  double largest = 0.0;
  // smallest < -kNegativeEigenvalueRoundOff * max(largest, 0): not positive semi-definite beyond rounding
  bool negative_beyond_round_off() const;
  // largest > 0 and smallest >= -kMaxClippedEigenvalueRatio * largest
  bool remediable() const;
};
EigenvalueRange eigenvalue_range(const Mat6& symmetric);
EigenvalueRange eigenvalue_range(const Mat3& symmetric);

// CARA's eigenvalue clipping (CovRemEigValClip): the eigenvalues below `floor` raised to it, the
// eigenvectors kept. `clipped` says whether any was.
struct ClippedCovariance {
  Mat3 covariance = Mat3::Zero();
  bool clipped = false;
  EigenvalueRange before;
};
ClippedCovariance clip_eigenvalues(const Mat3& symmetric, double floor);

}  // namespace cambench
