// Keplerian elements <-> Cartesian state, anomaly conversions and a robust Kepler solver (design §6).
#pragma once

#include <optional>
#include <string>

#include "cambench/base/types.h"

namespace cambench {

// Osculating elements; angles in radians, wrapped to [0, 2 pi).
// Degenerate orbits get defined values: a circular orbit has argp = 0 (anomaly measured from the node),
// an equatorial one has RAAN = 0 (node on the x axis), so no conversion returns NaN.
struct KeplerianElements {
  double a_m = 0.0;
  double e = 0.0;
  double i_rad = 0.0;
  double raan_rad = 0.0;
  double argp_rad = 0.0;
  double mean_anomaly_rad = 0.0;
};

// Angle wrapped to [0, 2 pi) and to [-pi, pi).
double wrap_two_pi(double angle_rad);
double wrap_pi(double angle_rad);

// Kepler's equation M = E - e sin E for 0 <= e < 1, any M; returns E in the same turn as M.
double eccentric_from_mean(double mean_anomaly_rad, double e);
double mean_from_eccentric(double eccentric_anomaly_rad, double e);
double true_from_eccentric(double eccentric_anomaly_rad, double e);
double eccentric_from_true(double true_anomaly_rad, double e);
double true_from_mean(double mean_anomaly_rad, double e);
double mean_from_true(double true_anomaly_rad, double e);

// Throws std::invalid_argument when e is not in [0, 1), a <= 0 or a value is not finite.
CartesianState elements_to_state(const KeplerianElements& elements, double mu_m3ps2);
// Throws std::invalid_argument when the state is not a closed orbit (e >= 1) or not finite.
KeplerianElements state_to_elements(const CartesianState& state, double mu_m3ps2);

// The Earth's Hill sphere (1.5e9 m): an orbit whose apogee lies beyond it is the Sun's, not the
// Earth's, and a bank holding one could not be read back (its written elements lose metres at 1e30 m).
inline constexpr double kMaxApogeeRadiusM = 1.5e9;

// Why these elements are not an orbit about a body of this radius (perigee inside it, e >= 1, an
// apogee beyond kMaxApogeeRadiusM, ...), or nothing when they are.
std::optional<std::string> orbit_problem(const KeplerianElements& elements, double body_radius_m);

// Two-body motion: the same elements with the mean anomaly advanced by n dt.
KeplerianElements kepler_advance(const KeplerianElements& elements, double mu_m3ps2, double dt_s);
// Two-body propagation of a state by dt (analytic, via the elements).
CartesianState kepler_propagate(const CartesianState& state, double mu_m3ps2, double dt_s);
// An elliptic two-body orbit from one state, moved in closed form: Lagrange's f and g coefficients in
// the eccentric-anomaly difference from that state, whole periods taken out first. Unlike the route
// through the elements it has no singularity at e = 0 or i = 0, and since every call starts from the
// same state its error does not grow with the number of calls or the time covered: positions are
// exact to round-off (micrometres in LEO) however far it goes. The analytic Propagator's motion.
class KeplerOrbit {
 public:
  // Throws std::invalid_argument when the state is not finite or not a closed orbit.
  KeplerOrbit(const CartesianState& state, double mu_m3ps2);
  CartesianState state_after(double dt_s) const;
  const CartesianState& start() const { return start_; }
  double semi_major_axis_m() const { return a_m_; }
  double eccentricity() const { return e_; }
  double period_s() const { return period_s_; }

 private:
  CartesianState start_;
  double mu_m3ps2_, r0_m_, sigma0_, a_m_, e_, sqrt_a_, mean_motion_radps_, period_s_;
};

// Its state-transition matrix d state(dt) / d state(0), by central differences of kepler_propagate
// (steps 1 m and 1 mm/s): a cheap, accurate map of state errors over hours, used to carry a reported
// covariance to a predicted TCA. Throws std::invalid_argument like kepler_propagate.
Mat6 kepler_stm(const CartesianState& state, double mu_m3ps2, double dt_s);

}  // namespace cambench
