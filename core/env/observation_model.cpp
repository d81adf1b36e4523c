// The observation model (design §9): each debris seen as truth + f(t) b + e_t in its RTN frame, the
// protected object with white noise, and the covariances the observer reports.
#include <algorithm>

#include "cambench/astro/frames.h"
#include "cambench/base/random.h"
#include "cambench/env/seed_purposes.h"
#include "environment_impl.h"

namespace cambench {

// The debris' bias scale: 1 at the start, shrinking linearly to f_min at its nominal TCA.
double Environment::Impl::bias_scale(int debris, double t_s) const {
  const double tca = nominal_tca_s[static_cast<std::size_t>(debris)];
  if (!(tca > 0.0)) return options.f_min;
  return std::max(options.f_min, (tca - t_s) / tca);
}

// The epistemic bias of each debris, drawn first and in debris order.
void Environment::Impl::draw_biases() {
  Random draws(derive_seed(seed, 0, seed_purpose::kObservationBias));
  Vec6 sigma;
  sigma << options.bias_position_sigma_m, options.bias_velocity_sigma_mps;
  bias.assign(scenario.objects.size() - 1, Vec6::Zero());
  for (Vec6& b : bias) {
    for (int i = 0; i < 6; ++i) b[i] = sigma[i] * draws.normal();
  }
}

void Environment::Impl::observe(int decision) {
  Observation& obs = observation;
  obs.time_s = truth->time_s();
  obs.end_s = end_s;
  obs.decision = decision;
  obs.fuel_left_mps = fuel_left_mps;
  obs.fuel_budget_mps = scenario.objects[0].fuel_mps;
  obs.known_values = values;
  obs.known_values[static_cast<std::size_t>(RewardComponent::kPc)] = 0.0;
  obs.hbr_m = hbr_m;
  obs.predictions.clear();
  obs.features.clear();
  obs.truth.reset();
  const auto& states = truth->states();
  Random noise(derive_seed(seed, static_cast<std::uint64_t>(decision), seed_purpose::kObservationNoise));
  const auto draw = [&](double sigma) { return options.noise ? sigma * noise.normal() : 0.0; };

  obs.protected_object.radius_m = scenario.objects[0].radius_m;
  obs.protected_object.covariance = options.reported_protected_covariance(states[0]);
  obs.protected_object.state = states[0];
  for (int axis = 0; axis < 3; ++axis) {
    obs.protected_object.state.position_m[axis] += draw(options.own_position_sigma_m);
    obs.protected_object.state.velocity_mps[axis] += draw(options.own_velocity_sigma_mps);
  }

  obs.debris.resize(states.size() - 1);
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    const CartesianState& x = states[k + 1];
    const Mat6 to_inertial = rtn_to_inertial_6x6(x);
    const double f = bias_scale(static_cast<int>(k), obs.time_s);
    Vec6 error_rtn = Vec6::Zero();
    if (options.noise) {
      Vec6 sigma;
      sigma << options.noise_position_sigma_m, options.noise_velocity_sigma_mps;
      for (int i = 0; i < 6; ++i) error_rtn[i] = f * bias[k][i] + draw(sigma[i]);
    }
    ObservedObject& o = obs.debris[k];
    o.radius_m = scenario.objects[k + 1].radius_m;
    o.state = CartesianState::from_vector(x.as_vector() + to_inertial * error_rtn);
    o.covariance =
        to_inertial * options.reported_debris_variances_rtn(f).asDiagonal() * to_inertial.transpose();
  }
}

}  // namespace cambench
