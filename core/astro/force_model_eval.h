// Private: the force-model arithmetic, templated on the scalar so that one code path gives both the
// acceleration (double) and its Jacobian (Eigen's forward-mode AutoDiffScalar).
#pragma once

#include <cmath>

#include "cambench/astro/force_model.h"

namespace cambench::detail {

inline double scalar_value(double x) { return x; }
template <class T>
double scalar_value(const T& x) {
  return x.value();
}

struct AtmosphereBand {
  double base_altitude_m, density_kgpm3, scale_height_m;
};
// Vallado, Fundamentals of Astrodynamics and Applications, exponential atmosphere table.
inline constexpr AtmosphereBand kAtmosphere[] = {
    {0e3, 1.225, 7.249e3},         {25e3, 3.899e-2, 6.349e3},    {30e3, 1.774e-2, 6.682e3},
    {40e3, 3.972e-3, 7.554e3},     {50e3, 1.057e-3, 8.382e3},    {60e3, 3.206e-4, 7.714e3},
    {70e3, 8.770e-5, 6.549e3},     {80e3, 1.905e-5, 5.799e3},    {90e3, 3.396e-6, 5.382e3},
    {100e3, 5.297e-7, 5.877e3},    {110e3, 9.661e-8, 7.263e3},   {120e3, 2.438e-8, 9.473e3},
    {130e3, 8.484e-9, 12.636e3},   {140e3, 3.845e-9, 16.149e3},  {150e3, 2.070e-9, 22.523e3},
    {180e3, 5.464e-10, 29.740e3},  {200e3, 2.789e-10, 37.105e3}, {250e3, 7.248e-11, 45.546e3},
    {300e3, 2.418e-11, 53.628e3},  {350e3, 9.518e-12, 53.298e3}, {400e3, 3.725e-12, 58.515e3},
    {450e3, 1.585e-12, 60.828e3},  {500e3, 6.967e-13, 63.822e3}, {600e3, 1.454e-13, 71.835e3},
    {700e3, 3.614e-14, 88.667e3},  {800e3, 1.170e-14, 124.64e3}, {900e3, 5.245e-15, 181.05e3},
    {1000e3, 3.019e-15, 268.00e3},
};

inline const AtmosphereBand& atmosphere_band(double altitude_m) {
  constexpr int n = sizeof(kAtmosphere) / sizeof(kAtmosphere[0]);
  int k = n - 1;
  while (k > 0 && altitude_m < kAtmosphere[k].base_altitude_m) --k;
  return kAtmosphere[k];
}

// Zonal gravity to degree `degree` (0 or 1: point mass). With s = z/r and Legendre P_n,
//   a = -mu/r^2 r_hat + sum_n mu J_n (R/r)^n / r^2 [((n+1) P_n(s) + s P_n'(s)) r_hat - P_n'(s) z_hat],
// the gradient of U = mu/r (1 - sum_n J_n (R/r)^n P_n(s)).
template <class T>
Eigen::Matrix<T, 3, 1> gravity(const Constants& c, int degree, const Eigen::Matrix<T, 3, 1>& r) {
  using std::sqrt;
  const T rn = sqrt(r.squaredNorm());
  const T inv_r = T(1.0) / rn;
  const Eigen::Matrix<T, 3, 1> r_hat = r * inv_r;
  const T mu_over_r2 = c.mu_m3ps2 * inv_r * inv_r;
  Eigen::Matrix<T, 3, 1> a = -mu_over_r2 * r_hat;
  if (degree < 2) return a;
  const T s = T(r_hat.z());  // NOLINT(performance-unnecessary-copy-initialization): a value, not a view
  const T rho = c.radius_m * inv_r;
  T p_prev = T(1.0), p = s;         // P_0, P_1
  T dp_prev = T(0.0), dp = T(1.0);  // P_0', P_1'
  T rho_n = rho;
  T radial = T(0.0), axial = T(0.0);
  for (int n = 1; n < degree; ++n) {
    const T p_next = (double(2 * n + 1) * s * p - double(n) * p_prev) / double(n + 1);
    const T dp_next = dp_prev + double(2 * n + 1) * p;
    p_prev = p;
    p = p_next;
    dp_prev = dp;
    dp = dp_next;
    rho_n = rho_n * rho;
    const int m = n + 1;
    const double jm = c.zonal[static_cast<std::size_t>(m)];
    radial = radial + jm * rho_n * (double(m + 1) * p + s * dp);
    axial = axial + jm * rho_n * dp;
  }
  a += mu_over_r2 * radial * r_hat;
  a.z() -= mu_over_r2 * axial;
  return a;
}

// Drag in an atmosphere co-rotating with the Earth: a = -1/2 Cd A/m rho |v_rel| v_rel.
template <class T>
Eigen::Matrix<T, 3, 1> drag(const Constants& c, const DragProperties& p, const Eigen::Matrix<T, 3, 1>& r,
                            const Eigen::Matrix<T, 3, 1>& v) {
  using std::exp;
  using std::sqrt;
  const T altitude = sqrt(r.squaredNorm()) - c.radius_m;
  const AtmosphereBand& band = atmosphere_band(scalar_value(altitude));
  const T density = band.density_kgpm3 * exp(-(altitude - band.base_altitude_m) / band.scale_height_m);
  Eigen::Matrix<T, 3, 1> v_rel = v;
  v_rel.x() += c.rotation_radps * r.y();
  v_rel.y() -= c.rotation_radps * r.x();
  const T speed = sqrt(v_rel.squaredNorm());
  return (-0.5 * p.cd * p.area_to_mass_m2pkg) * density * speed * v_rel;
}

template <class T>
Eigen::Matrix<T, 3, 1> total_acceleration(const ForceModel& model, const DragProperties& p,
                                          const Eigen::Matrix<T, 3, 1>& r, const Eigen::Matrix<T, 3, 1>& v) {
  Eigen::Matrix<T, 3, 1> a = gravity<T>(model.constants(), model.zonal_degree(), r);
  if (model.has_drag()) a += drag<T>(model.constants(), p, r, v);
  return a;
}

}  // namespace cambench::detail
