#include "cambench/conjunction/conjunction_prediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cambench/astro/frames.h"
#include "cambench/astro/kepler.h"
#include "cambench/base/spec_string.h"

namespace cambench {

bool PcModel::IsValid(std::string* error) const {
  if (!usable_in_episodes(method)) {
    if (error) {
      *error = "Pc method " + std::string(to_string(method)) +
               " is not for episodes: its sampled estimate costs 10^7 draws a conjunction and rounds small "
               "Pc to 0 (valid there: " +
               join_names(pc_method_names(true)) + ")";
    }
    return false;
  }
  if (!(sigma_protected_ntw_m.minCoeff() > 0.0) || !(sigma_debris_ntw_m.minCoeff() > 0.0) ||
      !sigma_protected_ntw_m.allFinite() || !sigma_debris_ntw_m.allFinite()) {
    if (error) *error = "chen-bai sigmas must be positive and finite";
    return false;
  }
  return true;
}

PcResult PcModel::evaluate(const CartesianState& primary, const Mat3& cov_primary_m2, double radius_primary_m,
                           const CartesianState& secondary, const Mat3& cov_secondary_m2,
                           double radius_secondary_m, double hbr_m) const {
  // Chen-Bai uses its fixed sigmas and no plane (identical states, which have none, give P = 1).
  if (method == PcMethod::kChenBai) {
    const ChenBaiInput input{primary,   sigma_protected_ntw_m, radius_primary_m,
                             secondary, sigma_debris_ntw_m,    radius_secondary_m};
    return evaluate_pc(method, EncounterPlane{}, &input);
  }
  return evaluate_pc(method,
                     encounter_from_states(primary, cov_primary_m2, secondary, cov_secondary_m2, hbr_m));
}

ConjunctionPredictor::ConjunctionPredictor(ForceModel model, PropagatorOptions options, PcModel pc_model,
                                           double end_s, double end_margin_s, double screening_distance_m)
    : model_(std::move(model)),
      options_(options),
      pc_model_(std::move(pc_model)),
      end_s_(end_s),
      end_margin_s_(end_margin_s),
      screening_distance_m_(screening_distance_m) {}

Vec3 miss_normal_to_relative_velocity(const CartesianState& primary, const CartesianState& secondary) {
  const Vec3 dv = secondary.velocity_mps - primary.velocity_mps;
  Vec3 dr = secondary.position_m - primary.position_m;
  if (dv.squaredNorm() > 0.0) dr -= dr.dot(dv) / dv.squaredNorm() * dv;
  return dr;
}

double ConjunctionPredictor::score(const CartesianState& primary, const Mat3& cov_primary_m2,
                                   double radius_primary_m, const CartesianState& secondary,
                                   const Mat3& cov_secondary_m2, double radius_secondary_m, double hbr_m,
                                   PcStatus* status) const {
  const Vec3 dr = miss_normal_to_relative_velocity(primary, secondary);
  if (status) *status = PcStatus::kOk;
  if (!(dr.norm() < screening_distance_m_)) return 0.0;
  CartesianState at_closest = primary;
  at_closest.position_m = secondary.position_m - dr;
  const PcResult r = pc_model_.evaluate(at_closest, cov_primary_m2, radius_primary_m, secondary,
                                        cov_secondary_m2, radius_secondary_m, hbr_m);
  if (status) *status = r.status;
  return std::isfinite(r.pc) ? r.pc : 0.0;
}

Mat3 ConjunctionPredictor::covariance_at(const ObservedObject& object, double dt_s) const {
  if (pc_model_.method == PcMethod::kChenBai) return object.covariance.topLeftCorner<3, 3>();  // fixed sigmas
  try {
    const Mat6 phi = kepler_stm(object.state, model_.constants().mu_m3ps2, dt_s);
    return (phi.topRows<3>() * object.covariance * phi.topRows<3>().transpose());
  } catch (const std::invalid_argument&) {
    return object.covariance.topLeftCorner<3, 3>();  // not a closed orbit: keep what is reported
  }
}

std::vector<PredictedConjunction> ConjunctionPredictor::predict(double time_s,
                                                                const ObservedObject& protected_object,
                                                                const std::vector<ObservedObject>& debris,
                                                                const std::vector<double>& hbr_m) const {
  std::vector<PredictedConjunction> out(debris.size());
  for (std::size_t k = 0; k < debris.size(); ++k) out[k].debris = static_cast<int>(k);
  const double horizon = horizon_s();
  if (debris.empty() || !(horizon > time_s)) return out;
  std::vector<CartesianState> states{protected_object.state};
  for (const ObservedObject& d : debris) states.push_back(d.state);
  Propagator propagator(model_, time_s, std::move(states), options_);
  propagator.watch_closest_approaches(0);
  // The closest of each debris' approaches ahead; what follows from it (covariances, Pc) only once a
  // debris' closest is known: approaches often come closer orbit after orbit towards the conjunction.
  for (const ClosestApproach& ca : propagator.propagate_to(horizon, Propagator::Landing::kInterpolated)) {
    PredictedConjunction& p = out[static_cast<std::size_t>(ca.object - 1)];
    if (p.found && p.miss_m <= ca.miss_m) continue;
    p.found = true;
    p.tca_s = ca.tca_s;
    p.miss_m = ca.miss_m;
    p.protected_at_tca = ca.primary;
    p.debris_at_tca = ca.secondary;
  }
  for (PredictedConjunction& p : out) {
    if (p.found)
      describe_encounter(time_s, protected_object, debris[static_cast<std::size_t>(p.debris)],
                         hbr_m[static_cast<std::size_t>(p.debris)], &p);
  }
  return out;
}

void ConjunctionPredictor::describe_encounter(double time_s, const ObservedObject& protected_object,
                                              const ObservedObject& debris, double hbr_m,
                                              PredictedConjunction* p) const {
  const CartesianState& primary = p->protected_at_tca;
  const CartesianState& secondary = p->debris_at_tca;
  const Mat3 rtn = rtn_basis(primary.position_m, primary.velocity_mps);
  p->miss_rtn_m = rtn.transpose() * (secondary.position_m - primary.position_m);
  p->relative_velocity_rtn_mps = rtn.transpose() * (secondary.velocity_mps - primary.velocity_mps);
  // What is uncertain now, carried to the TCA: a velocity error of 0.5 m/s is kilometres a few
  // hours on. The two-body STM (by differences of the analytic solution) maps the errors well
  // enough for this over a day and costs microseconds, where variational equations would triple the
  // prediction's cost.
  p->cov_protected_m2 = covariance_at(protected_object, p->tca_s - time_s);
  p->cov_debris_m2 = covariance_at(debris, p->tca_s - time_s);
  p->radius_protected_m = protected_object.radius_m;
  p->radius_debris_m = debris.radius_m;
  p->hbr_m = hbr_m;
  p->pc = score(p->protected_at_tca, p->cov_protected_m2, p->radius_protected_m, p->debris_at_tca,
                p->cov_debris_m2, p->radius_debris_m, p->hbr_m, &p->pc_status);
}

}  // namespace cambench
