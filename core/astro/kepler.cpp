#include "cambench/astro/kepler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cambench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

void require_eccentricity(double e) {
  if (!(e >= 0.0 && e < 1.0)) {
    std::ostringstream msg;
    msg << "eccentricity " << e << " is not in [0, 1): not a closed orbit";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

double wrap_two_pi(double angle_rad) {
  double w = std::fmod(angle_rad, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  // fmod of a tiny negative number plus 2 pi rounds to 2 pi itself.
  if (w >= kTwoPi) w = 0.0;
  return w;
}

double wrap_pi(double angle_rad) {
  double w = wrap_two_pi(angle_rad + kPi) - kPi;
  return w;
}

double eccentric_from_mean(double mean_anomaly_rad, double e) {
  require_eccentricity(e);
  if (!std::isfinite(mean_anomaly_rad)) throw std::invalid_argument("mean anomaly is not finite");
  // Solve on [-pi, pi) and restore the turn, so E and M stay in the same revolution.
  const double m = wrap_pi(mean_anomaly_rad);
  const double turn = mean_anomaly_rad - m;
  if (e == 0.0) return mean_anomaly_rad;
  // Danby's starting value; Newton with a bisection safeguard on the bracket [-pi, pi].
  double E = m + 0.85 * e * (std::sin(m) >= 0.0 ? 1.0 : -1.0);
  double lo = -kPi, hi = kPi;
  for (int iter = 0; iter < 100; ++iter) {
    const double f = E - e * std::sin(E) - m;
    if (f > 0.0)
      hi = std::min(hi, E);
    else
      lo = std::max(lo, E);
    const double fp = 1.0 - e * std::cos(E);
    double next = E - f / fp;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - E);
    E = next;
    if (step <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(E))) break;
  }
  return E + turn;
}

double mean_from_eccentric(double eccentric_anomaly_rad, double e) {
  return eccentric_anomaly_rad - e * std::sin(eccentric_anomaly_rad);
}

double true_from_eccentric(double eccentric_anomaly_rad, double e) {
  const double half = 0.5 * eccentric_anomaly_rad;
  // atan2 form of tan(nu/2) = sqrt((1+e)/(1-e)) tan(E/2): no division by cos(E/2), same turn as E.
  const double wrapped = wrap_pi(half);
  const double nu_half =
      std::atan2(std::sqrt(1.0 + e) * std::sin(wrapped), std::sqrt(1.0 - e) * std::cos(wrapped));
  return 2.0 * (nu_half + (half - wrapped));
}

double eccentric_from_true(double true_anomaly_rad, double e) {
  const double half = 0.5 * true_anomaly_rad;
  const double wrapped = wrap_pi(half);
  const double e_half =
      std::atan2(std::sqrt(1.0 - e) * std::sin(wrapped), std::sqrt(1.0 + e) * std::cos(wrapped));
  return 2.0 * (e_half + (half - wrapped));
}

double true_from_mean(double mean_anomaly_rad, double e) {
  return true_from_eccentric(eccentric_from_mean(mean_anomaly_rad, e), e);
}

double mean_from_true(double true_anomaly_rad, double e) {
  require_eccentricity(e);
  return mean_from_eccentric(eccentric_from_true(true_anomaly_rad, e), e);
}

CartesianState elements_to_state(const KeplerianElements& el, double mu) {
  if (!(std::isfinite(el.a_m) && std::isfinite(el.i_rad) && std::isfinite(el.raan_rad) &&
        std::isfinite(el.argp_rad) && std::isfinite(el.mean_anomaly_rad))) {
    throw std::invalid_argument("Keplerian elements are not all finite");
  }
  require_eccentricity(el.e);
  if (!(el.a_m > 0.0)) throw std::invalid_argument("semi-major axis must be positive");
  if (!(mu > 0.0)) throw std::invalid_argument("mu must be positive");

  const double nu = true_from_mean(el.mean_anomaly_rad, el.e);
  const double p = el.a_m * (1.0 - el.e * el.e);
  const double cos_nu = std::cos(nu), sin_nu = std::sin(nu);
  const double r = p / (1.0 + el.e * cos_nu);
  const double vs = std::sqrt(mu / p);
  // Perifocal frame, then R3(-RAAN) R1(-i) R3(-argp) into the inertial frame.
  const Vec3 r_pf(r * cos_nu, r * sin_nu, 0.0);
  const Vec3 v_pf(-vs * sin_nu, vs * (el.e + cos_nu), 0.0);
  const double cO = std::cos(el.raan_rad), sO = std::sin(el.raan_rad);
  const double ci = std::cos(el.i_rad), si = std::sin(el.i_rad);
  const double cw = std::cos(el.argp_rad), sw = std::sin(el.argp_rad);
  Mat3 rot;
  rot << cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si, sO * cw + cO * sw * ci,
      -sO * sw + cO * cw * ci, -cO * si, sw * si, cw * si, ci;
  return {rot * r_pf, rot * v_pf};
}

KeplerianElements state_to_elements(const CartesianState& s, double mu) {
  if (!s.is_finite()) throw std::invalid_argument("state is not finite");
  if (!(mu > 0.0)) throw std::invalid_argument("mu must be positive");
  const Vec3& r = s.position_m;
  const Vec3& v = s.velocity_mps;
  const double rn = r.norm();
  if (!(rn > 0.0)) throw std::invalid_argument("position is at the centre of the Earth");
  const Vec3 h = r.cross(v);
  const double hn = h.norm();
  if (!(hn > 0.0)) throw std::invalid_argument("rectilinear motion (r parallel to v): not an orbit");

  const double energy = 0.5 * v.squaredNorm() - mu / rn;
  if (!(energy < 0.0)) {
    std::ostringstream msg;
    msg << "specific energy " << energy << " J/kg is not negative: not a closed orbit";
    throw std::invalid_argument(msg.str());
  }
  KeplerianElements el;
  el.a_m = -mu / (2.0 * energy);
  const Vec3 e_vec = ((v.squaredNorm() - mu / rn) * r - r.dot(v) * v) / mu;
  el.e = e_vec.norm();
  if (!(el.e < 1.0)) throw std::invalid_argument("eccentricity >= 1: not a closed orbit");

  // Orbit-plane basis: node direction n_hat (x axis when equatorial) and m_hat = h_hat x n_hat.
  // Every in-plane angle is measured in this one basis, so RAAN, argp and the anomaly stay consistent
  // even when a degenerate angle is set by convention.
  const Vec3 h_hat = h / hn;
  const double hxy = std::hypot(h.x(), h.y());
  el.i_rad = std::atan2(hxy, h.z());
  // Below these levels the node and the perigee are round-off (for exactly equatorial or circular input
  // they are ~1e-16); setting them by convention moves the state by less than 1e-7 m.
  constexpr double kDegenerate = 1e-14;
  Vec3 n_hat;
  if (hxy > kDegenerate * hn) {
    n_hat = Vec3(-h.y(), h.x(), 0.0) / hxy;
    el.raan_rad = wrap_two_pi(std::atan2(h.x(), -h.y()));
  } else {
    n_hat = Vec3::UnitX();
    el.raan_rad = 0.0;
  }
  const Vec3 m_hat = h_hat.cross(n_hat);
  const double u = std::atan2(r.dot(m_hat), r.dot(n_hat));  // argument of latitude
  double argp = 0.0;
  if (el.e > kDegenerate) argp = std::atan2(e_vec.dot(m_hat), e_vec.dot(n_hat));
  el.argp_rad = wrap_two_pi(argp);
  const double nu = u - argp;
  el.mean_anomaly_rad = wrap_two_pi(mean_from_true(wrap_pi(nu), el.e));
  return el;
}

std::optional<std::string> orbit_problem(const KeplerianElements& el, double body_radius_m) {
  std::ostringstream msg;
  if (!(std::isfinite(el.a_m) && std::isfinite(el.e) && std::isfinite(el.i_rad) &&
        std::isfinite(el.raan_rad) && std::isfinite(el.argp_rad) && std::isfinite(el.mean_anomaly_rad))) {
    return "elements are not all finite";
  }
  if (!(el.e >= 0.0 && el.e < 1.0)) {
    msg << "eccentricity " << el.e << " is not in [0, 1)";
    return msg.str();
  }
  if (!(el.a_m > 0.0)) {
    msg << "semi-major axis " << el.a_m << " m is not positive";
    return msg.str();
  }
  if (const double apogee_m = el.a_m * (1.0 + el.e); !(apogee_m <= kMaxApogeeRadiusM)) {
    msg << "apogee radius " << apogee_m << " m is beyond the Earth's Hill sphere (" << kMaxApogeeRadiusM
        << " m): not an Earth orbit";
    return msg.str();
  }
  const double perigee_m = el.a_m * (1.0 - el.e);
  if (perigee_m <= body_radius_m) {
    msg << "perigee radius " << perigee_m << " m is below the Earth's surface (" << body_radius_m << " m)";
    return msg.str();
  }
  return std::nullopt;
}

KeplerianElements kepler_advance(const KeplerianElements& el, double mu, double dt_s) {
  KeplerianElements out = el;
  const double n = std::sqrt(mu / (el.a_m * el.a_m * el.a_m));
  out.mean_anomaly_rad = wrap_two_pi(el.mean_anomaly_rad + n * dt_s);
  return out;
}

CartesianState kepler_propagate(const CartesianState& state, double mu, double dt_s) {
  return elements_to_state(kepler_advance(state_to_elements(state, mu), mu, dt_s), mu);
}

KeplerOrbit::KeplerOrbit(const CartesianState& state, double mu) : start_(state), mu_m3ps2_(mu) {
  if (!state.is_finite() || !(mu > 0.0) || !std::isfinite(mu))
    throw std::invalid_argument("two-body orbit: state or mu is not finite");
  r0_m_ = state.position_m.norm();
  const double v2 = state.velocity_mps.squaredNorm();
  const double inverse_a = 2.0 / r0_m_ - v2 / mu;  // vis-viva
  if (!(r0_m_ > 0.0) || !(inverse_a > 0.0) || !std::isfinite(inverse_a))
    throw std::invalid_argument("two-body orbit: not a closed orbit (specific energy " +
                                std::to_string(0.5 * v2 - mu / r0_m_) + " J/kg)");
  a_m_ = 1.0 / inverse_a;
  sqrt_a_ = std::sqrt(a_m_);
  sigma0_ = state.position_m.dot(state.velocity_mps) / std::sqrt(mu);
  // e cos E0 = 1 - r0 / a and e sin E0 = sigma0 / sqrt(a).
  e_ = std::hypot(1.0 - r0_m_ / a_m_, sigma0_ / sqrt_a_);
  if (!(e_ < 1.0)) throw std::invalid_argument("two-body orbit: rectilinear (e = 1), not a closed orbit");
  mean_motion_radps_ = std::sqrt(mu / (a_m_ * a_m_ * a_m_));
  period_s_ = kTwoPi / mean_motion_radps_;
}

CartesianState KeplerOrbit::state_after(double dt_s) const {
  if (!std::isfinite(dt_s)) throw std::invalid_argument("two-body orbit: time step is not finite");
  // Whole periods change nothing: take them out, so that the anomaly difference stays in [-pi, pi].
  const double turns = std::nearbyint(dt_s / period_s_);
  const double dt = dt_s - turns * period_s_;
  const double mean_step = mean_motion_radps_ * dt;
  // Kepler's equation between the two epochs, F(x) = x - c sin x + s (1 - cos x) - n dt with
  // x = E - E0: F' = r / a >= 1 - e, and the root lies within 2 e of n dt.
  const double c = 1.0 - r0_m_ / a_m_;
  const double s = sigma0_ / sqrt_a_;
  double lo = mean_step - 2.0 * e_, hi = mean_step + 2.0 * e_;
  double x = mean_step;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double sin_x = std::sin(x), cos_x = std::cos(x);
    const double f = x - c * sin_x + s * (1.0 - cos_x) - mean_step;
    if (f == 0.0) break;
    (f > 0.0 ? hi : lo) = x;
    double next = x - f / (1.0 - c * cos_x + s * sin_x);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    const double change = std::abs(next - x);
    x = next;
    if (change <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x))) break;
  }
  const double sin_x = std::sin(x);
  const double half = std::sin(0.5 * x);
  const double one_minus_cos = 2.0 * half * half;  // 1 - cos x without cancellation
  const double r = r0_m_ + (a_m_ - r0_m_) * one_minus_cos + sigma0_ * sqrt_a_ * sin_x;
  const double f = 1.0 - a_m_ / r0_m_ * one_minus_cos;
  const double g = dt - (x - sin_x) / mean_motion_radps_;
  const double f_dot = -std::sqrt(mu_m3ps2_ * a_m_) * sin_x / (r * r0_m_);
  const double g_dot = 1.0 - a_m_ / r * one_minus_cos;
  return {f * start_.position_m + g * start_.velocity_mps,
          f_dot * start_.position_m + g_dot * start_.velocity_mps};
}

}  // namespace cambench

namespace cambench {

Mat6 kepler_stm(const CartesianState& state, double mu_m3ps2, double dt_s) {
  Mat6 phi;
  const Vec6 x = state.as_vector();
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? 1.0 : 1e-3;
    Vec6 plus = x, minus = x;
    plus[j] += h;
    minus[j] -= h;
    phi.col(j) = (kepler_propagate(CartesianState::from_vector(plus), mu_m3ps2, dt_s).as_vector() -
                  kepler_propagate(CartesianState::from_vector(minus), mu_m3ps2, dt_s).as_vector()) /
                 (2.0 * h);
  }
  return phi;
}

}  // namespace cambench
