// Vector and state types shared by the whole project. SI units: metres, seconds, m/s.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cambench {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Position and velocity of one object in the Earth-centred inertial frame.
struct CartesianState {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();

  Vec6 as_vector() const {
    Vec6 x;
    x << position_m, velocity_mps;
    return x;
  }
  static CartesianState from_vector(const Vec6& x) { return {x.head<3>(), x.tail<3>()}; }
  bool is_finite() const { return position_m.allFinite() && velocity_mps.allFinite(); }
};

}  // namespace cambench
