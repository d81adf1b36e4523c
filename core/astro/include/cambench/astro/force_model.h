// Force models (design §5), composable from a spec string: `two-body`, `j2`, `zonal` (J2..J6),
// `zonal(degree=4)`, plus `drag` (piecewise exponential atmosphere) on top of any of them:
// `j2+drag(cd=2.2,area_to_mass=0.01)`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "cambench/astro/constants.h"
#include "cambench/base/types.h"

namespace cambench {

// Per-object ballistic properties used by `drag`.
struct DragProperties {
  double cd = 2.2;
  double area_to_mass_m2pkg = 0.01;
};

class ForceModel {
 public:
  // Point-mass gravity of the given constants.
  explicit ForceModel(Constants constants = default_constants(), int zonal_degree = 0, bool drag = false,
                      DragProperties default_drag = {});

  // Throws std::invalid_argument naming the bad term and listing the valid ones.
  static ForceModel parse(std::string_view spec, const Constants& constants = default_constants());
  static std::vector<std::string> term_names();  // two-body, j2, zonal, drag

  const Constants& constants() const { return constants_; }
  int zonal_degree() const { return zonal_degree_; }  // 0 = point mass, 2 = J2, ... 6
  bool has_drag() const { return drag_; }
  const DragProperties& default_drag() const { return default_drag_; }
  std::string spec() const;  // canonical spec string, for provenance

  // Acceleration (m/s^2) of an object at inertial r, v.
  Vec3 acceleration(const Vec3& position_m, const Vec3& velocity_mps, const DragProperties& drag) const;
  Vec3 acceleration(const Vec3& position_m, const Vec3& velocity_mps) const {
    return acceleration(position_m, velocity_mps, default_drag_);
  }
  // The acceleration and its exact partial derivatives (forward-mode automatic differentiation),
  // for the variational equations of the state-transition matrix.
  void acceleration_jacobian(const Vec3& position_m, const Vec3& velocity_mps, const DragProperties& drag,
                             Vec3* acceleration_mps2, Mat3* d_position, Mat3* d_velocity) const;

 private:
  Constants constants_;
  int zonal_degree_ = 0;
  bool drag_ = false;
  DragProperties default_drag_;
};

// Density (kg/m^3) of the piecewise exponential atmosphere (Vallado's table, 0..1000 km, continued
// with the last band above), for altitude above a spherical Earth.
double atmosphere_density_kgpm3(double altitude_m);

}  // namespace cambench
