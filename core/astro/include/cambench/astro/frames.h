// The RTN frame of an object (radial, transverse/along-track, normal), from its inertial r and v.
#pragma once

#include "cambench/base/types.h"

namespace cambench {

// Columns are the R, T, N unit vectors in inertial coordinates, so  v_inertial = M * v_rtn  and
// v_rtn = M^T * v_inertial. Throws std::invalid_argument when r and v are parallel or r is zero.
Mat3 rtn_basis(const Vec3& position_m, const Vec3& velocity_mps);

inline Vec3 rtn_to_inertial(const Vec3& vec_rtn, const CartesianState& frame_of) {
  return rtn_basis(frame_of.position_m, frame_of.velocity_mps) * vec_rtn;
}
inline Vec3 inertial_to_rtn(const Vec3& vec_inertial, const CartesianState& frame_of) {
  return rtn_basis(frame_of.position_m, frame_of.velocity_mps).transpose() * vec_inertial;
}
// The 6x6 rotation of a state vector (position, velocity) from RTN to inertial axes: rtn_basis twice
// on the diagonal.
inline Mat6 rtn_to_inertial_6x6(const CartesianState& frame_of) {
  const Mat3 m = rtn_basis(frame_of.position_m, frame_of.velocity_mps);
  Mat6 r = Mat6::Zero();
  r.topLeftCorner<3, 3>() = m;
  r.bottomRightCorner<3, 3>() = m;
  return r;
}
// A 3x3 covariance given in RTN, expressed in inertial axes (and back).
inline Mat3 covariance_rtn_to_inertial(const Mat3& cov_rtn, const CartesianState& frame_of) {
  const Mat3 m = rtn_basis(frame_of.position_m, frame_of.velocity_mps);
  return m * cov_rtn * m.transpose();
}

}  // namespace cambench
