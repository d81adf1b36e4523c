#include "cambench/conjunction/linearized_prediction.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace cambench {
namespace {

// Quintic Hermite basis on s in [0, 1]: value, first and second derivative at both ends (the
// derivatives scaled by the interval's length h and h^2).
struct QuinticWeights {
  double v0, d0, dd0, v1, d1, dd1;
};
QuinticWeights quintic(double s) {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  return {1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5, s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
          0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),  10.0 * s3 - 15.0 * s4 + 6.0 * s5,
          -4.0 * s3 + 7.0 * s4 - 3.0 * s5,        0.5 * (s3 - 2.0 * s4 + s5)};
}

struct CubicWeights {
  double v0, d0, v1, d1;
};
CubicWeights cubic(double s) {
  const double s2 = s * s, s3 = s2 * s;
  return {2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2};
}

// The switching function of a closest approach and its time derivative (the relative acceleration
// taken from the reference: it only steers the Newton steps, not where they converge).
struct Switching {
  double g = 0.0;
  double dg = 0.0;
};
Switching switching(const CartesianState& p, const Vec3& ap, const CartesianState& d, const Vec3& ad) {
  const Vec3 dr = d.position_m - p.position_m;
  const Vec3 dv = d.velocity_mps - p.velocity_mps;
  return {dr.dot(dv), dv.squaredNorm() + dr.dot(ad - ap)};
}

// The protected object and one debris as their references predict them from their deviations.
struct PredictedPair {
  CartesianState protected_object, debris;
  Switching g;
};
class PairPrediction {
 public:
  PairPrediction(const ReferenceTrajectory& p, const ReferenceTrajectory::Deviation& wp,
                 const ReferenceTrajectory& d, const ReferenceTrajectory::Deviation& wd)
      : p_(p), wp_(wp), d_(d), wd_(wd) {}
  PredictedPair at(double t_s) const {
    PredictedPair x;
    Vec3 ap, ad;
    p_.predict(t_s, wp_, &x.protected_object, &ap);
    d_.predict(t_s, wd_, &x.debris, &ad);
    x.g = switching(x.protected_object, ap, x.debris, ad);
    return x;
  }

 private:
  const ReferenceTrajectory& p_;
  const ReferenceTrajectory::Deviation& wp_;
  const ReferenceTrajectory& d_;
  const ReferenceTrajectory::Deviation& wd_;
};

// The upward root of dr.dv near a reference TCA, within [lo, hi]: bracketed from a grid step either
// side, the bracket grown a step at a time towards where the root has moved, then Newton's steps kept
// inside it (bisection where they leave it). None when the span holds no upward root there: the
// approach has passed (g >= 0 from now on) or lies beyond the horizon.
std::optional<PredictedPair> closest_approach_near(const PairPrediction& pair, double tca_s, double lo_s,
                                                   double hi_s, double step_s, double* at_s) {
  double a = std::clamp(tca_s - step_s, lo_s, hi_s);
  double b = std::clamp(tca_s + step_s, lo_s, hi_s);
  PredictedPair xa = pair.at(a), xb = pair.at(b);
  for (int grow = 0; grow < 64 && !(xa.g.g < 0.0 && xb.g.g >= 0.0); ++grow) {
    if (xa.g.g >= 0.0 && a > lo_s) {
      b = a;
      xb = xa;
      a = std::max(a - step_s, lo_s);
      xa = pair.at(a);
    } else if (xb.g.g < 0.0 && b < hi_s) {
      a = b;
      xa = xb;
      b = std::min(b + step_s, hi_s);
      xb = pair.at(b);
    } else {
      break;
    }
  }
  if (!(xa.g.g < 0.0 && xb.g.g >= 0.0)) return std::nullopt;
  double t = xa.g.g / (xa.g.g - xb.g.g) * (b - a) + a;
  PredictedPair x = pair.at(t);
  for (int iteration = 0; iteration < 60; ++iteration) {
    (x.g.g < 0.0 ? a : b) = t;
    double next = x.g.dg > 0.0 ? t - x.g.g / x.g.dg : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    const bool converged = std::abs(next - t) < 1e-7 || b - a < 1e-7;
    t = next;
    x = pair.at(t);
    if (converged) break;
  }
  *at_s = t;
  return x;
}

}  // namespace

bool LinearizationOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (!(grid_spacing_s >= 1.0 && grid_spacing_s <= 600.0))
    return fail("grid_spacing_s must be in [1, 600] s");
  if (!(max_position_deviation_m > 0.0 && max_position_deviation_m <= 1e6))
    return fail("max_position_deviation_m must be in (0, 1e6] m");
  if (!(max_velocity_deviation_mps > 0.0 && max_velocity_deviation_mps <= 1e3))
    return fail("max_velocity_deviation_mps must be in (0, 1e3] m/s");
  if (!(max_span_s > 0.0 && max_span_s <= 30.0 * 86400.0)) return fail("max_span_s must be in (0, 30] days");
  return true;
}

ReferenceTrajectory::ReferenceTrajectory(const ForceModel& model, PropagatorOptions options, double t0_s,
                                         const CartesianState& state, double end_s, double spacing_s)
    : start_s_(t0_s), spacing_s_(spacing_s) {
  if (!std::isfinite(t0_s) || !std::isfinite(end_s) || !(end_s > t0_s) || !(spacing_s > 0.0))
    throw std::invalid_argument("reference trajectory: the span or the spacing is not valid");
  const auto intervals = static_cast<std::size_t>(std::ceil((end_s - t0_s) / spacing_s));
  options.compute_stm = true;
  const DragProperties drag = model.default_drag();
  nodes_.reserve(intervals + 1);
  const auto add = [&](const CartesianState& x, const Mat6& stm) {
    Vec3 a;
    Mat3 d_position, d_velocity;
    model.acceleration_jacobian(x.position_m, x.velocity_mps, drag, &a, &d_position, &d_velocity);
    Mat6 jacobian = Mat6::Zero();
    jacobian.topRightCorner<3, 3>().setIdentity();
    jacobian.bottomLeftCorner<3, 3>() = d_position;
    jacobian.bottomRightCorner<3, 3>() = d_velocity;
    Node& n = nodes_.emplace_back();
    n.state = x.as_vector();
    n.derivative << x.velocity_mps, a;
    n.jerk_mps3 = d_position * x.velocity_mps + d_velocity * a;
    n.stm = stm;
    n.stm_derivative = jacobian * stm;
  };
  add(state, Mat6::Identity());
  std::vector<double> grid(intervals);
  for (std::size_t k = 0; k < intervals; ++k) grid[k] = t0_s + spacing_s * static_cast<double>(k + 1);
  Propagator propagator(model, t0_s, {state}, options);
  propagator.sample(
      grid, [&](double, const std::vector<CartesianState>& states) { add(states[0], propagator.stm(0)); });
}

std::size_t ReferenceTrajectory::interval(double t_s, double* s) const {
  const double x = (t_s - start_s_) / spacing_s_;
  const auto last = static_cast<double>(nodes_.size() - 2);
  const double k = std::clamp(std::floor(x), 0.0, last);
  *s = x - k;
  return static_cast<std::size_t>(k);
}

CartesianState ReferenceTrajectory::state_at(double t_s) const {
  CartesianState x;
  Vec3 a;
  predict(t_s, Deviation{}, &x, &a);
  return x;
}

ReferenceTrajectory::Deviation ReferenceTrajectory::deviation(double t_s, const CartesianState& state,
                                                              double mu_m3ps2) const {
  double s = 0.0;
  const std::size_t k = interval(t_s, &s);
  const Node& n0 = nodes_[k];
  const Node& n1 = nodes_[k + 1];
  const CubicWeights c = cubic(s);
  const double h = spacing_s_;
  const Mat6 stm =
      c.v0 * n0.stm + c.d0 * h * n0.stm_derivative + c.v1 * n1.stm + c.d1 * h * n1.stm_derivative;
  const CartesianState reference = state_at(t_s);
  Deviation d;
  d.time_s = t_s;
  d.at_start = stm.partialPivLu().solve(state.as_vector() - reference.as_vector());
  // The two-body mean motion n(a) beyond its tangent at the reference's semi-major axis (vis-viva):
  // the STM has the tangent.
  const auto semi_major_axis = [mu_m3ps2](const CartesianState& x) {
    return 1.0 / (2.0 / x.position_m.norm() - x.velocity_mps.squaredNorm() / mu_m3ps2);
  };
  const double a0 = semi_major_axis(reference);
  const double a1 = semi_major_axis(state);
  if (a0 > 0.0 && a1 > 0.0) {
    const double n0_radps = std::sqrt(mu_m3ps2 / (a0 * a0 * a0));
    const double n1_radps = std::sqrt(mu_m3ps2 / (a1 * a1 * a1));
    d.mean_motion_excess_radps = n1_radps - n0_radps + 1.5 * n0_radps / a0 * (a1 - a0);
  }
  return d;
}

void ReferenceTrajectory::predict(double t_s, const Deviation& deviation, CartesianState* state,
                                  Vec3* acceleration_mps2) const {
  double s = 0.0;
  const std::size_t k = interval(t_s, &s);
  const Node& n0 = nodes_[k];
  const Node& n1 = nodes_[k + 1];
  const double h = spacing_s_;
  const QuinticWeights q = quintic(s);
  // Positions from (position, velocity, acceleration), velocities from (velocity, acceleration, jerk).
  Vec6 x = q.v0 * n0.state + q.d0 * h * n0.derivative + q.v1 * n1.state + q.d1 * h * n1.derivative;
  x.head<3>() += h * h * (q.dd0 * n0.derivative.tail<3>() + q.dd1 * n1.derivative.tail<3>());
  x.tail<3>() += h * h * (q.dd0 * n0.jerk_mps3 + q.dd1 * n1.jerk_mps3);
  const CubicWeights c = cubic(s);
  *acceleration_mps2 = c.v0 * n0.derivative.tail<3>() + c.d0 * h * n0.jerk_mps3 +
                       c.v1 * n1.derivative.tail<3>() + c.d1 * h * n1.jerk_mps3;
  if (deviation.at_start.isZero(0.0)) {
    *state = CartesianState::from_vector(x);
    return;
  }
  const Vec6& w = deviation.at_start;
  const Vec6 linear = c.v0 * (n0.stm * w) + c.d0 * h * (n0.stm_derivative * w) + c.v1 * (n1.stm * w) +
                      c.d1 * h * (n1.stm_derivative * w);
  // Read curvilinearly: the along-track part of the deviation is an arc of the reference's orbit, not
  // a chord (a chord of 100 km is 0.7 km off the orbit), and the mean motion's own curvature in the
  // semi-major axis is added to the arc. The position and velocity are the linear ones with their
  // first-order rotation taken out and the exact rotation by the arc's angle put in.
  const Vec3 r = x.head<3>();
  const Vec3 v = x.tail<3>();
  const double r_norm = r.norm();
  const Vec3 normal = r.cross(v).normalized();
  const Vec3 along = normal.cross(r / r_norm);
  const double linear_angle = linear.head<3>().dot(along) / r_norm;
  const double angle = linear_angle + deviation.mean_motion_excess_radps * (t_s - deviation.time_s);
  const double cos_a = std::cos(angle), sin_a = std::sin(angle);
  const auto rotate = [&](const Vec3& y) -> Vec3 {
    return y * cos_a + normal.cross(y) * sin_a + normal * (normal.dot(y) * (1.0 - cos_a));
  };
  state->position_m = rotate(r + linear.head<3>() - linear_angle * normal.cross(r));
  state->velocity_mps = rotate(v + linear.tail<3>() - linear_angle * normal.cross(v));
}

LinearizedConjunctionPredictor::LinearizedConjunctionPredictor(const ConjunctionPredictor& exact,
                                                               int debris_count, LinearizationOptions options)
    : exact_(exact),
      options_(options),
      references_(static_cast<std::size_t>(debris_count) + 1),
      reference_tca_s_(static_cast<std::size_t>(debris_count)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("linearized prediction: " + why);
}

bool LinearizedConjunctionPredictor::can_anchor(double time_s) const {
  return exact_.horizon_s() - time_s <= options_.max_span_s;
}

void LinearizedConjunctionPredictor::anchor(int object, double time_s, const CartesianState& state) {
  if (object < 0 || static_cast<std::size_t>(object) >= references_.size())
    throw std::out_of_range("linearized prediction: object index out of range");
  if (!can_anchor(time_s)) throw std::logic_error("linearized prediction: the horizon is beyond the span");
  auto& reference = references_[static_cast<std::size_t>(object)];
  reference.reset();
  if (exact_.horizon_s() > time_s) {
    // The integration's own tolerance at least as tight as the exact prediction's: the reference is
    // integrated once for many predictions.
    PropagatorOptions options = exact_.propagator_options();
    const PropagatorOptions tight = PropagatorOptions::for_rtol(std::min(options.rtol, 1e-10));
    options.rtol = tight.rtol;
    options.atol_position_m = tight.atol_position_m;
    options.atol_velocity_mps = tight.atol_velocity_mps;
    options.method = PropagatorOptions::Method::kNumerical;
    reference.emplace(exact_.force_model(), options, time_s, state, exact_.horizon_s(),
                      options_.grid_spacing_s);
  }
  ++anchors_made_;
  if (object == 0) {
    for (std::size_t k = 0; k < reference_tca_s_.size(); ++k) find_reference_approaches(static_cast<int>(k));
  } else {
    find_reference_approaches(object - 1);
  }
}

bool LinearizedConjunctionPredictor::covers(int object, double time_s, const CartesianState& state) const {
  if (object < 0 || static_cast<std::size_t>(object) >= references_.size()) return false;
  const auto& reference = references_[static_cast<std::size_t>(object)];
  if (!(exact_.horizon_s() > time_s)) return true;  // nothing is ahead
  if (!reference || !reference->spans(time_s)) return false;
  const CartesianState at = reference->state_at(time_s);
  return (state.position_m - at.position_m).norm() <= options_.max_position_deviation_m &&
         (state.velocity_mps - at.velocity_mps).norm() <= options_.max_velocity_deviation_mps;
}

void LinearizedConjunctionPredictor::find_reference_approaches(int debris) {
  std::vector<double>& tcas = reference_tca_s_[static_cast<std::size_t>(debris)];
  tcas.clear();
  const auto& p = references_[0];
  const auto& d = references_[static_cast<std::size_t>(debris) + 1];
  if (!p || !d) return;
  const double lo = std::max(p->start_s(), d->start_s());
  const double hi = std::min(p->end_s(), d->end_s());
  const ReferenceTrajectory::Deviation none;
  const PairPrediction pair(*p, none, *d, none);
  const auto g_at = [&](double t) { return pair.at(t).g; };
  const double h = options_.grid_spacing_s;
  double t_prev = lo;
  double g_prev = g_at(lo).g;
  for (double t = std::min(lo + h, hi); t_prev < hi; t = std::min(t + h, hi)) {
    const double g = g_at(t).g;
    if (g_prev < 0.0 && g >= 0.0) {
      // Bisection to a tenth of a second: the per-prediction search starts from here.
      double a = t_prev, b = t;
      while (b - a > 0.1) {
        const double m = 0.5 * (a + b);
        (g_at(m).g < 0.0 ? a : b) = m;
      }
      tcas.push_back(0.5 * (a + b));
    }
    t_prev = t;
    g_prev = g;
  }
}

std::vector<PredictedConjunction> LinearizedConjunctionPredictor::predict(
    double time_s, const ObservedObject& protected_object, const std::vector<ObservedObject>& debris,
    const std::vector<double>& hbr_m) const {
  if (debris.size() + 1 != references_.size())
    throw std::invalid_argument("linearized prediction: the debris count differs from the anchors'");
  std::vector<PredictedConjunction> out(debris.size());
  for (std::size_t k = 0; k < debris.size(); ++k) out[k].debris = static_cast<int>(k);
  const double horizon = exact_.horizon_s();
  if (debris.empty() || !(horizon > time_s)) return out;
  if (!covers(0, time_s, protected_object.state))
    throw std::logic_error("linearized prediction: the protected object is not covered by its reference");
  const ReferenceTrajectory& p = *references_[0];
  const double mu = exact_.force_model().constants().mu_m3ps2;
  const ReferenceTrajectory::Deviation wp = p.deviation(time_s, protected_object.state, mu);
  for (std::size_t k = 0; k < debris.size(); ++k) {
    if (!covers(static_cast<int>(k) + 1, time_s, debris[k].state))
      throw std::logic_error("linearized prediction: debris " + std::to_string(k) +
                             " is not covered by its reference");
    const ReferenceTrajectory& d = *references_[k + 1];
    const ReferenceTrajectory::Deviation wd = d.deviation(time_s, debris[k].state, mu);
    const double lo_limit = std::max({time_s, p.start_s(), d.start_s()});
    const double hi_limit = std::min({horizon, p.end_s(), d.end_s()});
    const PairPrediction pair(p, wp, d, wd);
    // Each of the reference's closest approaches, moved by the deviations: first its miss estimated
    // normal to the relative velocity at the reference's TCA, then the closest few found exactly.
    struct Candidate {
      double tca_s;
      double miss_estimate_m;
    };
    std::vector<Candidate> candidates;
    const double h = options_.grid_spacing_s;
    for (double tca : reference_tca_s_[k]) {
      if (tca < lo_limit - 10.0 * h || tca > hi_limit + 10.0 * h) continue;
      const PredictedPair x = pair.at(std::clamp(tca, lo_limit, hi_limit));
      candidates.push_back({tca, miss_normal_to_relative_velocity(x.protected_object, x.debris).norm()});
    }
    // Nearest first; an approach whose estimate is more than twice the closest found (and a kilometre)
    // cannot be the closest: the estimate errs by the curvature over the TCA's shift, far less.
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.miss_estimate_m < y.miss_estimate_m; });
    PredictedConjunction& out_k = out[k];
    for (const Candidate& c : candidates) {
      if (out_k.found && !(c.miss_estimate_m <= 2.0 * out_k.miss_m + 1000.0)) break;
      double tca_s = 0.0;
      const std::optional<PredictedPair> x =
          closest_approach_near(pair, c.tca_s, lo_limit, hi_limit, h, &tca_s);
      if (!x) continue;
      const double miss = (x->debris.position_m - x->protected_object.position_m).norm();
      if (out_k.found && out_k.miss_m <= miss) continue;
      out_k.found = true;
      out_k.tca_s = tca_s;
      out_k.miss_m = miss;
      out_k.protected_at_tca = x->protected_object;
      out_k.debris_at_tca = x->debris;
    }
    if (out_k.found) exact_.describe_encounter(time_s, protected_object, debris[k], hbr_m[k], &out_k);
  }
  return out;
}

}  // namespace cambench
