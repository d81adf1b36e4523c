#include "two_body_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cambench/base/format.h"

namespace cambench::detail {
namespace {

// Samples per revolution: each interval is this fraction of the shortest local orbital time scale,
// 2 pi sqrt(r^3 / mu) at the objects' radii (the period of a circular orbit through each position), so
// a circular orbit is sampled 64 times a revolution and an eccentric one densely only near its
// perigee. A minimum and a maximum of distance are about half a relative revolution apart.
constexpr double kSamplesPerOrbit = 64.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// How often an interval may be halved when the cubic through its ends hints at two roots inside.
constexpr int kMaxHalvings = 8;

}  // namespace

TwoBodyMotion::TwoBodyMotion(const std::vector<CartesianState>& states, double t_s, double mu_m3ps2,
                             double surface_radius_m, bool detect_surface_impact)
    : states_(states),
      t_s_(t_s),
      mu_m3ps2_(mu_m3ps2),
      surface_radius_m_(surface_radius_m),
      detect_surface_impact_(detect_surface_impact) {
  objects_.reserve(states.size());
  for (const CartesianState& s : states) objects_.push_back(anchored(KeplerOrbit(s, mu_m3ps2), t_s));
}

TwoBodyMotion::Anchored TwoBodyMotion::anchored(const KeplerOrbit& orbit, double t0_s) const {
  return {orbit, t0_s, orbit.semi_major_axis_m() * (1.0 - orbit.eccentricity()) <= surface_radius_m_};
}

void TwoBodyMotion::apply_burn(int object, const Vec3& dv_inertial_mps) {
  CartesianState& s = states_[static_cast<std::size_t>(object)];
  const CartesianState after{s.position_m, s.velocity_mps + dv_inertial_mps};
  KeplerOrbit orbit = [&] {
    try {
      return KeplerOrbit(after, mu_m3ps2_);
    } catch (const std::invalid_argument& e) {
      throw PropagationError("object " + std::to_string(object) +
                             " after a burn at t = " + format_double(t_s_) + " s: " + e.what());
    }
  }();
  s = after;
  objects_[static_cast<std::size_t>(object)] = anchored(orbit, t_s_);
}

CartesianState TwoBodyMotion::state_at(int object, double t_s) const {
  ++evaluations_;
  const Anchored& o = objects_[static_cast<std::size_t>(object)];
  return o.orbit.state_after(t_s - o.t0_s);
}

double TwoBodyMotion::sample_interval_s(const std::vector<CartesianState>& states) const {
  double shortest_r = std::numeric_limits<double>::infinity();
  for (const CartesianState& s : states) shortest_r = std::min(shortest_r, s.position_m.norm());
  return kTwoPi * std::sqrt(shortest_r * shortest_r * shortest_r / mu_m3ps2_) / kSamplesPerOrbit;
}

// Functions 0 .. n-1: |r_k|^2 - R^2 (an impact when it falls to 0 along the way); n .. 2n-1, when
// watching: g_k = (r_k - r_p) . (v_k - v_p) (a closest approach where it rises through 0 in time).
int TwoBodyMotion::switching_count(int primary) const {
  const int n = static_cast<int>(objects_.size());
  return primary >= 0 ? 2 * n : n;
}

void TwoBodyMotion::switching(int i, int primary, const std::vector<CartesianState>& states, double* g,
                              double* g_dot) const {
  const int n = static_cast<int>(objects_.size());
  if (i < n) {
    const CartesianState& s = states[static_cast<std::size_t>(i)];
    *g = s.position_m.squaredNorm() - surface_radius_m_ * surface_radius_m_;
    *g_dot = 2.0 * s.position_m.dot(s.velocity_mps);
    return;
  }
  const int k = i - n;
  if (k == primary) {
    *g = 1.0;
    *g_dot = 0.0;
    return;
  }
  const CartesianState& p = states[static_cast<std::size_t>(primary)];
  const CartesianState& s = states[static_cast<std::size_t>(k)];
  const Vec3 dr = s.position_m - p.position_m;
  const Vec3 dv = s.velocity_mps - p.velocity_mps;
  const auto gravity = [&](const Vec3& r) { return -mu_m3ps2_ / (r.squaredNorm() * r.norm()) * r; };
  *g = dr.dot(dv);
  *g_dot = dv.squaredNorm() + dr.dot(gravity(s.position_m) - gravity(p.position_m));
}

TwoBodyMotion::Sample TwoBodyMotion::sample_at(double t_s, int primary) const {
  Sample out;
  out.t_s = t_s;
  out.states.resize(objects_.size());
  for (std::size_t k = 0; k < objects_.size(); ++k) out.states[k] = state_at(static_cast<int>(k), t_s);
  const int count = switching_count(primary);
  out.g.resize(static_cast<std::size_t>(count));
  out.g_dot.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    switching(i, primary, out.states, &out.g[static_cast<std::size_t>(i)],
              &out.g_dot[static_cast<std::size_t>(i)]);
  }
  return out;
}

bool TwoBodyMotion::watched(int i, int primary) const {
  const int n = static_cast<int>(objects_.size());
  if (i < n) return detect_surface_impact_ && objects_[static_cast<std::size_t>(i)].can_reach_surface;
  return i - n != primary;
}

// A root of function i between t_a and t_b (either order; g_a and g_b of opposite signs, or one 0):
// Newton steps kept inside the shrinking bracket, bisection where one would leave it.
double TwoBodyMotion::refine(int i, int primary, double t_a, double g_a, double t_b, double g_b) const {
  if (g_b == 0.0) return t_b;
  if (g_a == 0.0) return t_a;
  const int n = static_cast<int>(objects_.size());
  const int first = i < n ? i : primary, second = i < n ? i : i - n;
  double t = t_a - g_a * (t_b - t_a) / (g_b - g_a);  // the secant through the ends
  std::vector<CartesianState> states(objects_.size());
  for (int iteration = 0; iteration < 60; ++iteration) {
    states[static_cast<std::size_t>(first)] = state_at(first, t);
    if (second != first) states[static_cast<std::size_t>(second)] = state_at(second, t);
    double g = 0.0, g_dot = 0.0;
    switching(i, primary, states, &g, &g_dot);
    if (g == 0.0) return t;
    ((g > 0.0) == (g_a > 0.0) ? t_a : t_b) = t;
    const double lo = std::min(t_a, t_b), hi = std::max(t_a, t_b);
    double next = t - g / g_dot;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double tolerance = 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    if (std::abs(next - t) <= tolerance || hi - lo <= tolerance) return next;
    t = next;
  }
  return t;
}

// The roots between two samples (in the order of travel). Where the cubic through a function's values
// and derivatives at the ends changes sign inside while the ends agree (a minimum and a maximum
// between two samples), the interval is halved and each half searched.
void TwoBodyMotion::scan(const Sample& from, const Sample& to, int primary, int depth,
                         std::vector<std::pair<double, int>>* roots) {
  const int count = switching_count(primary);
  const double h = to.t_s - from.t_s;
  const bool forward = h > 0.0;
  if (depth < kMaxHalvings) {
    for (int i = 0; i < count; ++i) {
      if (!watched(i, primary)) continue;
      const auto u = static_cast<std::size_t>(i);
      const double g0 = from.g[u], g1 = to.g[u];
      if ((g0 > 0.0) != (g1 > 0.0)) continue;
      static constexpr std::array<double, 3> kInside = {0.25, 0.5, 0.75};
      for (double s : kInside) {
        const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
        const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
        const double cubic = h00 * g0 + h10 * h * from.g_dot[u] + h01 * g1 + h11 * h * to.g_dot[u];
        if ((cubic > 0.0) != (g0 > 0.0)) {
          const Sample middle = sample_at(from.t_s + 0.5 * h, primary);
          scan(from, middle, primary, depth + 1, roots);
          scan(middle, to, primary, depth + 1, roots);
          return;
        }
      }
    }
  }
  const int n = static_cast<int>(objects_.size());
  for (int i = 0; i < count; ++i) {
    if (!watched(i, primary)) continue;
    const auto u = static_cast<std::size_t>(i);
    const double g0 = from.g[u], g1 = to.g[u];
    // An impact: the function falls to 0 along the way; a closest approach: it rises through 0 in time.
    const bool found =
        i < n ? g0 > 0.0 && g1 <= 0.0 : (forward ? g0 < 0.0 && g1 >= 0.0 : g1 < 0.0 && g0 >= 0.0);
    if (found) roots->emplace_back(refine(i, primary, from.t_s, g0, to.t_s, g1), i);
  }
}

std::vector<ClosestApproach> TwoBodyMotion::advance(double t_out_s, int primary, long max_samples) {
  std::vector<ClosestApproach> events;
  if (t_out_s == t_s_) return events;
  const double direction = t_out_s > t_s_ ? 1.0 : -1.0;
  const int n = static_cast<int>(objects_.size());
  Sample from = sample_at(t_s_, primary);
  for (long taken = 0; from.t_s != t_out_s; ++taken) {
    if (taken == max_samples) {
      throw PropagationError("two-body propagation from t = " + format_double(t_s_) + " s to " +
                             format_double(t_out_s) + " s needs more than " + std::to_string(max_samples) +
                             " samples (stopped at t = " + format_double(from.t_s) + " s)");
    }
    const double interval = sample_interval_s(from.states);
    const double t = std::abs(t_out_s - from.t_s) <= interval ? t_out_s : from.t_s + direction * interval;
    Sample to = sample_at(t, primary);
    ++samples_;
    std::vector<std::pair<double, int>> roots;
    scan(from, to, primary, 0, &roots);
    std::sort(roots.begin(), roots.end(),
              [&](const auto& x, const auto& y) { return direction * x.first < direction * y.first; });
    for (const auto& [t_root, i] : roots) {
      if (i < n) {
        const double r = state_at(i, t_root).position_m.norm();
        std::ostringstream msg;
        msg << "object " << i << " fell below the Earth's surface (radius "
            << format_double(surface_radius_m_) << " m; r = " << format_double(r)
            << " m) at t = " << format_double(t_root) << " s";
        throw PropagationError(msg.str());
      }
      ClosestApproach ca;
      ca.object = i - n;
      ca.tca_s = t_root;
      ca.primary = state_at(primary, t_root);
      ca.secondary = state_at(ca.object, t_root);
      ca.miss_m = (ca.secondary.position_m - ca.primary.position_m).norm();
      ca.relative_speed_mps = (ca.secondary.velocity_mps - ca.primary.velocity_mps).norm();
      events.push_back(ca);
    }
    from = std::move(to);
  }
  t_s_ = t_out_s;
  states_ = std::move(from.states);
  return events;
}

}  // namespace cambench::detail
